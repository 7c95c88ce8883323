// The options every command that reads a scene shares (issue 18, docs/farm-safety.md): --allow-path DIR
// (repeatable) adds a root the scene's files may come from, --limit NAME=N (repeatable) raises or lowers a
// resource limit. install_input_policy() installs the confined policy (common/input_policy.h) before the
// scene is loaded.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace gt::app {

struct SafetyOptions {
  std::vector<std::string> allow_paths;
  std::vector<std::string> limits;
};

// Adds --limit; with `paths`, also --allow-path.
void add_safety_options(CLI::App* cmd, SafetyOptions& options, bool paths = true);

// Roots: the folders of `named_files` (the files named on the command line: the scene's folder tree), the
// project's models/ (beside the executable's folder: build/../models), each --allow-path and each folder
// of $GESTURETRACE_ALLOW_PATH (':'-separated). Throws InputError("", "--allow-path" | "--limit", ...)
// for a root that is not a folder or a malformed limit.
void install_input_policy(const SafetyOptions& options, const std::vector<std::string>& named_files,
                          bool confined = true);

}  // namespace gt::app
