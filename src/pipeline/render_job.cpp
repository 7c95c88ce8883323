// The render job's frame loop (pipeline/render_job.h; docs/architecture.md, one frame): for each frame, motion model
// -> skeleton -> instance transforms over the shutter -> renderer -> frame writer, with the label the
// decoder read from joint positions alone (paper section 5) and a row in the labels sidecar.
#include "pipeline/render_job.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/printable.h"
#include "formats/atomic_file.h"
#include "formats/annotation_sidecar.h"
#include "formats/labels_sidecar.h"
#include "pipeline/annotations.h"
#include "pipeline/frame_denoise.h"
#include "pipeline/frame_labels.h"
#include "pipeline/frame_pose.h"
#include "pipeline/frame_spec.h"
#include "pipeline/scene_frames.h"
#include "pipeline/skin_pose.h"
#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <future>
#include <optional>
#include <vector>

namespace gt::pipeline {

bool denoise_requested(const Scene& scene, const RenderRequest& r) {
  return r.denoise || (!r.no_denoise && scene.output.denoise);
}

render::RenderSettings effective_settings(const Scene& scene, const RenderRequest& r) {
  render::RenderSettings s = scene.render.settings;
  if (r.spp) s.spp = *r.spp;
  if (r.seed) s.seed = *r.seed;
  if (r.adaptive_threshold) s.adaptive_threshold = *r.adaptive_threshold;
  if (r.adaptive_min_spp) s.adaptive_min_spp = *r.adaptive_min_spp;
  if (r.feature_spp) s.feature_spp = *r.feature_spp;
  if (r.edge_spp) s.edge_spp = *r.edge_spp;
  if (r.indirect_samples) s.indirect_samples = *r.indirect_samples;
  if (r.sky_samples) s.sky_samples = *r.sky_samples;
  if (r.hand_spp) s.hand_spp = *r.hand_spp;
  if (r.hand_radius_px) s.hand_radius_px = *r.hand_radius_px;
  if (r.edge_radius_px) s.edge_radius_px = *r.edge_radius_px;
  if (r.sample_all_lights) s.sample_all_lights = *r.sample_all_lights;
  if (r.width) s.width = *r.width;
  if (r.height) s.height = *r.height;
  s.threads = r.threads;
  if (r.material_override) s.material_override = *r.material_override;
  // The denoiser's features, for this frame's denoise or a later `gesturetrace denoise` pass.
  s.denoise_features = denoise_requested(scene, r) || r.denoise_features ||
                       (!r.no_denoise && scene.output.denoise_features);
  s.motion_vectors = s.denoise_features;  // for `denoise --temporal`
  return s;
}

namespace {

formats::OutputOptions output_options(const Scene& scene, const RenderRequest& r) {
  const OutputSettings& out = scene.output;
  formats::OutputOptions oo;
  oo.format = r.format.value_or(out.format);
  oo.exr.compression = formats::exr_compression_string(out.compression);
  oo.exr.deterministic_metadata = r.reproducible;
  oo.exr.noise_aovs = out.noise_aovs || r.noise_aovs;
  oo.png.bits = out.png_bits;
  oo.png.view = r.view.value_or(out.view);
  oo.png.exposure_stops = static_cast<float>(out.exposure);
  oo.png.burn_label = out.burn_labels && !r.no_labels && scene.decoding.has_value();
  oo.png.deterministic_metadata = r.reproducible;
  return oo;
}

}  // namespace

RenderOutcome run_render_job(const Scene& scene, const RenderRequest& request, RenderObserver& observer,
                             const std::atomic<bool>* cancel) {
  const auto cancelled = [&] { return cancel && cancel->load(); };
  const int n = scene.sequence.frame_count();
  render::RenderParts parts = scene.render;
  parts.settings = effective_settings(scene, request);
  // A crop renders crop.size x crop.size pixels of the frame the resolution describes (pipeline/scene_frames.h).
  const int full_width = parts.settings.width, full_height = parts.settings.height;
  const int crop = scene.output.crop.size;
  if (crop > 0) parts.settings.width = parts.settings.height = crop;
  const render::RenderSettings& settings = parts.settings;
  // Resolution x spp, after the command line's overrides, before any film is allocated (issue 18); with
  // edge or hand samples the worst case, every pixel on an edge or the hand.
  const int pixel_spp = std::max({settings.spp, settings.edge_spp, settings.hand_spp});
  const char* const which = pixel_spp == settings.spp        ? " spp"
                            : pixel_spp == settings.edge_spp ? " spp (edge_spp)"
                                                             : " spp (hand_spp)";
  check_limit(scene.path, "/render", "samples_per_frame", int64_t{settings.width} * settings.height * pixel_spp,
              std::to_string(settings.width) + "x" + std::to_string(settings.height) + " pixels at " +
                  std::to_string(pixel_spp) + which);
  const bool denoise = denoise_requested(scene, request);
  const std::vector<int> frames =
      parse_frame_spec(request.frames.empty() ? "1-" + std::to_string(n) : request.frames, 1, n);

  const std::string folder = request.output_folder.empty() ? scene.output.folder : request.output_folder;
  if (folder.empty())
    throw InputError(scene.path, "/output/folder", "no output folder: give -o DIR or output.folder in the scene");
  // The scene's own output folder is a write the scene's author chose (issue 18): it must lie inside the
  // allowed roots or below the working directory (the shipped scenes write ../out/<name> run from the
  // project folder). -o is the operator's choice and is not checked.
  if (request.output_folder.empty()) {
    std::error_code ec;
    const auto cwd = canonical_root(std::filesystem::current_path(ec));
    if (const auto why = confinement_error(folder, cwd ? std::vector{*cwd} : std::vector<std::filesystem::path>{}))
      throw InputError(scene.path, "/output/folder", "path " + quote(folder, 120) + " " + *why);
  }
  const formats::FrameWriter writer(folder, scene.output.name, output_options(scene, request));
  formats::remove_stray_temp_files(writer.folder(), formats::StrayScope::kDeadProcesses);
  const formats::LabelsSidecar sidecar(writer.folder());
  const bool annotate = request.annotations || scene.output.annotations;
  const formats::AnnotationSidecar annotation_sidecar(writer.folder());

  RenderOutcome outcome;
  outcome.frames_requested = static_cast<int>(frames.size());
  observer.start(outcome.frames_requested);
  std::vector<int> todo;
  for (int f : frames) {
    if (request.skip_existing && writer.exists(f))
      observer.frame_skipped(f);
    else
      todo.push_back(f);
  }
  if (todo.empty()) {
    // Nothing to render, but a run killed before its last merge left labels.csv/json behind the rows.
    if (!sidecar.rows().empty()) sidecar.rebuild();
    if (annotate && !annotation_sidecar.rows().empty()) annotation_sidecar.rebuild();
    return outcome;
  }

  // A signal during set-up (BVH builds take a while on a big scene) stops before the next step.
  const auto stop_early = [&] {
    outcome.interrupted = cancelled();
    return outcome.interrupted;
  };
  const std::vector<FrameLabel> labels = decode_sequence(scene, todo.back());
  if (stop_early()) return outcome;
  render::SceneGeometry geometry = scene_geometry(scene);
  // Randomised materials, lights or environment (docs/training-data.md): the renderer of each frame is
  // built from the frame's draws (a BVH build, small next to the frame); the studio rig becomes explicit
  // lights first so they can change. Per-sequence draws build it once.
  const bool look = scene.randomize && look_varies(*scene.randomize);
  if (look && scene.randomize->lights) make_studio_rig_explicit(geometry, parts);
  const SkinnedHand skinned(scene, geometry);
  std::optional<render::Renderer> renderer_slot;
  int look_frame = -1;
  const auto build_renderer = [&](int f) {
    const int draw = look ? randomize_frame(scene, f) : 0;
    if (renderer_slot && draw == look_frame) return;
    if (look) {
      render::SceneGeometry g = geometry;
      render::RenderParts p = parts;
      randomized_look(*scene.randomize, draw, g, p);
      renderer_slot.emplace(g, p);
    } else {
      renderer_slot.emplace(geometry, parts);
    }
    renderer_slot->set_cancel_flag(cancel);
    look_frame = draw;
  };
  build_renderer(todo.front());
  if (stop_early()) return outcome;

  render::FrameBuffers fb;
  // labels.csv/json are merged from the per-frame rows at most every few seconds and at the end, so a
  // 2000-frame run does not re-read every row after every frame. The rows are the truth: any later run
  // (or a kill before the final merge) rebuilds the merged files from them.
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_merge = Clock::now();
  bool merge_pending = false;
  bool annotated_any = false;
  const auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  const Clock::time_point loop_start = Clock::now();
  auto merge_labels = [&] {
    if (!merge_pending) return;
    try {
      sidecar.rebuild();
      merge_pending = false;
    } catch (const std::exception& e) {
      ++outcome.frames_failed;
      observer.message(std::string("labels: ") + e.what());
    }
    last_merge = Clock::now();
  };
  // A frame's file is written on a thread of its own while the next frame renders: the format's encoding
  // (zip, deflate) and the atomic write were a tenth of a 320x240 frame's wall time, with the render
  // threads idle. At most one frame is in flight, packed (formats::EncodedFrame). Its label and annotation
  // rows are recorded after its file, as before, and frame_done follows them (RenderObserver: from that
  // thread). The main thread touches the sidecars (merges) only while no write is in flight.
  struct Written {
    bool ok = false;
    double annotation_seconds = 0;
  };
  Clock::time_point last_done = loop_start;  // only the writer of the frame in flight touches it
  // Declared after everything its task refers to, so that on any way out of this function the future's
  // destructor waits for the task before they go.
  std::future<Written> in_flight;
  const auto finish_in_flight = [&] {
    if (!in_flight.valid()) return;
    const Written w = in_flight.get();
    if (!w.ok) {
      ++outcome.frames_failed;
      return;
    }
    merge_pending = true;
    if (annotate) {
      annotated_any = true;
      outcome.annotation_seconds += w.annotation_seconds;
    }
  };
  for (int f : todo) {
    if (cancelled()) break;
    const auto t0 = Clock::now();
    try {
      build_renderer(f);  // first: the frame's skin vertices, camera and transforms go to this renderer
      render::Renderer& renderer = *renderer_slot;  // this frame's: build_renderer may have replaced it
      for (const SkinnedHand::Deformed& d : skinned.pose(scene, settings, f))
        renderer.set_deformed_vertices(d.instance, d.positions, d.normals);
      if (crop > 0) {
        render::CameraDesc desc = scene_camera(scene, f);
        desc.window = crop_window(scene, f, desc, full_width, full_height);
        renderer.set_camera(desc);
      } else if (camera_varies(scene)) {
        renderer.set_camera(scene_camera(scene, f));
      }
      renderer.set_instance_transforms(instance_transforms(scene, geometry, settings, f));
      if (settings.motion_vectors) {
        // Exact transforms at the previous, this and the next frame time (no shutter).
        render::RenderSettings still = settings;
        still.shutter = 0;
        const auto at = [&](int g) {
          std::vector<Imath::M44d> one;
          for (const auto& steps : instance_transforms(scene, geometry, still, std::clamp(g, 1, n)))
            one.push_back(steps[0]);
          return one;
        };
        renderer.set_neighbour_transforms(at(f - 1), at(f), at(f + 1));
        skinned.set_neighbour_vertices(renderer, scene, settings, f, n);  // skins: from their skinned vertices
      }
      renderer.render(f, fb);
      if (cancelled()) break;
      if (denoise) {
        const render::FrameBuffers* window[] = {&fb};
        fb = denoised_frame(window, 0, request.threads);
      }
      formats::FrameMetadata meta;
      meta.frame = f;
      meta.gesture = gesture_description(scene, f);
      meta.decoded_label = labels[f].label;
      meta.world_to_camera = renderer.camera().world_to_camera();
      meta.world_to_ndc = renderer.camera().world_to_ndc();
      meta.spp = settings.spp;
      meta.adaptive_threshold = settings.adaptive_threshold;
      meta.mean_spp =
          static_cast<double>(renderer.last_sample_count()) / (static_cast<double>(settings.width) * settings.height);
      meta.seed = settings.seed;
      meta.denoised = denoise;
      meta.render_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      formats::EncodedFrame encoded = writer.encode(fb, meta);
      formats::LabelRow row;
      row.frame = f;
      row.file = writer.file_name(f);
      row.gesture = meta.gesture;
      row.decoded_label = labels[f].label;
      row.snapshot = labels[f].snapshot;
      row.fingers_matched = labels[f].fingers_matched;
      // The annotation reads this frame's renderer (camera, transforms) and buffers: computed here, recorded
      // by the writer after the frame's file.
      std::optional<formats::AnnotationRow> annotation;
      double annotation_seconds = 0;
      if (annotate) {
        const auto ta = Clock::now();
        annotation = annotate_frame(scene, renderer, f, row.file, labels[f], fb);
        annotation_seconds = seconds_since(ta);
      }
      finish_in_flight();  // the previous frame's file and rows come first
      if (merge_pending && Clock::now() - last_merge > std::chrono::seconds(5)) merge_labels();
      in_flight = std::async(
          std::launch::async,
          [&sidecar, &annotation_sidecar, &observer, &last_done, &seconds_since, encoded = std::move(encoded),
           row = std::move(row), annotation = std::move(annotation), annotation_seconds, f]() -> Written {
            Written w;
            w.annotation_seconds = annotation_seconds;
            try {
              encoded.write();
              sidecar.record(row, /*rebuild_merged=*/false);
              if (annotation) {
                const auto ta = Clock::now();
                annotation_sidecar.record(*annotation);
                w.annotation_seconds += seconds_since(ta);
              }
              w.ok = true;
              // The frame's share of the loop's wall time: since the previous frame was done (its own span
              // from set-up to written file is longer, by the write that overlapped the next render).
              const Clock::time_point now = Clock::now();
              observer.frame_done(f, std::chrono::duration<double>(now - last_done).count());
              last_done = now;
            } catch (const std::exception& e) {
              observer.message("frame " + std::to_string(f) + " failed: " + e.what());
            } catch (...) {
              observer.message("frame " + std::to_string(f) + " failed: unknown error");
            }
            return w;
          });
    } catch (const std::exception& e) {
      ++outcome.frames_failed;
      observer.message("frame " + std::to_string(f) + " failed: " + e.what());
    }
  }
  finish_in_flight();  // a stop keeps the frame already rendered: its write completes
  merge_labels();
  // The annotation files are merged once, at the end: a merge reads every row (kilobytes each), which
  // for a large data set folder would cost more than the frames. The rows are the truth; whichever farm
  // task merges last (under the folder lock) includes every row recorded before it.
  if (annotate && annotated_any) {
    const auto ta = Clock::now();
    try {
      annotation_sidecar.rebuild();
    } catch (const std::exception& e) {
      ++outcome.frames_failed;
      observer.message(std::string("annotations: ") + e.what());
    }
    outcome.annotation_seconds += seconds_since(ta);
  }
  outcome.frame_seconds = seconds_since(loop_start);
  if (cancelled()) {
    formats::remove_stray_temp_files(writer.folder(), formats::StrayScope::kThisProcess);
    outcome.interrupted = true;
  }
  return outcome;
}

}  // namespace gt::pipeline
