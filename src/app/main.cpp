// gesturetrace: render hand-gesture animations by path tracing and decode which gesture a hand shows
// (Smith & Yin, paper sections 2-4). This file only wires the subcommands and maps errors to one
// line on stderr and an exit code (README "Exit codes").
#include "app/commands.h"
#include "common/input_error.h"
#include "common/printable.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"gesturetrace " GT_VERSION ": ray-traced hand-gesture animation and gesture decoding"};
  app.require_subcommand(1);
  app.set_version_flag("--version", GT_VERSION);
  int exit_code = gt::kExitOk;
  gt::app::add_motion_command(app, exit_code);
  gt::app::add_render_command(app, exit_code);
  gt::app::add_decode_command(app, exit_code);
  gt::app::add_export_command(app, exit_code);
  gt::app::add_denoise_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "gesturetrace: " << gt::printable_cut(e.what(), 1500) << "\n";
    return gt::kExitInput;
  } catch (const gt::InputError& e) {
    std::cerr << "gesturetrace: " << e.what() << "\n";
    return gt::kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "gesturetrace: error: " << gt::printable_cut(e.what(), 1500) << "\n";
    return gt::kExitFrameFailed;
  }
  return exit_code;
}
