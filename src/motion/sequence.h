// A gesture sequence laid out on minor frames (paper section 3): the first gesture is held, then each
// transition moves every joint and rotation axis from one end pose to the next over its own s minor
// frames, then holds. Frames are numbered from 1 (film convention). Also the paper's demo of moving
// at random between any gestures, reproducible from a seed.
#pragma once

#include "motion/gesture_library.h"
#include "motion/timing.h"

#include "common/json_reader.h"

#include <cstdint>
#include <string>
#include <vector>

namespace gt::motion {

struct SequenceStep {     // arrive at `gesture`, then hold it
  int gesture = 0;        // index into the library
  int minor_frames = 24;  // s: minor frames of the transition into this gesture (ignored for the first)
  int hold_frames = 0;    // frames the gesture is held after it arrives
  Timing timing = Timing::Linear;
};

// What a given frame shows.
struct FrameState {
  int frame = 1;
  int step = 0;          // index of the step being moved toward or held
  int from_gesture = 0;  // library indices
  int to_gesture = 0;
  int k = 0;  // minor frames completed in this transition, 1..s (s = the arrival frame)
  int s = 0;  // 0 while holding
  bool holding() const { return s == 0; }
};

// Longest sequence accepted (frame numbers stay far inside int; 10M frames is 4.6 days at 25 fps).
inline constexpr int kMaxSequenceFrames = 10'000'000;

class Sequence {
 public:
  Sequence() = default;
  // Throws std::invalid_argument if steps is empty or any s < 1 or hold < 0, or if the sequence is
  // longer than kMaxSequenceFrames.
  Sequence(const GestureLibrary* library, std::vector<SequenceStep> steps);

  int frame_count() const { return frame_count_; }
  const std::vector<SequenceStep>& steps() const { return steps_; }
  const GestureLibrary& library() const { return *library_; }

  FrameState state(int frame) const;  // frame clamped to [1, frame_count]
  // The pose at a (possibly fractional) frame time: minor frame k of s gives
  // start + progress(k / s) * (final - start) for every angle, exactly `final` at k = s.
  // Fractional times (motion blur) interpolate the same curve; outside [1, N] clamps.
  HandPose pose(double frame) const;
  HandPose pose(int frame) const { return pose(static_cast<double>(frame)); }

  // Human-readable name of what a frame renders: "one" while held, "one->two" while moving.
  std::string describe(int frame) const;

 private:
  const GestureLibrary* library_ = nullptr;
  std::vector<SequenceStep> steps_;
  std::vector<int> arrive_frame_;  // frame at which step i's gesture is reached (k = s)
  int frame_count_ = 0;
};

HandPose interpolate(const HandPose& from, const HandPose& to, double progress);

// Scene "sequence" section (README "Scene file"): {"gestures": ["one", {"gesture": "two",
// "minor_frames": 12, "hold_frames": 0, "timing": "minimum-jerk"}], "minor_frames": 24,
// "hold_frames": 6, "timing": "linear"} or {"random": {"count": 200, "seed": 7, "from": [names]}, ...}.
// Throws InputError(file, JSON pointer, what) on any defect.
Sequence parse_sequence(const json::Value& section, const GestureLibrary& library);

// `count` gestures drawn uniformly from `pool` (library indices), never the same twice in a row,
// from a fixed generator so every platform gives the same sequence for a seed.
std::vector<int> random_gestures(const std::vector<int>& pool, int count, uint64_t seed);

}  // namespace gt::motion
