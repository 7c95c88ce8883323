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
  static constexpr std::size_t kMaxFileChars = 300, kMaxWhereChars = 200, kMaxWhatChars = 1000;

  // file: the file at fault ("" for command-line values); where: JSON pointer, "line N" or a
  // field name; what: what was wrong and what was expected.
  InputError(const std::string& file, const std::string& where, const std::string& what)
      : std::runtime_error(compose(file, where, what)), file_(file), where_(where) {}

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  static std::string compose(const std::string& file, const std::string& where, const std::string& what) {
    // Each part escaped and cut (common/printable.h): a hostile 1 MB path or name stays one short line.
    std::string s;
    if (!file.empty()) s += printable_cut(file, kMaxFileChars);
    if (!where.empty()) s += (s.empty() ? "" : ": ") + printable_cut(where, kMaxWhereChars);
    s += (s.empty() ? "" : ": ") + printable_cut(what, kMaxWhatChars);
    return s;
  }
  std::string file_, where_;
};

}  // namespace gt
