// Atomic output files: every frame, sidecar and golden is written to a temporary name in the same
// folder (".<name>.tmp.<host>-<pid>"), flushed to disk, then renamed over the final name, so a crash or
// SIGINT never leaves a half-written final file (docs/architecture.md, errors; Blender farm resume practice).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace gt::formats {

// ".<filename>.tmp.<host>-<pid>" beside final_path, for the calling process (the host keeps farm
// nodes sharing a folder from judging each other's temporaries).
std::filesystem::path temp_path_for(const std::filesystem::path& final_path);

// Calls write_temp(temp_path) to produce the file's content at the temporary name, then fsyncs the
// file, renames it to final_path and fsyncs the folder. If write_temp throws, or any step fails, the
// temporary file is removed and std::runtime_error is thrown with one line naming final_path (an
// InputError from write_temp, bad input met while writing, passes through unchanged)
// (the final name is then either absent or the previous complete version). An existing final_path
// that is neither a regular file nor a folder (a device such as /dev/stdout, a FIFO) is written in place.
void write_file_atomically(const std::filesystem::path& final_path,
                           const std::function<void(const std::filesystem::path& temp_path)>& write_temp);

// Convenience: atomically writes bytes (text files: sidecars, reports).
void write_text_atomically(const std::filesystem::path& final_path, const std::string& bytes);

// Which stray temporaries remove_stray_temp_files deletes.
enum class StrayScope {
  kThisProcess,   // ".*.tmp.<getpid()>": safe at any time, e.g. after SIGINT
  kDeadProcesses  // any of this host's ".*.tmp.<host>-<pid>" whose pid is not running: for startup.
                  // Temporaries of live processes (a concurrent farm chunk writing the same folder)
                  // and of other hosts sharing the folder are kept.
};

// Removes stray temporaries in folder (not recursive, also its ".labels/" subfolder). Returns the
// number removed. A missing folder removes nothing. Not async-signal-safe: from a SIGINT handler set a
// flag and call this from the main thread.
int remove_stray_temp_files(const std::filesystem::path& folder, StrayScope scope);

}  // namespace gt::formats
