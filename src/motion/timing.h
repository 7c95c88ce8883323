// Timing curves for one gesture frame of s minor frames (paper section 3). `linear` is the paper's
// model: every joint steps by (final - start) / s. `minimum-jerk` (10t^3 - 15t^4 + 6t^5, Flash &
// Hogan 1985) eases in and out; both map 0 -> 0 and 1 -> 1, so all joints still arrive together.
#pragma once

#include "common/name_table.h"

#include <string>

namespace gt::motion {

enum class Timing { Linear, MinimumJerk };
inline constexpr NameTable<Timing, 2> kTimingNames{{{"linear", Timing::Linear}, {"minimum-jerk", Timing::MinimumJerk}}};

// Fraction of the way from start to final after `t` of the gesture frame (t in [0, 1], clamped).
double timing_progress(Timing timing, double t);

}  // namespace gt::motion
