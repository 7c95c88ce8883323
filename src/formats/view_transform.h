// Scene-referred linear Rec.709 -> display-referred sRGB code values for PNG output.
// "srgb": exposure, clip to [0,1], piecewise sRGB OETF (IEC 61966-2-1).
// "filmic": exposure, then Stephen Hill's ACES fitted RRT+ODT (sRGB input/output matrices and the
// rational fit of "BakingLab" ACES.hlsl), clip, sRGB OETF. ACES film look, not Blender's AgX/Filmic.
#pragma once

#include "common/name_table.h"

#include <cstdint>
#include <string>

namespace gt::formats {

enum class ViewTransform { kSrgb, kFilmic };
inline constexpr NameTable<ViewTransform, 2> kViewTransformNames{
    {{"srgb", ViewTransform::kSrgb}, {"filmic", ViewTransform::kFilmic}}};
inline std::string view_transform_name(ViewTransform v) { return std::string(name_of(kViewTransformNames, v)); }

// sRGB OETF on [0,1] (input clipped): 12.92 x below 0.0031308, 1.055 x^(1/2.4) - 0.055 above.
float srgb_oetf(float linear);

// Hill's ACES fitted tone curve on linear Rec.709 RGB (in place): output display-linear [0,1].
void aces_fitted(float rgb[3]);

// Full transform of one straight (not premultiplied) linear colour to display code values in [0,1].
// exposure_stops scales by 2^stops before the curve.
void apply_view_transform(ViewTransform v, float exposure_stops, const float linear_rgb[3], float display_rgb[3]);

// Quantisation of a [0,1] code value. 16 bit: round(v * 65535). 8 bit without dither: round(v * 255).
// 8 bit with dither: adds triangular noise of +-1 LSB derived by hashing (x, y, channel) so the
// same image always gives the same bytes, then rounds and clamps.
uint16_t quantize16(float v);
uint8_t quantize8(float v);
uint8_t quantize8_dithered(float v, int x, int y, int channel);

}  // namespace gt::formats
