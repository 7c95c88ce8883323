// The denoise pass over a frame folder (pipeline/denoise_job.h).
#include "pipeline/denoise_job.h"

#include "common/input_error.h"
#include "formats/atomic_file.h"
#include "formats/frame_reader.h"
#include "formats/frame_writer.h"
#include "pipeline/frame_denoise.h"

#include <chrono>
#include <filesystem>
#include <map>
#include <vector>

namespace gt::pipeline {
namespace fs = std::filesystem;

namespace {

struct FrameFile {
  fs::path path;
  std::string prefix;  // the name before the frame number, e.g. "counting."
  size_t digits = 0;
};

// "counting.0017.exr" -> 17 (the trailing digits of the stem); -1 if none.
int frame_number(const fs::path& p, FrameFile& info) {
  const std::string stem = p.stem().string();
  size_t i = stem.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(stem[i - 1]))) --i;
  if (i == stem.size() || stem.size() - i > 8) return -1;
  info.prefix = stem.substr(0, i);
  info.digits = stem.size() - i;
  return std::stoi(stem.substr(i));
}

std::string expected_name(const FrameFile& like, int frame) {
  std::string num = std::to_string(frame);
  if (num.size() < like.digits) num.insert(0, like.digits - num.size(), '0');
  return like.prefix + num + ".exr";
}

}  // namespace

