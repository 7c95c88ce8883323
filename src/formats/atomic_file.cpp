// Atomic output files: temp name in the same folder, fsync, rename, fsync folder; cleanup of
// temporaries left by interrupted runs (docs/architecture.md, errors).
#include "formats/atomic_file.h"

#include "common/input_error.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace gt::formats {
namespace fs = std::filesystem;

namespace {

constexpr const char* kTempMarker = ".tmp.";

[[noreturn]] void fail(const fs::path& final_path, const std::string& what) {
  throw std::runtime_error(final_path.string() + ": cannot write: " + what);
}

void fsync_path(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) throw std::runtime_error(std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // Some file systems (e.g. certain FUSE or /proc) refuse fsync on folders; the data itself was synced.
  if (rc != 0 && !(directory && (err == EINVAL || err == EROFS))) throw std::runtime_error(std::strerror(err));
}

// The host part of temporary names: on a folder shared by farm nodes, pids are only meaningful on the
// host that owns them, so each process only ever judges its own host's temporaries.
std::string this_host() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  std::string h(buf);
  for (char& c : h)
    if (c == '/' || c == '.') c = '_';  // keep it one path component, no ambiguity with ".tmp."
  return h;
}

struct TempOwner {
  std::string host;  // empty: an old-style name without a host (treated as this host's)
  long pid = -1;     // -1: not one of our temporaries
};

// Parses ".<name>.tmp.<host>-<digits>" (or the older ".<name>.tmp.<digits>").
TempOwner temp_owner(const std::string& name) {
  TempOwner none;
  if (name.size() < 2 || name[0] != '.') return none;
  const size_t at = name.rfind(kTempMarker);
  if (at == std::string::npos || at == 0) return none;
  const std::string tail = name.substr(at + std::strlen(kTempMarker));
  const size_t dash = tail.rfind('-');
  const std::string digits = dash == std::string::npos ? tail : tail.substr(dash + 1);
  if (digits.empty() || digits.size() > 10) return none;
  for (char c : digits)
    if (c < '0' || c > '9') return none;
  TempOwner owner;
  owner.host = dash == std::string::npos ? "" : tail.substr(0, dash);
  owner.pid = std::stol(digits);
  return owner;
}

bool process_is_running(long pid) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;  // exists but belongs to someone else
}

int remove_in(const fs::path& folder, StrayScope scope) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return 0;
  int removed = 0;
  const long self = static_cast<long>(::getpid());
  const std::string host = this_host();
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const TempOwner owner = temp_owner(entry.path().filename().string());
    if (owner.pid < 0 || !entry.is_regular_file(ec)) continue;
    if (!owner.host.empty() && owner.host != host) continue;  // another node's: its liveness is unknown here
    const long pid = owner.pid;
    const bool ours = pid == self;
    const bool stray = scope == StrayScope::kThisProcess ? ours : (ours || !process_is_running(pid));
    if (stray && fs::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace

fs::path temp_path_for(const fs::path& final_path) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on `"." + std::string` here.
  std::string name(1, '.');
  name += final_path.filename().string();
  name += kTempMarker;
  name += this_host();
  name += '-';
  name += std::to_string(::getpid());
  return final_path.parent_path() / name;
}

void write_file_atomically(const fs::path& final_path, const std::function<void(const fs::path&)>& write_temp) {
  if (final_path.filename().empty()) fail(final_path, "no file name");
  const fs::path folder = final_path.parent_path().empty() ? fs::path(".") : final_path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    fail(final_path, "folder " + folder.string() + (fs::exists(folder, ec) ? " is not a folder" : " does not exist"));
  }
  // An existing target that is not a regular file (/dev/stdout, /dev/full, a FIFO) is written in
  // place: renaming a temporary over it would replace the device node itself.
  if (fs::exists(final_path, ec) && !fs::is_regular_file(final_path, ec) && !fs::is_directory(final_path, ec)) {
    try {
      write_temp(final_path);
    } catch (const InputError&) {
      throw;  // bad input found while writing: the input's error, not a write failure
    } catch (const std::exception& e) {
      std::string what = e.what();
      if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
      fail(final_path, what);
    }
    return;
  }
  const fs::path temp = temp_path_for(final_path);
  try {
    write_temp(temp);
    if (!fs::is_regular_file(temp, ec)) throw std::runtime_error("the writer produced no file");
    fsync_path(temp, false);
    fs::rename(temp, final_path);  // atomic replace within one file system
  } catch (const InputError&) {
    fs::remove(temp, ec);
    throw;  // bad input found while writing: the input's error, not a write failure
  } catch (const std::exception& e) {
    fs::remove(temp, ec);
    std::string what = e.what();
    // Keep the message to one line and avoid repeating the path if the writer already named it.
    if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
    fail(final_path, what);
  }
  try {
    fsync_path(folder, true);  // make the rename itself durable
  } catch (const std::exception&) {
    // The file is complete and renamed; a folder that cannot be fsynced is not an error for us.
  }
}

void write_text_atomically(const fs::path& final_path, const std::string& bytes) {
  write_file_atomically(final_path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(std::string("cannot create temporary file: ") + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error("write failed (disk full?)");
  });
}

int remove_stray_temp_files(const fs::path& folder, StrayScope scope) {
  return remove_in(folder, scope) + remove_in(folder / ".labels", scope);
}

}  // namespace gt::formats
