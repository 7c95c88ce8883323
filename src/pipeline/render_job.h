// One render job (README "Commands", render): a loaded scene, the frames to render, the renderer built
// once, the decoder's labels, and the frame folder with its labels sidecar. Every frame's pixels depend
// only on (scene, settings, frame number); frames are written atomically; --skip-existing resumes; a
// cancel flag (SIGINT/SIGTERM) stops within a tile row and leaves only complete frames.
#pragma once

#include "formats/frame_writer.h"
#include "pipeline/scene_file.h"
#include "render/render_settings.h"

#include <atomic>
#include <optional>
#include <string>

namespace gt::pipeline {

// What the command line changes; every unset field keeps the scene's value. Ranges are checked where
// the values are parsed (CLI11 validators).
struct RenderRequest {
  std::string output_folder;  // "" = the scene's output.folder
  std::string frames;         // --frames spec; "" = every frame
  std::optional<int> spp;
  std::optional<uint32_t> seed;
  std::optional<float> adaptive_threshold;
  std::optional<int> adaptive_min_spp;
  std::optional<int> feature_spp;  // --feature-spp: primary-only samples for the denoiser's features
  std::optional<int> edge_spp;     // --edge-spp: samples in all for pixels that see an object edge
  std::optional<int> indirect_samples;  // --indirect-samples: first-bounce directions per camera sample
  std::optional<int> sky_samples;  // --sky-samples: constant-sky samples at the camera vertex
  std::optional<int> hand_spp;     // --hand-spp: samples in all for pixels that see the hand
  std::optional<int> hand_radius_px;  // --hand-radius: also pixels this near a pixel centre that sees it
  std::optional<float> edge_radius_px;  // --edge-radius: also pixels within this many pixels of an edge
  std::optional<bool> sample_all_lights;
  std::optional<int> width, height;
  int threads = 0;  // 0 = all cores
  std::optional<formats::ImageFormat> format;
  std::optional<formats::ViewTransform> view;
  std::optional<render::MaterialOverride> material_override;
  bool skip_existing = false;
  bool no_labels = false;
  bool reproducible = false;  // no wall-clock metadata: reruns give byte-identical files
  bool noise_aovs = false;
  bool denoise = false;           // --denoise (or the scene's output.denoise)
  bool denoise_features = false;  // --denoise-features: EXR half-buffer layers without denoising
  bool no_denoise = false;        // --no-denoise: ignore the scene's output.denoise / denoise_features
  bool annotations = false;       // --annotations (or the scene's output.annotations): docs/training-data.md
};

// Progress of a job (the command's progress bar). The render job reports a frame's frame_done, and a failed
// write's message, from the thread that writes its file; other calls come from the thread that runs the job.
// The two can overlap, so implementations must be thread-safe (app::Progress locks).
class RenderObserver {
 public:
  virtual ~RenderObserver() = default;
  virtual void start(int /*frames*/) {}                          // frames this run handles (rendered + kept)
  virtual void frame_skipped(int /*frame*/) {}                   // --skip-existing kept it
  // Rendered and written. seconds: wall time since the previous frame was done (the first: since the frame loop
  // began), the frame's share of the loop; its own span is longer by the write that overlapped the next render.
  virtual void frame_done(int /*frame*/, double /*seconds*/) {}
  virtual void message(const std::string& /*line*/) {}           // a frame or the sidecar failed
};

struct RenderOutcome {
  int frames_requested = 0;
  int frames_failed = 0;          // could not be rendered or written (the others are complete)
  bool interrupted = false;       // *cancel became true: temporaries removed, finished frames complete
  double frame_seconds = 0;       // wall-clock time of the frame loop (render, write, annotate, merge)
  double annotation_seconds = 0;  // of which computing, writing and merging annotations
};

// Whether frames are denoised: `--denoise`, or the scene's output.denoise unless `--no-denoise`.
bool denoise_requested(const Scene& scene, const RenderRequest& request);

// The scene's settings with the request applied (what the renderer and the EXR metadata get).
render::RenderSettings effective_settings(const Scene& scene, const RenderRequest& request);

// Renders the requested frames. Throws InputError for bad requests (frames outside the sequence, no
// output folder, an unwritable folder) before anything is written.
RenderOutcome run_render_job(const Scene& scene, const RenderRequest& request, RenderObserver& observer,
                             const std::atomic<bool>* cancel = nullptr);

}  // namespace gt::pipeline
