// Golden-image comparison for regression tests. Default metric is Blender Cycles' (idiff -fail 0.016
// -failpercent 1): a pixel fails if any channel differs by more than 0.016 (about 4/255 in sRGB code
// values); the image fails if more than 1% of pixels fail. A noise-aware alternative (Mitsuba 3's
// per-pixel z-test against a reference with per-pixel variance) is z_test(). docs/output.md says why.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>

namespace gt::golden {

struct CompareThresholds {
  float fail_threshold = 0.016f;  // per-channel absolute difference for a failing pixel
  double fail_fraction = 0.01;    // image fails if more than this fraction of pixels fail
  // Channels to compare, matched by name in both images (EXR channels are stored sorted, so order
  // differs between files); empty = every channel of the test image, all must exist in the reference.
  std::vector<std::string> channels;
};

struct CompareResult {
  bool comparable = false;  // false: different sizes or missing channels (see problem); never passes
  std::string problem;
  double mean_error = 0.0, rms_error = 0.0, max_error = 0.0;
  int max_x = -1, max_y = -1;
  std::string max_channel;
  uint64_t pixels = 0, pixels_failed = 0;
  double fraction_failed = 0.0;
  bool passed = false;
  std::string summary() const;  // one line: "pass: mean 1.2e-05 rms ... max 0.004 at (3,7) G, failed 0/... (0%)"
};

CompareResult compare_images(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference,
                             const CompareThresholds& thresholds = {});

// Reads both files (throws InputError naming a file that cannot be read) and compares them. If the
// comparison fails and diff_path is not empty, writes |test - reference| * diff_scale there.
CompareResult compare_image_files(const std::filesystem::path& test, const std::filesystem::path& reference,
                                  const CompareThresholds& thresholds = {}, const std::filesystem::path& diff_path = {},
                                  float diff_scale = 10.0f);

// |a - b| * scale over the compared channels (alpha, if compared, shown as its difference too).
void write_diff_image(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, const std::filesystem::path& path,
                      float scale = 10.0f, const std::vector<std::string>& channels = {});

// Mitsuba-3-style noise-aware test: per pixel and channel z = (test - reference) / sqrt(variance /
// test_spp), where `variance` is the per-sample variance at that pixel (estimated at high spp with the
// reference). Two-sided p-value; a pixel passes if every channel's p > alpha_sidak, with the Sidak-
// corrected alpha_sidak = 1 - (1 - alpha)^(1 / channel values). Zero variance requires |diff| <= 1e-6.
struct ZTestResult {
  bool comparable = false;
  std::string problem;
  uint64_t pixels = 0, pixels_failed = 0;
  double fraction_passed = 0.0;
  double alpha_sidak = 0.0;
  bool passed = false;
};
ZTestResult z_test(const OIIO::ImageBuf& test, int test_spp, const OIIO::ImageBuf& reference,
                   const OIIO::ImageBuf& variance, double alpha = 0.01, double min_pass_fraction = 0.9975,
                   const std::vector<std::string>& channels = {"R", "G", "B"});

}  // namespace gt::golden
