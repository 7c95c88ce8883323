// `gesturetrace denoise FOLDER`: a pass over a folder of rendered EXR frames that carry the denoiser's
// half-buffer layers (render --denoise-features), writing denoised EXR (raw beauty kept as layer
// `noisy`, AOVs unchanged) and PNG frames (label burnt in from gt:decoded_label) to another folder.
// Every input is checked before anything is written; each output depends only on its input frames and
// is written atomically, so a rerun with skip_existing resumes and gives the same files.
#pragma once

#include "formats/view_transform.h"
#include "pipeline/render_job.h"

#include <atomic>
#include <string>

namespace gt::pipeline {

struct DenoiseRequest {
  std::string folder;          // the rendered EXR frames
  std::string output_folder;   // "" = folder/denoised
  int temporal = 0;            // filter over frames f-N .. f+N (clamped to the sequence); needs every frame
  // With temporal > 0: blend each denoised frame with the denoised frames f-M .. f+M where they agree
  // (denoise::temporal_blend); 0 = off.
  int blend = 1;
  int first = 0, last = 0;     // only write frames first..last (0 = all; neighbours are still read)
  bool skip_existing = false;  // keep frames whose EXR and PNG both exist
  int threads = 0;
  bool reproducible = false;  // no wall-clock metadata
  bool png = true;            // also write PNG frames
  formats::ViewTransform view = formats::ViewTransform::kSrgb;
  bool no_labels = false;
};

// Throws InputError (one line naming the file and the layer or field) for a missing folder, no EXR
// frames, a frame without the denoiser's layers, a frame of another size, a frame number twice, or
// (temporal > 0) a frame missing from the sequence; nothing is written then. Frame write failures are
// counted in frames_failed.
RenderOutcome run_denoise_job(const DenoiseRequest& request, RenderObserver& observer,
                              const std::atomic<bool>* cancel = nullptr);

}  // namespace gt::pipeline
