// image_agreement A.exr B.exr: how closely two renders of the same frame agree (issue 5 benchmark: each
// renderer against its own high-sample reference, and gesturetrace against Blender Cycles). Prints one
// JSON line: RMSE, RMSE relative to B's mean, mean relative luminance difference, mean levels and ratio.
// Images are read as linear float RGB with OpenImageIO (channels looked up by name, alpha ignored).
// --roi X0,Y0,X1,Y1 restricts every number to the pixels x0 <= x < x1, y0 <= y < y1 (e.g. a flat lit wall).
// Also rel_mse (mean of (a - b)^2 / (b^2 + 0.01), linear) and ssim (display luminance), see
// golden/image_metrics.h.
//
// image_agreement --flicker A1 A2 ... [--reference R1 R2 ...] [--roi ...]: the flicker figure (mean
// absolute frame-to-frame difference of display values) of a sequence of held frames, and of the
// reference sequence with the ratio when given (docs/denoising.md).
#include "golden/image_metrics.h"

#include <OpenImageIO/imagebuf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

bool read_rgb(const std::string& path, int& w, int& h, std::vector<float>& rgb) {
  OIIO::ImageBuf buf(path);
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    std::fprintf(stderr, "image_agreement: %s: %s\n", path.c_str(), buf.geterror().c_str());
    return false;
  }
  const OIIO::ImageSpec& spec = buf.spec();
  int ch[3];
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) {
    ch[c] = spec.channelindex(names[c]);
    if (ch[c] < 0) {
      std::fprintf(stderr, "image_agreement: %s has no channel %s\n", path.c_str(), names[c]);
      return false;
    }
  }
  w = spec.width;
  h = spec.height;
  std::vector<float> all(static_cast<size_t>(w) * h * spec.nchannels);
  buf.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, all.data());
  rgb.resize(static_cast<size_t>(w) * h * 3);
  for (size_t p = 0; p < static_cast<size_t>(w) * h; ++p)
    for (int c = 0; c < 3; ++c) rgb[3 * p + c] = all[p * spec.nchannels + ch[c]];
  return true;
}

double luminance(const float* c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

}  // namespace

