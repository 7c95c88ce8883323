// The gesturetrace subcommands. Each registers itself on the CLI11 app; its callback stores the
// process exit code (common/input_error.h) in exit_code. main() installs them and maps errors.
#pragma once

namespace CLI {
class App;
}

namespace gt::app {

void add_motion_command(CLI::App& app, int& exit_code);
void add_render_command(CLI::App& app, int& exit_code);
void add_decode_command(CLI::App& app, int& exit_code);
void add_export_command(CLI::App& app, int& exit_code);
void add_denoise_command(CLI::App& app, int& exit_code);

}  // namespace gt::app