RenderOutcome run_denoise_job(const DenoiseRequest& req, RenderObserver& observer, const std::atomic<bool>* cancel) {
  const auto cancelled = [&] { return cancel && cancel->load(); };
  const fs::path in_folder(req.folder);
  std::error_code ec;
  if (!fs::is_directory(in_folder, ec)) throw InputError(req.folder, "", "not a folder of rendered EXR frames");
  const fs::path out_folder = req.output_folder.empty() ? in_folder / "denoised" : fs::path(req.output_folder);
  if (fs::exists(out_folder, ec) && fs::equivalent(out_folder, in_folder, ec))
    throw InputError(out_folder.string(), "-o", "the output folder must not be the input folder");

  // 1. Every input frame, checked before anything is written.
  std::map<int, FrameFile> files;
  for (const auto& e : fs::directory_iterator(in_folder)) {
    const fs::path& p = e.path();
    if (p.extension() != ".exr" || p.filename().string().front() == '.' || !e.is_regular_file()) continue;
    FrameFile info;
    info.path = p;
    const int f = frame_number(p, info);
    if (f < 0) throw InputError(p.string(), "file name", "no frame number before .exr (expected e.g. name.0001.exr)");
    if (files.count(f))
      throw InputError(p.string(), "file name", "frame " + std::to_string(f) + " also in " + files[f].path.string());
    files[f] = info;
  }
  if (files.empty()) throw InputError(req.folder, "", "no EXR frames (*.exr) in the folder");
  int width = 0, height = 0;
  std::string first;
  for (const auto& [f, info] : files) {
    const formats::ExrHeader h = formats::read_exr_header(info.path);
    const std::string missing = formats::missing_denoise_channel(h);
    if (!missing.empty())
      throw InputError(info.path.string(), "layer " + missing.substr(0, missing.find('.')),
                       "missing channel " + missing + " (render with --denoise-features or output.denoise_features)");
    if (first.empty()) {
      width = h.width;
      height = h.height;
      first = info.path.filename().string();
    } else if (h.width != width || h.height != height) {
      throw InputError(info.path.string(), "size",
                       std::to_string(h.width) + "x" + std::to_string(h.height) + " differs from " + first + "'s " +
                           std::to_string(width) + "x" + std::to_string(height));
    }
  }
  const int lo = files.begin()->first, hi = files.rbegin()->first;
  if (req.temporal > 0)
    for (int f = lo; f <= hi; ++f)
      if (!files.count(f))
        throw InputError((in_folder / expected_name(files.begin()->second, f)).string(), "",
                         "frame " + std::to_string(f) + " is missing: --temporal needs every frame from " +
                             std::to_string(lo) + " to " + std::to_string(hi));

  fs::create_directories(out_folder, ec);
  if (ec) throw InputError(out_folder.string(), "-o", "cannot create the output folder: " + ec.message());
  formats::remove_stray_temp_files(out_folder, formats::StrayScope::kDeadProcesses);
  formats::ExrOptions exr;
  exr.deterministic_metadata = req.reproducible;
  formats::PngOptions png;
  png.view = req.view;
  png.deterministic_metadata = req.reproducible;
  png.burn_label = !req.no_labels;
  if (req.png && png.burn_label) formats::check_label_font(png.label_style);

  RenderOutcome outcome;
  outcome.frames_requested = 0;
  for (const auto& entry : files)
    outcome.frames_requested += req.last == 0 || (entry.first >= req.first && entry.first <= req.last);
  observer.start(outcome.frames_requested);
  std::map<int, formats::ReadFrame> cache;  // the input frames of the current windows, read once each
  using Clock = std::chrono::steady_clock;
  if (req.last > 0 && (req.first < lo || req.last > hi || req.first > req.last))
    throw InputError("", "--frames",
                     std::to_string(req.first) + "-" + std::to_string(req.last) + " is outside the folder's frames " +
                         std::to_string(lo) + "-" + std::to_string(hi));
  // The temporal blend's radius: with --temporal, each frame's denoised colour is then blended with its
  // neighbours' (denoise::temporal_blend).
  const int blend = req.temporal > 0 ? req.blend : 0;
  // The input frame g (read once while the windows need it).
  const auto input = [&](int g) -> const formats::ReadFrame& {
    if (!cache.count(g)) cache.emplace(g, formats::read_exr_frame(files.at(g).path, true));
    return cache.at(g);
  };
  // The input frames of g's window g-N .. g+N (clamped to the sequence); earlier inputs are dropped.
  const auto window_of = [&](int g, int& centre) {
    const int a = std::max(lo, g - req.temporal), b = std::min(hi, g + req.temporal);
    for (auto it = cache.begin(); it != cache.end();) it = it->first < a ? cache.erase(it) : std::next(it);
    std::vector<const render::FrameBuffers*> window;
    for (int k = a; k <= b; ++k) {
      if (!files.count(k)) continue;  // without --temporal the window is the frame alone
      if (k == g) centre = static_cast<int>(window.size());
      window.push_back(&input(k).film);
    }
    return window;
  };
  // With the blend: frame g's first pass (colour, error, ids), computed once while the blend needs it.
  std::map<int, DenoisedFrame> denoised;
  const auto first_pass = [&](int g) -> const DenoisedFrame& {
    if (auto it = denoised.find(g); it != denoised.end()) return it->second;
    int centre = 0;
    const std::vector<const render::FrameBuffers*> window = window_of(g, centre);
    return denoised.emplace(g, denoised_colour(window, centre, req.threads)).first->second;
  };
  for (const auto& [f, info] : files) {
    if (cancelled()) break;
    if (req.last > 0 && (f < req.first || f > req.last)) continue;
    const fs::path out_exr = out_folder / info.path.filename();
    const fs::path out_png = out_folder / (info.path.stem().string() + ".png");
    if (req.skip_existing && fs::is_regular_file(out_exr, ec) && (!req.png || fs::is_regular_file(out_png, ec))) {
      observer.frame_skipped(f);
      continue;
    }
    const auto t0 = Clock::now();
    try {
      render::FrameBuffers out;
      if (blend == 0) {
        int centre = 0;
        const std::vector<const render::FrameBuffers*> window = window_of(f, centre);
        out = denoised_frame(window, centre, req.threads);
      } else {
        const int a = std::max(lo, f - blend), b = std::min(hi, f + blend);
        for (auto it = denoised.begin(); it != denoised.end();) it = it->first < a ? denoised.erase(it) : std::next(it);
        std::vector<const DenoisedFrame*> window;
        int centre = 0;
        for (int g = a; g <= b; ++g) {
          if (g == f) centre = static_cast<int>(window.size());
          window.push_back(&first_pass(g));
        }
        out = blended_frame(input(f).film, window, centre, req.threads);
      }
      formats::FrameMetadata meta = input(f).meta;
      meta.denoised = true;
      meta.render_seconds = -1.0;
      formats::write_exr(out, meta, exr, out_exr);
      if (req.png) {
        formats::PngOptions p = png;
        p.burn_label = png.burn_label && !meta.decoded_label.empty();
        formats::write_png(out, meta, p, out_png);
      }
      observer.frame_done(f, std::chrono::duration<double>(Clock::now() - t0).count());
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      ++outcome.frames_failed;
      observer.message("frame " + std::to_string(f) + " failed: " + e.what());
    }
  }
  if (cancelled()) {
    formats::remove_stray_temp_files(out_folder, formats::StrayScope::kThisProcess);
    outcome.interrupted = true;
  }
  return outcome;
}

}  // namespace gt::pipeline
