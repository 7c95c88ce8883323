// bench_denoise FRAME.exr [more frames for --temporal]: CPU and wall seconds of the denoiser alone
// (denoise::denoise, no file reading or writing in the timing) on frames rendered with
// --denoise-features, repeated --repeat times; the options can be varied (--stride, --radius, ...) to
// measure their cost and, with -o, to write the denoised colour (linear float RGB EXR) for
// tools/image_agreement. The machine is shared: CPU seconds (process user + sys) are the figure to
// compare, wall seconds are printed beside them.
#include "denoise/denoiser.h"
#include "formats/frame_reader.h"
#include "pipeline/frame_denoise.h"

#include <CLI/CLI.hpp>
#include <OpenImageIO/imageio.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace {

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("bench_denoise: time the denoiser on frames rendered with --denoise-features");
  std::vector<std::string> inputs;
  std::string output;
  int centre = -1, repeat = 3;
  gt::denoise::Options opt;
  app.add_option("frames", inputs, "EXR frames (consecutive; the centre one is denoised)")->required();
  app.add_option("--centre", centre, "index of the frame to denoise (default: the middle one)");
  app.add_option("-o", output, "write the denoised colour of the last run (linear RGB float EXR)");
  app.add_option("--repeat", repeat, "runs to time")->check(CLI::Range(1, 1000));
  app.add_option("--threads", opt.threads, "threads (0 = all)");
  app.add_option("--stride", opt.stride, "collaborative window grid stride")->check(CLI::Range(1, 16));
  app.add_option("--radius", opt.radius, "window radius")->check(CLI::Range(0, 16));
  app.add_option("--patch-radius", opt.patch_radius, "NL-means patch radius")->check(CLI::Range(0, 4));
  app.add_option("--k-small", opt.k_small, "small NL-means bandwidth");
  app.add_option("--k-large", opt.k_large, "large NL-means bandwidth");
  app.add_option("--ridge", opt.ridge, "ridge of the fits, relative to the total weight");
  app.add_option("--ridge-large", opt.ridge_large, "ridge of the large bandwidth's fits");
  app.add_option("--error-radius", opt.error_radius, "SURE box radius")->check(CLI::Range(0, 16));
  app.add_option("--space-time", opt.space_time_windows, "temporal mode: windows on every frame's grid (1, default) or the centre frame's only (0)");
  CLI11_PARSE(app, argc, argv);
  if (centre < 0) centre = static_cast<int>(inputs.size()) / 2;
  if (centre >= static_cast<int>(inputs.size())) {
    std::fprintf(stderr, "bench_denoise: --centre %d: only %zu frames\n", centre, inputs.size());
    return 2;
  }
  std::vector<gt::formats::ReadFrame> read;
  std::vector<gt::denoise::FeatureFrame> frames;
  try {
    for (const std::string& p : inputs) read.push_back(gt::formats::read_exr_frame(p, true));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_denoise: %s\n", e.what());
    return 2;
  }
  for (const auto& r : read) frames.push_back(gt::pipeline::feature_frame(r.film));
  gt::denoise::Result result;
  double best_cpu = 1e30, best_wall = 1e30;
  for (int i = 0; i < repeat; ++i) {
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    result = gt::denoise::denoise(frames, centre, opt);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpu_seconds() - c0;
    best_cpu = std::min(best_cpu, cpu);
    best_wall = std::min(best_wall, wall);
    std::printf("run %d: %.3f s CPU, %.3f s wall\n", i + 1, cpu, wall);
  }
  const auto& f = read[static_cast<size_t>(centre)].film;
  std::printf("{\"width\": %d, \"height\": %d, \"frames\": %zu, \"stride\": %d, \"radius\": %d, \"threads\": %d, "
              "\"best_cpu_s\": %.3f, \"best_wall_s\": %.3f}\n",
              f.width, f.height, frames.size(), opt.stride, opt.radius, opt.threads, best_cpu, best_wall);
  if (!output.empty()) {
    auto out = OIIO::ImageOutput::create(output);
    OIIO::ImageSpec spec(f.width, f.height, 3, OIIO::TypeDesc::FLOAT);
    if (!out || !out->open(output, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, result.color.data())) {
      std::fprintf(stderr, "bench_denoise: %s: cannot write\n", output.c_str());
      return 1;
    }
    out->close();
  }
  return 0;
}
