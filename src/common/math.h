// Constants and angle conversions, spelled once. Files people edit give angles in degrees; code works in
// radians (docs/architecture.md, conventions). Double and float forms: the renderer computes in float.
#pragma once

#include <numbers>

namespace gt {

inline constexpr double kPi = std::numbers::pi;
inline constexpr float kPiF = std::numbers::pi_v<float>;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

inline constexpr double deg_to_rad(double deg) { return deg * kDegToRad; }
inline constexpr double rad_to_deg(double rad) { return rad / kDegToRad; }

}  // namespace gt
