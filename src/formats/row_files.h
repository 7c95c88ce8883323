// The per-frame row folders of the sidecars (formats/labels_sidecar.h, formats/annotation_sidecar.h): one
// file <dir>/<frame:08d>.json per frame, written atomically (create the folder, write a temporary, rename),
// and read back all at once by listing the folder (dot files, temporaries and the lock left out).
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gt::formats {

// <dir>/00000017.json
std::filesystem::path row_file_path(const std::filesystem::path& dir, int frame);

// Creates dir if needed (std::runtime_error naming it if it cannot) and writes the row atomically.
void write_row_file(const std::filesystem::path& dir, int frame, const std::string& text);

// Every row file of dir as (path, text), in directory order (the caller sorts its parsed rows); empty if
// dir does not exist.
std::vector<std::pair<std::filesystem::path, std::string>> read_row_files(const std::filesystem::path& dir);

}  // namespace gt::formats
