// JSON file reading with errors that name the file and position (DESIGN.md conventions: errors).
#include "motion/json_file.h"

#include "common/input_error.h"

#include <fstream>
#include <sstream>

namespace gt {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Translate the byte offset into line and column, which is what an editor shows.
    size_t line = 1, col = 1;
    for (size_t i = 0; i < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string msg = e.what();
    const auto pos = msg.find("syntax error");
    if (pos != std::string::npos) msg = msg.substr(pos);
    throw InputError(path, "line " + std::to_string(line) + " column " + std::to_string(col), "invalid JSON: " + msg);
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double ("1e999", which is how some writers spell infinity) is reported
    // by nlohmann as out_of_range 406 without a byte offset: point at the token instead.
    std::string msg = e.what();
    if (const auto pos = msg.find("] "); pos != std::string::npos) msg = msg.substr(pos + 2);
    std::string where;
    if (const auto q = msg.find('\''); q != std::string::npos) {
      const std::string token = msg.substr(q + 1, msg.find('\'', q + 1) - q - 1);
      if (const size_t at = token.empty() ? std::string::npos : text.find(token); at != std::string::npos) {
        size_t line = 1, col = 1;
        for (size_t i = 0; i < at; ++i) {
          if (text[i] == '\n') {
            ++line;
            col = 1;
          } else {
            ++col;
          }
        }
        where = "line " + std::to_string(line) + " column " + std::to_string(col);
      }
    }
    throw InputError(path, where, "invalid JSON: " + msg + (e.id == 406 ? " (expected a finite number)" : ""));
  }
}

void reject_unknown_keys(const nlohmann::json& obj, std::initializer_list<const char*> allowed, const std::string& file,
                         const std::string& pointer) {
  if (!obj.is_object()) return;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(file, pointer + "/" + it.key(), "unknown key '" + it.key() + "' (expected one of: " + list + ")");
    }
  }
}

std::string json_type_name(const nlohmann::json& v) { return v.type_name(); }

}  // namespace gt
