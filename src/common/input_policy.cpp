// The input policy (common/input_policy.h): allowed roots and resource limits, installed once per run.
#include "common/input_policy.h"

#include "common/input_error.h"
#include "common/printable.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>

namespace gt {
namespace fs = std::filesystem;

namespace {

std::mutex g_mutex;
InputPolicy& storage() {
  static InputPolicy p;
  return p;
}

// True if `p` equals `root` or lies below it (both canonical, component by component).
bool inside(const fs::path& p, const fs::path& root) {
  auto a = p.begin(), b = root.begin();
  for (; b != root.end(); ++a, ++b) {
    if (b->empty()) continue;  // a trailing separator in the root
    if (a == p.end() || *a != *b) return false;
  }
  return true;
}

}  // namespace

const std::vector<LimitName>& limit_names() {
  static const std::vector<LimitName> names = {
      {"image_mpixels", &InputLimits::image_pixels, 1LL << 20, "megapixels of one glTF texture"},
      {"texture_mb", &InputLimits::texture_bytes, 1LL << 20, "MiB of decoded glTF textures per scene"},
      {"mesh_triangles", &InputLimits::mesh_triangles, 1, "triangles of one glTF mesh"},
      {"total_triangles", &InputLimits::total_triangles, 1, "triangles of all models of a scene"},
      {"frames", &InputLimits::frames, 1, "frames of one sequence"},
      {"samples_per_frame", &InputLimits::samples_per_frame, 1, "width x height x max(spp, edge_spp, hand_spp) of one frame"},
      {"environment_mpixels", &InputLimits::environment_pixels, 1LL << 20, "megapixels of the environment map"},
      {"file_mb", &InputLimits::file_bytes, 1LL << 20, "MiB of one file a glTF names"},
      {"csv_line_kb", &InputLimits::csv_line_bytes, 1LL << 10, "KiB of one landmark CSV line"},
      {"csv_columns", &InputLimits::csv_columns, 1, "fields of one landmark CSV line"},
      {"frame_mpixels", &InputLimits::frame_pixels, 1LL << 20, "megapixels of one EXR frame denoise reads"},
      {"frame_chunk_mb", &InputLimits::frame_chunk_bytes, 1LL << 20,
       "MiB to decode one chunk of scanlines of such a frame (rows x width x channels x 4 bytes)"},
  };
  return names;
}

int64_t limit_in_units(const InputLimits& limits, const char* name) {
  for (const LimitName& n : limit_names())
    if (std::string(n.name) == name) return limits.*(n.field) / n.scale;
  return -1;
}

std::string limit_hint(const char* name) {
  return std::string("limit ") + name + "=" + std::to_string(limit_in_units(policy().limits, name)) +
         " (raise with --limit " + name + "=N)";
}

const InputPolicy& policy() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return storage();
}

void set_policy(InputPolicy p) {
  std::lock_guard<std::mutex> lock(g_mutex);
  storage() = std::move(p);
}

std::optional<fs::path> canonical_root(const fs::path& dir) {
  std::error_code ec;
  const fs::path c = fs::canonical(dir, ec);
  if (ec || !fs::is_directory(c, ec)) return std::nullopt;
  return c;
}

std::optional<std::string> confinement_error(const fs::path& path) { return confinement_error(path, {}); }

namespace {

std::string outside_roots(const fs::path& real) {
  return "resolves to " + quote(real.string(), 120) +
         ", outside the allowed roots (the scene's folder, the folders of files named on the command line, "
         "models/; --allow-path DIR adds one)";
}

// The real path of the file open as `fd`; nullopt if it cannot be told (no /proc, or the name was
// changed after the open so that it names another file).
std::optional<fs::path> opened_real_path(int fd, const fs::path& path, const struct stat& opened) {
  std::error_code ec;
  const fs::path link = fs::read_symlink("/proc/self/fd/" + std::to_string(fd), ec);
  if (!ec && link.is_absolute()) return link;
  const fs::path real = fs::canonical(path, ec);
  struct stat now {};
  if (ec || ::stat(real.c_str(), &now) != 0 || now.st_dev != opened.st_dev || now.st_ino != opened.st_ino)
    return std::nullopt;
  return real;
}

}  // namespace

OpenedFile& OpenedFile::operator=(OpenedFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    size_ = o.size_;
    o.fd_ = -1;
  }
  return *this;
}

OpenedFile::~OpenedFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::string OpenedFile::proc_path() const { return "/proc/self/fd/" + std::to_string(fd_); }

std::string OpenedFile::read_all(const std::string& file, const std::string& where) const {
  std::string out(static_cast<size_t>(size_), '\0');
  size_t got = 0;
  while (got < out.size()) {
    const ssize_t n = ::pread(fd_, out.data() + got, out.size() - got, static_cast<off_t>(got));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(file, where, std::string("cannot read: ") + std::strerror(errno));
    if (n == 0) break;  // shorter than at open: read what is there
    got += static_cast<size_t>(n);
  }
  out.resize(got);
  return out;
}

OpenedFile open_confined(const std::string& file, const std::string& where, const fs::path& path) {
  // The path is named in the message unless it is the file the message is about.
  const std::string named = path.string() == file ? "" : " " + quote(path.string(), 120);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    const int e = errno;
    throw InputError(file, where, "cannot open" + named + ": " + std::strerror(e));
  }
  OpenedFile f(fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(file, where, (named.empty() ? "not a regular file" : named.substr(1) + " is not a regular file"));
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  f.size_ = static_cast<int64_t>(st.st_size);
  const InputPolicy& p = policy();
  if (!p.confined) return f;
  const auto real = opened_real_path(fd, fs::absolute(path), st);
  if (!real)
    throw InputError(file, where,
                     "path " + quote(path.string(), 120) +
                         " changed while it was opened; refused (the opened file "
                         "cannot be placed inside the allowed roots)");
  for (const fs::path& root : p.roots)
    if (inside(*real, root)) return f;
  throw InputError(file, where, "path " + quote(path.string(), 120) + " " + outside_roots(*real));
}

std::string read_confined_file(const std::string& path) {
  const OpenedFile f = open_confined(path, "", path);
  check_limit(path, "", "file_mb", f.size(), "a file of " + std::to_string(f.size()) + " bytes");
  return f.read_all(path, "");
}

std::optional<std::string> confinement_error(const fs::path& path, const std::vector<fs::path>& extra_roots) {
  const InputPolicy& p = policy();
  if (!p.confined) return std::nullopt;
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  if (ec) return "cannot be resolved (" + ec.message() + ")";
  // weakly_canonical: symlinks of the existing prefix resolved, the rest normalised ("a/../b" -> "b").
  const fs::path real = fs::weakly_canonical(abs, ec);
  if (ec) return "cannot be resolved (" + ec.message() + ")";
  for (const fs::path& root : p.roots)
    if (inside(real, root)) return std::nullopt;
  for (const fs::path& root : extra_roots)
    if (inside(real, root)) return std::nullopt;
  return outside_roots(real);
}

void check_confined(const std::string& file, const std::string& where, const std::string& path) {
  if (const auto why = confinement_error(path)) throw InputError(file, where, "path " + quote(path, 120) + " " + *why);
}

void check_limit(const std::string& file, const std::string& where, const char* limit_name, int64_t value,
                 const std::string& what) {
  for (const LimitName& n : limit_names()) {
    if (std::string(n.name) != limit_name) continue;
    const int64_t limit = policy().limits.*(n.field);
    if (value > limit) throw InputError(file, where, what + " exceeds the " + limit_hint(limit_name));
    return;
  }
}

}  // namespace gt
