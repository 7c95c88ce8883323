// Bad input is reported as one line naming where (file, JSON pointer or line, field) and what was
// expected. Every loader throws InputError; main prints what() and exits with kExitInput. The message is
// made printable (common/printable.h): bytes from hostile input cannot break the line or the terminal.
#pragma once

#include "common/printable.h"

#include <stdexcept>
#include <string>

namespace gt {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFrameFailed = 1;  // some frame could not be rendered or written
inline constexpr int kExitInput = 2;        // usage, scene or other input errors
inline constexpr int kExitInterrupted = 130;

class InputError : public std::runtime_error {
 public:
  // file: the file at fault ("" for command-line values); where: JSON pointer, "line N" or a
  // field name; what: what was wrong and what was expected.
  InputError(const std::string& file, const std::string& where, const std::string& what)
      : std::runtime_error(compose(file, where, what)), file_(file), where_(where) {}

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  static std::string compose(const std::string& file, const std::string& where, const std::string& what) {
    std::string s;
    if (!file.empty()) s += file;
    if (!where.empty()) s += (s.empty() ? "" : ": ") + where;
    s += (s.empty() ? "" : ": ") + what;
    return printable(s);
  }
  std::string file_, where_;
};

}  // namespace gt
