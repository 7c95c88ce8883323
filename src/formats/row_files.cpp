// Row folders of the sidecars (formats/row_files.h).
#include "formats/row_files.h"

#include "formats/atomic_file.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gt::formats {
namespace fs = std::filesystem;

fs::path row_file_path(const fs::path& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%08d.json", frame);
  return dir / name;
}

void write_row_file(const fs::path& dir, int frame, const std::string& text) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create: " + ec.message());
  write_text_atomically(row_file_path(dir, frame), text);
}

std::vector<std::pair<fs::path, std::string>> read_row_files(const fs::path& dir) {
  std::vector<std::pair<fs::path, std::string>> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.' || entry.path().extension() != ".json") continue;  // temps, lock
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    out.emplace_back(entry.path(), ss.str());
  }
  return out;
}

}  // namespace gt::formats
