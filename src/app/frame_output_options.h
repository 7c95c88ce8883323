// Options that `render` and `denoise` share (both write frame folders): registered once, with the same
// names, checks and help text.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace gt::app {

// --threads, --view, --no-labels and --reproducible. `view` receives the view transform's name (checked
// against formats::kViewTransformNames); `view_help` says what the view applies to and its default.
void add_frame_output_options(CLI::App* cmd, int& threads, std::string& view, const std::string& view_help,
                              bool& no_labels, bool& reproducible);

}  // namespace gt::app
