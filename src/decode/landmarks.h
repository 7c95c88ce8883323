// The decoder's one input (paper section 5: "the only hook"): 21 joint positions in MediaPipe's
// landmark order (0 wrist; 1-4 thumb CMC, MCP, IP, tip; 5-8 index MCP, PIP, DIP, tip; 9-12 middle;
// 13-16 ring; 17-20 pinky). Any units, any placement, either hand: the decoder normalises.
#pragma once

#include <Imath/ImathVec.h>

#include <array>

namespace gt::decode {

inline constexpr int kLandmarks = 21;
using Landmarks = std::array<Imath::V3d, kLandmarks>;

}  // namespace gt::decode
