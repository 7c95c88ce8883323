// The motion model's joint stream as CSV (paper section 3; README "Commands", motion): one row per minor
// frame per WebXR joint, world-space metres: the positions the decoder reads (paper section 5, "the only
// hook"), optionally each joint's flexion and spread in degrees.
#pragma once

#include "pipeline/scene_file.h"

#include <ostream>

namespace gt::pipeline {

// Header "frame,from_gesture,to_gesture,joint,x,y,z[,flex_deg,spread_deg]", then the rows (%.9g).
void write_motion_csv(const Scene& scene, bool angles, std::ostream& out);

}  // namespace gt::pipeline
