// What a loader may read and how much it may allocate (issue 18, docs/farm-safety.md): the farm renders
// scenes written by other people, so every path a scene, glTF, library or environment names must stay
// inside a set of allowed roots, and every size an input declares is checked against a limit before the
// memory is allocated. The command installs one policy per run (app/safety_options.h); loaders consult
// policy(). The library default (nothing installed) is unconfined with the default limits: tests and
// tools are trusted callers, the gesturetrace command always installs a confined policy.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gt {

// Resource limits (docs/farm-safety.md "Limits"): defaults far above every shipped scene, raised with
// `--limit NAME=VALUE` on the command line only (never by the scene: its author may be hostile).
struct InputLimits {
  int64_t image_pixels = 64LL << 20;        // image_mpixels: one glTF texture, width x height
  int64_t texture_bytes = 2048LL << 20;     // texture_mb: all decoded glTF textures of a scene
  int64_t mesh_triangles = 8LL << 20;       // mesh_triangles: one glTF mesh (all its primitives)
  int64_t total_triangles = 32LL << 20;     // total_triangles: every mesh of every model of a scene
  int64_t frames = 100000;                  // frames: one sequence
  int64_t samples_per_frame = 64LL << 30;   // samples_per_frame: width x height x max(spp, edge_spp, hand_spp)
  int64_t environment_pixels = 64LL << 20;  // environment_mpixels: the environment map
  int64_t file_bytes = 2048LL << 20;        // file_mb: one file a glTF names (buffer or image)
  int64_t csv_line_bytes = 1LL << 20;       // csv_line_kb: one landmark CSV line (decode streams rows)
  int64_t csv_columns = 4096;               // csv_columns: fields of one landmark CSV line
  int64_t frame_pixels = 64LL << 20;        // frame_mpixels: one EXR frame `denoise` reads
  int64_t frame_chunk_bytes = 512LL << 20;  // frame_chunk_mb: decoding one chunk of scanlines of such a frame
};

// One limit as the command line names it: "texture_mb" etc.; `scale` converts the user's unit.
struct LimitName {
  const char* name;
  int64_t InputLimits::*field;
  int64_t scale;
  const char* what;
};
const std::vector<LimitName>& limit_names();
// "texture_mb" -> "texture_mb (--limit texture_mb=N, default 2048)" for messages.
std::string limit_hint(const char* name);
// The current value of a limit in the user's unit (for messages).
int64_t limit_in_units(const InputLimits& limits, const char* name);

struct InputPolicy {
  bool confined = false;                     // false: every path allowed (library default)
  std::vector<std::filesystem::path> roots;  // canonical folders; used when confined
  InputLimits limits;
};

const InputPolicy& policy();
void set_policy(InputPolicy p);

// A canonical root for `dir` (symlinks resolved); nullopt if it is not an existing folder.
std::optional<std::filesystem::path> canonical_root(const std::filesystem::path& dir);

// nullopt if `path` (absolute, or relative to the working directory) may be read under policy(); otherwise
// the reason, e.g. "resolves to /etc/shadow, outside the allowed roots (--allow-path DIR adds a root)".
// Symlinks are resolved first (std::filesystem::weakly_canonical), so a link inside a root that points
// out of every root is refused; ".." is resolved on the real path.
std::optional<std::string> confinement_error(const std::filesystem::path& path);
// The same with more roots for this one check (canonical folders), e.g. the working directory for a
// scene's output folder.
std::optional<std::string> confinement_error(const std::filesystem::path& path,
                                             const std::vector<std::filesystem::path>& extra_roots);

// A file opened once for reading and checked as opened (issue 18): the checks of confinement_error() run
// on a path name, so a symlink swapped between that check and the open would be followed. open_confined()
// opens first and then checks the file it holds: its real path, read back from /proc/self/fd/N (or, where
// there is no /proc, the canonical path whose device and inode must equal the opened file's), must lie
// inside a root, and it must be a regular file (opened non-blocking, so a FIFO cannot hang the reader).
// Every read of a file a scene or glTF names goes through it; the file is closed with the object.
class OpenedFile {
 public:
  OpenedFile() = default;
  explicit OpenedFile(int fd) : fd_(fd) {}
  OpenedFile(OpenedFile&& o) noexcept : fd_(o.fd_), size_(o.size_) { o.fd_ = -1; }
  OpenedFile& operator=(OpenedFile&& o) noexcept;
  OpenedFile(const OpenedFile&) = delete;
  OpenedFile& operator=(const OpenedFile&) = delete;
  ~OpenedFile();

  int fd() const { return fd_; }
  int64_t size() const { return size_; }
  // "/proc/self/fd/N": the opened file itself, for libraries that open files by name (OpenImageIO).
  std::string proc_path() const;
  // The whole file from its start; throws InputError(file, where, ...) on a read error.
  std::string read_all(const std::string& file, const std::string& where) const;

 private:
  friend OpenedFile open_confined(const std::string&, const std::string&, const std::filesystem::path&);
  int fd_ = -1;
  int64_t size_ = 0;
};

// Opens `path` and checks the opened file as above; throws InputError(file, where, ...) naming the path
// when it cannot be opened, is not a regular file or (confined) lies outside the roots.
OpenedFile open_confined(const std::string& file, const std::string& where, const std::filesystem::path& path);

// The whole of a file a loader reads (JSON documents): open_confined(), at most the file_mb limit.
std::string read_confined_file(const std::string& path);

// Throws InputError(file, where, "path P " + reason) if `path` may not be read.
void check_confined(const std::string& file, const std::string& where, const std::string& path);

// A limit check before allocating: throws InputError(file, where, what + " exceeds the limit ...").
void check_limit(const std::string& file, const std::string& where, const char* limit_name, int64_t value,
                 const std::string& what);

}  // namespace gt