int flicker_main(int argc, char** argv) {
  std::vector<std::string> seq, ref;
  gt::golden::Region region;
  bool in_ref = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reference") {
      in_ref = true;
    } else if (a == "--roi" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%d,%d,%d,%d", &region.x0, &region.y0, &region.x1, &region.y1) != 4) {
        std::fprintf(stderr, "image_agreement: --roi wants X0,Y0,X1,Y1, got '%s'\n", argv[i]);
        return 2;
      }
    } else {
      (in_ref ? ref : seq).push_back(a);
    }
  }
  if (seq.size() < 2 || (in_ref && ref.size() < 2)) {
    std::fprintf(stderr, "usage: image_agreement --flicker A1 A2 ... [--reference R1 R2 ...] [--roi X0,Y0,X1,Y1]\n");
    return 2;
  }
  int w = 0, h = 0;
  const auto load = [&](const std::vector<std::string>& names, std::vector<std::vector<float>>& out) {
    for (const std::string& name : names) {
      int fw, fh;
      out.emplace_back();
      if (!read_rgb(name, fw, fh, out.back())) return false;
      if (w == 0) w = fw, h = fh;
      if (fw != w || fh != h) {
        std::fprintf(stderr, "image_agreement: %s: size %dx%d differs from %dx%d\n", name.c_str(), fw, fh, w, h);
        return false;
      }
    }
    return true;
  };
  std::vector<std::vector<float>> a, b;
  if (!load(seq, a) || !load(ref, b)) return 4;
  try {
    const double fa = gt::golden::flicker(a, w, h, region);
    if (b.empty()) {
      std::printf("{\"frames\": %zu, \"flicker\": %.6g}\n", a.size(), fa);
    } else {
      const double fb = gt::golden::flicker(b, w, h, region);
      std::printf("{\"frames\": %zu, \"flicker\": %.6g, \"reference_flicker\": %.6g, \"ratio\": %.6g}\n", a.size(), fa,
                  fb, fa / std::max(fb, 1e-12));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "image_agreement: %s\n", e.what());
    return 2;
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--flicker") return flicker_main(argc, argv);
  int roi[4] = {0, 0, -1, -1};
  if (argc == 5 && std::string(argv[3]) == "--roi") {
    if (std::sscanf(argv[4], "%d,%d,%d,%d", &roi[0], &roi[1], &roi[2], &roi[3]) != 4 || roi[0] < 0 || roi[1] < 0 ||
        roi[2] <= roi[0] || roi[3] <= roi[1]) {
      std::fprintf(stderr, "image_agreement: --roi wants X0,Y0,X1,Y1 with X0 < X1, Y0 < Y1, got '%s'\n", argv[4]);
      return 2;
    }
    argc = 3;
  }
  if (argc != 3) {
    std::fprintf(
        stderr, "usage: image_agreement A.exr B.exr [--roi X0,Y0,X1,Y1]   (B is the reference for relative numbers)\n");
    return 2;
  }
  int wa, ha, wb, hb;
  std::vector<float> a, b;
  if (!read_rgb(argv[1], wa, ha, a) || !read_rgb(argv[2], wb, hb, b)) return 4;
  if (wa != wb || ha != hb) {
    std::fprintf(stderr, "image_agreement: sizes differ (%dx%d vs %dx%d)\n", wa, ha, wb, hb);
    return 3;
  }
  if (roi[2] < 0) roi[2] = wa, roi[3] = ha;
  if (roi[2] > wa || roi[3] > ha) {
    std::fprintf(stderr, "image_agreement: --roi reaches past the %dx%d image\n", wa, ha);
    return 2;
  }
  const size_t n = static_cast<size_t>(roi[2] - roi[0]) * (roi[3] - roi[1]);
  double se = 0, sum_a = 0, sum_b = 0, rel = 0;
  size_t finite = 0;
  for (size_t k = 0; k < n; ++k) {
    const size_t rw = static_cast<size_t>(roi[2] - roi[0]);
    const size_t p = (roi[1] + k / rw) * static_cast<size_t>(wa) + roi[0] + k % rw;
    const float* pa = &a[3 * p];
    const float* pb = &b[3 * p];
    bool ok = true;
    for (int c = 0; c < 3; ++c) ok &= std::isfinite(pa[c]) && std::isfinite(pb[c]);
    if (!ok) continue;
    ++finite;
    for (int c = 0; c < 3; ++c) se += double(pa[c] - pb[c]) * (pa[c] - pb[c]);
    const double la = luminance(pa), lb = luminance(pb);
    sum_a += la;
    sum_b += lb;
    // Symmetric relative difference with a floor so black background pixels do not dominate.
    rel += std::abs(la - lb) / std::max(0.5 * (la + lb), 0.01);
  }
  const double rmse = std::sqrt(se / (3.0 * std::max<size_t>(finite, 1)));
  const double mean_a = sum_a / std::max<size_t>(finite, 1), mean_b = sum_b / std::max<size_t>(finite, 1);
  const gt::golden::Region region{roi[0], roi[1], roi[2], roi[3]};
  const double rel_mse = gt::golden::rel_mse(a, b, wa, ha, region), ssim = gt::golden::ssim(a, b, wa, ha, region);
  std::printf(
      "{\"a\": \"%s\", \"b\": \"%s\", \"rmse\": %.6g, \"rel_rmse\": %.6g, \"mean_rel_diff\": %.6g, "
      "\"mean_a\": %.6g, \"mean_b\": %.6g, \"mean_ratio\": %.6g, \"nonfinite\": %zu, \"rel_mse\": %.6g, "
      "\"ssim\": %.6g}\n",
      argv[1], argv[2], rmse, rmse / std::max(mean_b, 1e-12), rel / std::max<size_t>(finite, 1), mean_a, mean_b,
      mean_a / std::max(mean_b, 1e-12), n - finite, rel_mse, ssim);
  return 0;
}
