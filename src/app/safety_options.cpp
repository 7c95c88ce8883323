// --allow-path and --limit (app/safety_options.h).
#include "app/safety_options.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/printable.h"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdlib>
#include <filesystem>

namespace gt::app {
namespace fs = std::filesystem;

namespace {

void add_root(InputPolicy& p, const fs::path& dir, const std::string& option) {
  const auto root = canonical_root(dir);
  if (!root) {
    if (option.empty()) return;  // an implicit root that does not exist (no models/ beside the binary)
    throw InputError("", option, "expected an existing folder, got " + quote(dir.string(), 120));
  }
  p.roots.push_back(*root);
}

void parse_limit(InputLimits& limits, const std::string& text) {
  const auto eq = text.find('=');
  const std::string name = text.substr(0, eq);
  std::string known;
  for (const LimitName& n : limit_names()) {
    known += (known.empty() ? "" : ", ") + std::string(n.name);
    if (name != n.name) continue;
    long long v = 0;
    const char* b = text.data() + eq + 1;
    const char* e = text.data() + text.size();
    const auto r = std::from_chars(b, e, v);
    if (eq == std::string::npos || r.ec != std::errc() || r.ptr != e || v < 1 || v > (int64_t{1} << 62) / n.scale)
      throw InputError("", "--limit",
                       "expected " + name + "=N with a positive integer N (" + n.what + "), got " + quote(text));
    limits.*(n.field) = v * n.scale;
    return;
  }
  throw InputError("", "--limit", "unknown limit " + quote(name) + "; known: " + known);
}

}  // namespace

void add_safety_options(CLI::App* cmd, SafetyOptions& o, bool paths) {
  if (paths)
    cmd->add_option("--allow-path", o.allow_paths,
                    "a folder the scene's files may also come from (repeatable; default roots: the scene's folder, "
                    "models/; docs/farm-safety.md)");
  cmd->add_option("--limit", o.limits,
                  "NAME=N: raise or lower a resource limit (repeatable; docs/farm-safety.md lists the names and "
                  "defaults)");
}

void install_input_policy(const SafetyOptions& o, const std::vector<std::string>& named_files, bool confined) {
  InputPolicy p;
  p.confined = confined;
  for (const std::string& l : o.limits) parse_limit(p.limits, l);
  if (confined) {
    for (const std::string& f : named_files) {
      std::error_code ec;
      add_root(p, fs::absolute(f, ec).parent_path(), "");
    }
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      add_root(p, exe.parent_path().parent_path() / "models", "");
      add_root(p, exe.parent_path() / "models", "");
    }
    for (const std::string& d : o.allow_paths) add_root(p, d, "--allow-path");
    if (const char* env = std::getenv("GESTURETRACE_ALLOW_PATH")) {
      std::string list = env;
      size_t start = 0;
      while (start <= list.size()) {
        const size_t colon = list.find(':', start);
        const std::string d = list.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
        if (!d.empty()) add_root(p, d, "GESTURETRACE_ALLOW_PATH");
        if (colon == std::string::npos) break;
        start = colon + 1;
      }
    }
  }
  set_policy(std::move(p));
}

}  // namespace gt::app
