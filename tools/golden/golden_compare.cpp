// Golden-image comparison (see golden_compare.h): OIIO ImageBufAlgo::compare with Cycles' thresholds,
// diff images for failures, and a Mitsuba-3-style per-pixel z-test.
#include "golden/golden_compare.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <OpenImageIO/imagebufalgo.h>

#include "common/input_error.h"
#include "formats/atomic_file.h"

namespace gt::golden {
namespace fs = std::filesystem;
namespace IBA = OIIO::ImageBufAlgo;

namespace {

// Float copy of img holding `names` in that order; returns false (and sets problem) if one is missing.
bool select_channels(const OIIO::ImageBuf& img, const std::vector<std::string>& names, OIIO::ImageBuf& out,
                     std::string& problem, const char* which) {
  std::vector<int> order;
  for (const auto& n : names) {
    const int c = img.spec().channelindex(n);
    if (c < 0) {
      problem = std::string(which) + " image has no channel \"" + n + "\"";
      return false;
    }
    order.push_back(c);
  }
  OIIO::ImageBuf sel = IBA::channels(img, static_cast<int>(order.size()), order, {}, names);
  out =
      OIIO::ImageBuf(OIIO::ImageSpec(sel.spec().width, sel.spec().height, sel.spec().nchannels, OIIO::TypeDesc::FLOAT));
  out.specmod().channelnames = names;
  if (!out.copy_pixels(sel)) {
    problem = std::string(which) + " image: " + out.geterror();
    return false;
  }
  return true;
}

std::vector<std::string> names_for(const OIIO::ImageBuf& test, const std::vector<std::string>& requested) {
  return requested.empty() ? test.spec().channelnames : requested;
}

bool prepare(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, const std::vector<std::string>& names,
             OIIO::ImageBuf& a, OIIO::ImageBuf& b, std::string& problem) {
  const auto& ts = test.spec();
  const auto& rs = reference.spec();
  if (ts.width != rs.width || ts.height != rs.height) {
    problem = "size mismatch: test " + std::to_string(ts.width) + "x" + std::to_string(ts.height) + ", reference " +
              std::to_string(rs.width) + "x" + std::to_string(rs.height);
    return false;
  }
  return select_channels(test, names, a, problem, "test") && select_channels(reference, names, b, problem, "reference");
}

OIIO::ImageBuf read_image(const fs::path& p) {
  OIIO::ImageBuf img(p.string());
  if (!img.read(0, 0, true, OIIO::TypeDesc::FLOAT))
    throw InputError(p.string(), "", "cannot read image: " + img.geterror());
  return img;
}

}  // namespace

std::string CompareResult::summary() const {
  if (!comparable) return "fail: " + problem;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: mean %.3g rms %.3g max %.3g at (%d,%d) %s, failed %llu/%llu pixels (%.3g%%)",
                passed ? "pass" : "fail", mean_error, rms_error, max_error, max_x, max_y, max_channel.c_str(),
                static_cast<unsigned long long>(pixels_failed), static_cast<unsigned long long>(pixels),
                100.0 * fraction_failed);
  return buf;
}

CompareResult compare_images(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, const CompareThresholds& t) {
  CompareResult r;
  const auto names = names_for(test, t.channels);
  OIIO::ImageBuf a, b;
  if (!prepare(test, reference, names, a, b, r.problem)) return r;
  r.comparable = true;
  // warnthresh = failthresh: we use only the fail count.
  const OIIO::ImageBufAlgo::CompareResults c = IBA::compare(a, b, t.fail_threshold, t.fail_threshold);
  // Note: OIIO 2.4 sets CompareResults::error whenever any value fails the threshold (measured), so
  // it is not an I/O error flag; prepare() already checked sizes and channels.
  r.mean_error = c.meanerror;
  r.rms_error = c.rms_error;
  r.max_error = c.maxerror;
  r.max_x = c.maxx;
  r.max_y = c.maxy;
  r.max_channel = c.maxc >= 0 && c.maxc < static_cast<int>(names.size()) ? names[c.maxc] : "";
  r.pixels = static_cast<uint64_t>(a.spec().width) * static_cast<uint64_t>(a.spec().height);
  r.pixels_failed = c.nfail;  // OIIO counts a pixel once however many of its channels fail
  r.fraction_failed = r.pixels ? static_cast<double>(r.pixels_failed) / static_cast<double>(r.pixels) : 0.0;
  r.passed = std::isfinite(r.max_error) && r.fraction_failed <= t.fail_fraction;
  return r;
}

