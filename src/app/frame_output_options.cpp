#include "app/frame_output_options.h"

#include "common/name_table.h"
#include "formats/view_transform.h"

namespace gt::app {

void add_frame_output_options(CLI::App* cmd, int& threads, std::string& view, const std::string& view_help,
                              bool& no_labels, bool& reproducible) {
  cmd->add_option("--threads", threads, "worker threads, 0 = all cores (output is identical for any count)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--view", view, view_help)->check(CLI::IsMember(names(formats::kViewTransformNames)));
  cmd->add_flag("--no-labels", no_labels, "do not burn the decoded label into PNG frames");
  cmd->add_flag("--reproducible", reproducible,
                "omit wall-clock metadata (render time, date) so reruns give byte-identical files");
}

}  // namespace gt::app
