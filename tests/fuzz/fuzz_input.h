// Shared by the fuzz targets (tests/fuzz/): writes one fuzz input to a file in a private scratch
// folder, because the loaders under test take paths exactly as the gesturetrace command does. The
// folder gt-fuzz-<pid>/ lives in memory (/dev/shm) where there is one: on ext4 each input rewritten
// in place (truncate + write + close) starts a writeback, which made the file-reading targets 1.5x
// slower per CPU second (docs/farm-safety.md). It also holds `models` -> the source tree's models/ so scene inputs can
// name
// "../models/gestures.json" like the shipped scenes, and `gltf` -> tests/fuzz/corpus/gltf/.
#pragma once

#include "common/input_error.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

namespace gt::fuzz {

inline const std::filesystem::path& scratch_folder() {
  // Leaked on purpose: the atexit cleanup below must still see it after static destructors ran.
  static const std::filesystem::path* dir = [] {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::temp_directory_path();
    if (const char* s = std::getenv("GT_FUZZ_SCRATCH"); s && *s)
      base = s;
    else if (std::filesystem::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0)
      base = "/dev/shm";
    auto* d = new std::filesystem::path(base / ("gt-fuzz-" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d / "scenes", ec);
    std::filesystem::create_symlink(std::filesystem::path(GT_SOURCE_DIR) / "models", *d / "models", ec);
    // Small glTF hands for scene inputs ("../gltf/hand-skeleton.gltf"): loading the 1.7 MB shipped
    // model on every run would cost most of the fuzzing time.
    std::filesystem::create_symlink(std::filesystem::path(GT_SOURCE_DIR) / "tests/fuzz/corpus/gltf", *d / "gltf", ec);
    // Removed at exit so thousands of runs do not fill /tmp (the symlink itself, never its target).
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove(scratch_folder() / "models", e);
      std::filesystem::remove(scratch_folder() / "gltf", e);
      std::filesystem::remove_all(scratch_folder(), e);
    });
    return d;
  }();
  return *dir;
}

// Writes data to scratch_folder()/relative and returns the path. Plain open/write/close on a path
// built once per name: an std::ofstream allocates (and ASan fills) a stream buffer and a FILE per input,
// which was 8-30% of the file-reading targets' time (docs/farm-safety.md, "Speed").
inline const std::string& write_input(const uint8_t* data, size_t size, const std::string& relative) {
  static std::map<std::string, std::string>* paths = new std::map<std::string, std::string>;  // leaked: see above
  auto it = paths->find(relative);
  if (it == paths->end()) it = paths->emplace(relative, (scratch_folder() / relative).string()).first;
  const int fd = ::open(it->second.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) std::abort();  // the scratch folder is ours: failing to write it is a harness bug
  for (size_t done = 0; done < size;) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) std::abort();
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  return it->second;
}

}  // namespace gt::fuzz
