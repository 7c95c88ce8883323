// Label burn-in (paper Fig. 1d): changes pixels only inside the bottom band, draws something
// readable there, fails loudly without its font, and is applied to PNG only when enabled.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebufalgo.h>

#include "formats/frame_writer.h"
#include "formats/label_overlay.h"

using namespace gt::formats;

namespace {
OIIO::ImageBuf grey_image(int w, int h, int nch) {
  OIIO::ImageBuf img(OIIO::ImageSpec(w, h, nch, OIIO::TypeDesc::FLOAT));
  std::vector<float> v(nch, 0.4f);
  if (nch == 4) v[3] = 1.0f;
  OIIO::ImageBufAlgo::fill(img, v);
  return img;
}
}  // namespace

TEST(LabelOverlay, ChangesOnlyTheBottomBand) {
  for (int nch : {3, 4}) {
    const int w = 320, h = 180;
    OIIO::ImageBuf img = grey_image(w, h, nch);
    const OIIO::ImageBuf before(img);
    burn_label(img, "peace", LabelStyle{});
    const LabelBand band = label_band(w, h);
    EXPECT_GT(band.y_begin, h * 3 / 4) << "band sits near the bottom";
    EXPECT_LT(band.y_end, h);
    int changed = 0, bright = 0, dark = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float a[4], b[4];
        img.getpixel(x, y, a, nch);
        before.getpixel(x, y, b, nch);
        bool diff = false;
        for (int c = 0; c < nch; ++c) diff |= a[c] != b[c];
        if (!diff) continue;
        ++changed;
        EXPECT_TRUE(y >= band.y_begin && y < band.y_end) << "pixel (" << x << "," << y << ") outside band";
        bright += a[0] > 0.9f;
        dark += a[0] < 0.3f;
      }
    EXPECT_GT(bright, 40) << "white glyph pixels";
    EXPECT_GT(dark, 200) << "dark backing";
    // Centred: the changed columns are symmetric about the middle within a few pixels.
    int xmin = w, xmax = -1;
    for (int y = band.y_begin; y < band.y_end; ++y)
      for (int x = 0; x < w; ++x) {
        float a[4];
        img.getpixel(x, y, a, nch);
        if (a[0] != 0.4f) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      }
    EXPECT_NEAR((xmin + xmax) / 2.0, w / 2.0, 3.0);
  }
}

TEST(LabelOverlay, FontScalesWithImageHeight) {
  const LabelBand small = label_band(640, 360), large = label_band(1920, 1080);
  const double ratio = static_cast<double>(large.y_end - large.y_begin) / (small.y_end - small.y_begin);
  EXPECT_NEAR(ratio, 3.0, 0.4);
}

// A frame a few pixels high has no room for the band (found by the hostile-input suite: `render` and
// `denoise` of a 6x4 scene aborted in OIIO's iterator over the empty backing region); the label is
// clipped, nothing crashes.
TEST(LabelOverlay, FramesTooSmallForTheBandDoNotCrash) {
  for (const auto& [w, h] : {std::pair{6, 4}, std::pair{1, 1}, std::pair{400, 2}, std::pair{2, 300}, std::pair{20, 8},
                             std::pair{64, 12}, std::pair{30, 16}, std::pair{8, 6}}) {
    OIIO::ImageBuf img = grey_image(w, h, 4);
    EXPECT_NO_THROW(burn_label(img, "two", LabelStyle{})) << w << "x" << h;
  }
}

TEST(LabelOverlay, EmptyTextDrawsNothing) {
  OIIO::ImageBuf img = grey_image(64, 64, 3);
  const OIIO::ImageBuf before(img);
  burn_label(img, "", LabelStyle{});
  EXPECT_EQ(OIIO::ImageBufAlgo::compare(img, before, 0.0f, 0.0f).maxerror, 0.0);
}

TEST(LabelOverlay, MissingFontFailsClearly) {
  LabelStyle s;
  s.font = "NoSuchFontGesturetrace";
  OIIO::ImageBuf img = grey_image(64, 64, 3);
  try {
    burn_label(img, "one", s);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("NoSuchFontGesturetrace"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_label_font(s), std::runtime_error);
  EXPECT_NO_THROW(check_label_font(LabelStyle{}));
}

TEST(LabelOverlay, PngOnlyWhenEnabled) {
  gt::render::FrameBuffers f;
  f.resize(160, 90);
  for (size_t i = 0; i < 160 * 90; ++i) f.rgba[4 * i + 3] = 1.0f;
  FrameMetadata m;
  m.decoded_label = "three";
  PngOptions on, off;
  off.burn_label = false;
  const OIIO::ImageBuf a = png_display_image(f, m, on), b = png_display_image(f, m, off);
  const auto band = label_band(160, 90);
  const auto rows = [](int y0, int y1) { return OIIO::ROI(0, 160, y0, y1, 0, 1, 0, 4); };
  EXPECT_GT(OIIO::ImageBufAlgo::compare(a, b, 0.0f, 0.0f, rows(band.y_begin, band.y_end)).maxerror, 0.5);
  EXPECT_EQ(OIIO::ImageBufAlgo::compare(a, b, 0.0f, 0.0f, rows(0, band.y_begin)).maxerror, 0.0);
  EXPECT_EQ(OIIO::ImageBufAlgo::compare(a, b, 0.0f, 0.0f, rows(band.y_end, 90)).maxerror, 0.0);
}
