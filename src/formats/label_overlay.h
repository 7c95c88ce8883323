// Burn-in of the decoded gesture label below the hand (paper Fig. 1d): centred text near the bottom
// of a display-referred image, over a translucent dark backing for contrast on any background.
// Uses OIIO render_text with a named system font (DejaVuSans from fonts-dejavu-core by default).
#pragma once

#include <string>

#include <OpenImageIO/imagebuf.h>

namespace gt::formats {

struct LabelStyle {
  std::string font = "DejaVuSans";
  float font_height_fraction = 0.05f;  // font size in pixels = max(12, round(fraction * image height))
  float margin_fraction = 0.04f;       // gap between the backing and the bottom edge, of image height
  float backing_opacity = 0.55f;       // 0 = no backing, 1 = opaque black
};

// Rows [y_begin, y_end) that burn_label may change for an image of this size: the backing's height is
// fixed by font metrics (not by the text), so the band does not jitter from frame to frame.
struct LabelBand {
  int y_begin = 0;
  int y_end = 0;
};
LabelBand label_band(int width, int height, const LabelStyle& style = {});

// Throws std::runtime_error "label burn-in: font ... not found ..." if the font cannot be loaded.
// Call once at startup to fail before rendering rather than after the first frame.
void check_label_font(const LabelStyle& style = {});

// Draws text into image (float, 3 or 4 channels, display-referred, premultiplied if it has alpha)
// centred horizontally inside label_band(). Empty text draws nothing. Throws std::runtime_error if the
// font is missing or OIIO fails (never silently skips the label).
void burn_label(OIIO::ImageBuf& image, const std::string& text, const LabelStyle& style = {});

}  // namespace gt::formats
