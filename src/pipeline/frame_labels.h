// What the decoder reads at each frame of a scene's sequence (paper sections 4-5): the joint positions
// of the motion model go through the streaming decoder from frame 1, so a frame rendered alone carries
// the same label as in a full run. Positions only: the decoder never sees angles or gesture names.
#pragma once

#include "pipeline/scene_file.h"

#include <string>
#include <vector>

namespace gt::pipeline {

struct FrameLabel {
  std::string label;      // "" when the scene has no decoding library
  bool snapshot = false;  // the decoder took a snapshot (completion detected) at this frame
  int fingers_matched = 0;
};

// Labels of frames 1 .. last_frame (index 0 unused).
std::vector<FrameLabel> decode_sequence(const Scene& scene, int last_frame);

}  // namespace gt::pipeline
