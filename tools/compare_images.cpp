// compare_images: golden-image check used by the golden tests and tools/update-goldens.sh.
// Default metric is Blender Cycles' (idiff -fail 0.016 -failpercent 1); with --variance it runs the
// Mitsuba-3-style per-pixel z-test instead. Exit 0 pass, 1 fail (also size/channel mismatch),
// 2 unreadable file or bad option. See docs/output.md.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <OpenImageIO/imagebuf.h>

#include "common/input_error.h"
#include "golden/golden_compare.h"

int main(int argc, char** argv) {
  CLI::App app{"Compare a rendered image with a golden reference; exit 0 pass, 1 fail, 2 error."};
  std::string test, reference, diff, variance;
  gt::golden::CompareThresholds t;
  double fail_percent = 1.0, min_pass_percent = 99.75, alpha = 0.01;
  float scale = 10.0f;
  int spp = 0;
  app.add_option("test", test, "rendered image")->required();
  app.add_option("reference", reference, "golden image")->required();
  app.add_option("--fail", t.fail_threshold, "per-channel difference for a failing pixel")->capture_default_str();
  app.add_option("--failpercent", fail_percent, "percent of failing pixels that fails the image")
      ->capture_default_str();
  app.add_option("--channels", t.channels, "channels to compare, by name (default: all of the test image)")
      ->delimiter(',');
  app.add_option("--diff", diff, "write |test - reference| * scale here when the check fails");
  app.add_option("--scale", scale, "diff image scale")->capture_default_str();
  app.add_option("--variance", variance, "per-sample variance image of the reference: use the z-test");
  app.add_option("--spp", spp, "samples per pixel of the test image (z-test)");
  app.add_option("--alpha", alpha, "z-test significance before Sidak correction")->capture_default_str();
  app.add_option("--min-pass", min_pass_percent, "z-test: percent of pixels that must pass")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : gt::kExitInput;
  }
  t.fail_fraction = fail_percent / 100.0;
  try {
    if (!variance.empty()) {
      if (spp <= 0) throw gt::InputError("", "--spp", "the z-test needs the test image's samples per pixel");
      const auto load = [](const std::string& p) {
        OIIO::ImageBuf img(p);
        if (!img.read(0, 0, true, OIIO::TypeDesc::FLOAT))
          throw gt::InputError(p, "", "cannot read image: " + img.geterror());
        return img;
      };
      const std::vector<std::string> ch = t.channels.empty() ? std::vector<std::string>{"R", "G", "B"} : t.channels;
      const auto r =
          gt::golden::z_test(load(test), spp, load(reference), load(variance), alpha, min_pass_percent / 100.0, ch);
      if (!r.comparable) {
        std::printf("fail: %s\n", r.problem.c_str());
        return gt::kExitFrameFailed;
      }
      std::printf("%s: z-test %.4f%% of %llu pixels pass (need %.2f%%), Sidak alpha %.3g\n", r.passed ? "pass" : "fail",
                  100.0 * r.fraction_passed, static_cast<unsigned long long>(r.pixels), min_pass_percent,
                  r.alpha_sidak);
      return r.passed ? gt::kExitOk : gt::kExitFrameFailed;
    }
    const auto r = gt::golden::compare_image_files(test, reference, t, diff, scale);
    std::printf("%s%s\n", r.summary().c_str(),
                (!r.passed && !diff.empty() && r.comparable) ? (" diff: " + diff).c_str() : "");
    return r.passed ? gt::kExitOk : gt::kExitFrameFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_images: %s\n", e.what());
    return gt::kExitInput;
  }
}
