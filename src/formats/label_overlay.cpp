// Decoded-label burn-in for PNG frames (paper Fig. 1d); see label_overlay.h.
#include "formats/label_overlay.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imagebufalgo.h>

namespace gt::formats {

namespace {

struct Layout {
  int font_px = 0;
  int pad = 0;
  int band_top = 0, band_bottom = 0;  // backing rows [top, bottom)
  int baseline = 0;
};

OIIO::ROI measure(const std::string& text, int font_px, const std::string& font) {
  OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, font_px, font);
  if (!r.defined()) {
    throw std::runtime_error(
        "label burn-in: font \"" + font +
        "\" not found (install the Debian package fonts-dejavu-core or name another font): " + OIIO::geterror());
  }
  return r;
}

Layout layout_for(int height, const LabelStyle& s) {
  Layout l;
  l.font_px = std::max(12, static_cast<int>(std::lround(s.font_height_fraction * height)));
  l.pad = std::max(2, static_cast<int>(std::lround(0.3 * l.font_px)));
  // Ascender-to-descender extent of the font, independent of the label's letters.
  const OIIO::ROI m = measure("Ag|", l.font_px, s.font);
  const int ascent = -m.ybegin, descent = m.yend;
  const int margin = static_cast<int>(std::lround(s.margin_fraction * height));
  l.band_bottom = std::clamp(height - margin, 0, height);
  l.band_top = std::clamp(l.band_bottom - (ascent + descent + 2 * l.pad), 0, height);
  l.baseline = l.band_bottom - l.pad - descent;
  return l;
}

}  // namespace

LabelBand label_band(int /*width*/, int height, const LabelStyle& style) {
  const Layout l = layout_for(height, style);
  return {l.band_top, l.band_bottom};
}

void check_label_font(const LabelStyle& style) { measure("Ag", 16, style.font); }

void burn_label(OIIO::ImageBuf& image, const std::string& text, const LabelStyle& style) {
  if (text.empty()) return;
  const OIIO::ImageSpec& spec = image.spec();
  const int nch = spec.nchannels;
  if (spec.format != OIIO::TypeDesc::FLOAT || (nch != 3 && nch != 4))
    throw std::runtime_error("label burn-in: internal: expected a float RGB or RGBA image");
  const Layout l = layout_for(spec.height, style);
  const OIIO::ROI t = measure(text, l.font_px, style.font);
  const int cx = spec.width / 2;
  const int text_w = t.xend - t.xbegin;
  const int x0 = std::clamp(cx - text_w / 2 - l.pad, 0, spec.width);
  const int x1 = std::clamp(cx - text_w / 2 + text_w + l.pad, 0, spec.width);

  // Translucent black backing: premultiplied "over" with colour 0 and alpha = opacity.
  const float o = std::clamp(style.backing_opacity, 0.0f, 1.0f);
  // A frame too small for the band (a few pixels high) has an empty backing region: OIIO's iterator
  // over an empty ROI asserts (abort) instead of being done, so it is not made.
  if (o > 0.0f && x0 < x1 && l.band_top < l.band_bottom) {
    for (OIIO::ImageBuf::Iterator<float> it(image, OIIO::ROI(x0, x1, l.band_top, l.band_bottom)); !it.done(); ++it) {
      for (int c = 0; c < 3; ++c) it[c] = it[c] * (1.0f - o);
      if (nch == 4) it[3] = it[3] * (1.0f - o) + o;
    }
  }
  // White text (premultiplied white with alpha 1); render_text blends by glyph coverage, which is
  // the premultiplied "over" for every channel including alpha.
  // OIIO 2.4's render_text also asserts when the text's box misses the image: a frame that small
  // gets no label.
  const int tx0 = cx - text_w / 2, ty0 = l.baseline + t.ybegin, ty1 = l.baseline + t.yend;
  if (tx0 + text_w <= 0 || tx0 >= spec.width || ty1 <= 0 || ty0 >= spec.height || l.band_top >= l.band_bottom) return;
  const float white[4] = {1.0f, 1.0f, 1.0f, 1.0f};
  const bool ok = OIIO::ImageBufAlgo::render_text(
      image, cx, l.baseline, text, l.font_px, style.font, OIIO::cspan<float>(white, nch),
      OIIO::ImageBufAlgo::TextAlignX::Center, OIIO::ImageBufAlgo::TextAlignY::Baseline, 0);
  if (!ok) throw std::runtime_error("label burn-in: render_text failed: " + image.geterror());
}

}  // namespace gt::formats