void write_diff_image(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, const fs::path& path, float scale,
                      const std::vector<std::string>& channels) {
  OIIO::ImageBuf x, y;
  std::string problem;
  if (!prepare(a, b, names_for(a, channels), x, y, problem))
    throw std::runtime_error(path.string() + ": cannot write diff image: " + problem);
  OIIO::ImageBuf diff = IBA::absdiff(x, y);
  diff = IBA::mul(diff, scale);
  formats::write_file_atomically(path, [&](const fs::path& temp) {
    // The plugin is chosen by the final name's extension, not the temporary's.
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) throw std::runtime_error("no writer for this extension");
    OIIO::ImageSpec spec = diff.spec();
    if (path.extension() != ".exr") spec.set_format(OIIO::TypeDesc::UINT8);
    if (!out->open(temp.string(), spec)) throw std::runtime_error(out->geterror());
    if (!diff.write(out.get())) throw std::runtime_error(diff.geterror());
    out->close();
  });
}

CompareResult compare_image_files(const fs::path& test, const fs::path& reference, const CompareThresholds& t,
                                  const fs::path& diff_path, float diff_scale) {
  const OIIO::ImageBuf a = read_image(test);
  const OIIO::ImageBuf b = read_image(reference);
  CompareResult r = compare_images(a, b, t);
  if (!r.passed && r.comparable && !diff_path.empty()) write_diff_image(a, b, diff_path, diff_scale, t.channels);
  return r;
}

ZTestResult z_test(const OIIO::ImageBuf& test, int test_spp, const OIIO::ImageBuf& reference,
                   const OIIO::ImageBuf& variance, double alpha, double min_pass_fraction,
                   const std::vector<std::string>& channels) {
  ZTestResult r;
  OIIO::ImageBuf a, b, v, unused;
  if (test_spp <= 0) {
    r.problem = "test_spp must be positive";
    return r;
  }
  if (!prepare(test, reference, channels, a, b, r.problem)) return r;
  if (!prepare(variance, reference, channels, v, unused, r.problem)) {
    r.problem = "variance: " + r.problem;
    return r;
  }
  r.comparable = true;
  const int nch = static_cast<int>(channels.size());
  r.pixels = static_cast<uint64_t>(a.spec().width) * static_cast<uint64_t>(a.spec().height);
  const double values = static_cast<double>(r.pixels) * nch;
  r.alpha_sidak = 1.0 - std::pow(1.0 - alpha, 1.0 / values);
  const float* pa = static_cast<const float*>(a.localpixels());
  const float* pb = static_cast<const float*>(b.localpixels());
  const float* pv = static_cast<const float*>(v.localpixels());
  for (uint64_t i = 0; i < r.pixels; ++i) {
    bool ok = true;
    for (int c = 0; c < nch && ok; ++c) {
      const size_t k = i * nch + c;
      const double d = static_cast<double>(pa[k]) - pb[k];
      const double var = std::max(0.0, static_cast<double>(pv[k])) / test_spp;
      if (!std::isfinite(d))
        ok = false;
      else if (var <= 0.0)
        ok = std::abs(d) <= 1e-6;
      else
        ok = std::erfc(std::abs(d) / std::sqrt(2.0 * var)) > r.alpha_sidak;  // two-sided p-value
    }
    if (!ok) ++r.pixels_failed;
  }
  r.fraction_passed = r.pixels ? 1.0 - static_cast<double>(r.pixels_failed) / static_cast<double>(r.pixels) : 1.0;
  r.passed = r.fraction_passed >= min_pass_fraction;
  return r;
}

}  // namespace gt::golden
