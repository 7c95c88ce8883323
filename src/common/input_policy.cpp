// The input policy (common/input_policy.h): allowed roots and resource limits, installed once per run.
#include "common/input_policy.h"

#include "common/input_error.h"
#include "common/printable.h"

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
      {"samples_per_frame", &InputLimits::samples_per_frame, 1, "width x height x spp of one frame"},
      {"environment_mpixels", &InputLimits::environment_pixels, 1LL << 20, "megapixels of the environment map"},
      {"file_mb", &InputLimits::file_bytes, 1LL << 20, "MiB of one file a glTF names"},
      {"csv_line_kb", &InputLimits::csv_line_bytes, 1LL << 10, "KiB of one landmark CSV line"},
      {"csv_columns", &InputLimits::csv_columns, 1, "fields of one landmark CSV line"},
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
  return "resolves to " + quote(real.string(), 120) +
         ", outside the allowed roots (the scene's folder, the folders of files named on the command line, "
         "models/; --allow-path DIR adds one)";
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
