// Timing curves (paper section 3 and an ease that keeps its arrival property).
#include "motion/timing.h"

#include <algorithm>

namespace gt::motion {

double timing_progress(Timing timing, double t) {
  t = std::clamp(t, 0.0, 1.0);
  switch (timing) {
    case Timing::Linear:
      return t;
    case Timing::MinimumJerk: {
      const double t3 = t * t * t;
      return t3 * (10.0 + t * (-15.0 + 6.0 * t));
    }
  }
  return t;
}

}  // namespace gt::motion
