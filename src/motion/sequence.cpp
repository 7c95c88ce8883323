// Laying a gesture sequence on minor frames and evaluating the motion model (paper section 3):
// delta = (final - start) / s per minor frame, for every joint angle and every finger's rotation.
#include "motion/sequence.h"

#include "common/input_error.h"
#include "common/printable.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gt::motion {

HandPose interpolate(const HandPose& from, const HandPose& to, double progress) {
  if (progress >= 1.0) return to;  // arrive exactly, whatever rounding the steps had
  if (progress <= 0.0) return from;
  HandPose out;
  for (int f = 0; f < kFingerCount; ++f) {
    for (int k = 0; k < kFlexJointsPerFinger; ++k) {
      const double a = from.fingers[f].flex_rad[k], b = to.fingers[f].flex_rad[k];
      out.fingers[f].flex_rad[k] = a + progress * (b - a);
    }
    const double a = from.fingers[f].spread_rad, b = to.fingers[f].spread_rad;
    out.fingers[f].spread_rad = a + progress * (b - a);
  }
  return out;
}

Sequence::Sequence(const GestureLibrary* library, std::vector<SequenceStep> steps)
    : library_(library), steps_(std::move(steps)) {
  if (!library_ || steps_.empty()) throw std::invalid_argument("a sequence needs at least one gesture");
  // Frame 1 shows the first gesture, then it is held; each later step moves for s frames
  // (arriving on the s-th) and holds.
  // 64-bit sum: a million steps of a million frames must be refused, not wrap (signed overflow is UB).
  long long frame = 1;
  arrive_frame_.resize(steps_.size());
  for (size_t i = 0; i < steps_.size(); ++i) {
    const auto& st = steps_[i];
    if (st.gesture < 0 || static_cast<size_t>(st.gesture) >= library_->size())
      throw std::invalid_argument("sequence step names a gesture outside the library");
    if (i > 0 && st.minor_frames < 1) throw std::invalid_argument("minor_frames must be at least 1");
    if (st.hold_frames < 0) throw std::invalid_argument("hold_frames must not be negative");
    if (i > 0) frame += st.minor_frames;
    arrive_frame_[i] = static_cast<int>(std::min<long long>(frame, kMaxSequenceFrames));
    frame += st.hold_frames;
    if (frame > kMaxSequenceFrames)
      throw std::invalid_argument("the sequence is longer than " + std::to_string(kMaxSequenceFrames) + " frames");
  }
  frame_count_ = static_cast<int>(frame);
}

FrameState Sequence::state(int frame) const {
  frame = std::clamp(frame, 1, frame_count_);
  FrameState st;
  st.frame = frame;
  // The step whose transition or hold contains this frame: the first step arriving at or after it
  // (moving toward it), unless the frame lies in the hold after an arrival.
  size_t i = 0;
  while (i + 1 < steps_.size() && frame > arrive_frame_[i] + steps_[i].hold_frames) ++i;
  st.step = static_cast<int>(i);
  st.to_gesture = steps_[i].gesture;
  if (frame > arrive_frame_[i] || i == 0) {
    st.from_gesture = st.to_gesture;
    st.k = 0;
    st.s = 0;
  } else {
    st.from_gesture = steps_[i - 1].gesture;
    st.s = steps_[i].minor_frames;
    st.k = st.s - (arrive_frame_[i] - frame);
  }
  return st;
}

HandPose Sequence::pose(double frame) const {
  frame = std::clamp(frame, 1.0, static_cast<double>(frame_count_));
  size_t i = 0;
  while (i + 1 < steps_.size() && frame > arrive_frame_[i] + steps_[i].hold_frames) ++i;
  const auto& to = library_->gestures()[steps_[i].gesture].pose;
  if (i == 0 || frame >= arrive_frame_[i]) return to;
  const auto& from = library_->gestures()[steps_[i - 1].gesture].pose;
  const int s = steps_[i].minor_frames;
  const double k = s - (arrive_frame_[i] - frame);  // minor frames done, fractional between frames
  return interpolate(from, to, timing_progress(steps_[i].timing, k / s));
}

std::string Sequence::describe(int frame) const {
  const FrameState st = state(frame);
  const auto& g = library_->gestures();
  if (st.holding()) return g[st.to_gesture].name;
  return g[st.from_gesture].name + "->" + g[st.to_gesture].name;
}

std::vector<int> random_gestures(const std::vector<int>& pool, int count, uint64_t seed) {
  // splitmix64: tiny, fully specified, identical on every platform (std distributions are not).
  auto next = [&seed]() {
    uint64_t z = (seed += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  std::vector<int> out;
  out.reserve(count);
  // A pool naming one gesture several times has no "different next gesture": hold it, do not spin.
  const bool single = std::all_of(pool.begin(), pool.end(), [&](int g) { return g == pool[0]; });
  for (int i = 0; i < count; ++i) {
    if (single) {
      out.push_back(pool[0]);
      continue;
    }
    int g;
    do {
      g = pool[next() % pool.size()];
    } while (!out.empty() && g == out.back());
    out.push_back(g);
  }
  return out;
}

namespace {

// An optional integer key of `obj` in [min, 1000000] (frame counts), or `fallback`.
int read_int(json::Object& obj, const char* key, int fallback, int min) {
  const std::optional<json::Value> v = obj.find(key);
  if (!v) return fallback;
  if (!v->raw().is_number_integer()) v->fail("expected an integer");
  return static_cast<int>(v->integer(min, 1000000));
}

Timing read_timing(json::Object& obj, Timing fallback) {
  const std::optional<json::Value> v = obj.find("timing");
  return v ? v->choice(kTimingNames) : fallback;
}

int gesture_index(const json::Value& v, const GestureLibrary& library) {
  if (!v.is_string()) v.fail("expected a gesture name");
  const std::string name = v.string();
  const int g = library.index_of(name);
  if (g < 0) {
    std::string known;
    for (const auto& x : library.gestures()) known += (known.empty() ? "" : ", ") + x.name;
    v.fail("unknown gesture " + quote(name) + " (the library " + library.source() + " has: " + known + ")");
  }
  return g;
}

}  // namespace

Sequence parse_sequence(const json::Value& section, const GestureLibrary& library) {
  if (!section.is_object()) section.fail("expected a sequence object");
  json::Object sec(section);
  const int s = read_int(sec, "minor_frames", 24, 1);
  const int hold = read_int(sec, "hold_frames", 0, 0);
  const Timing timing = read_timing(sec, Timing::Linear);
  const std::optional<json::Value> list_value = sec.find("gestures"), random = sec.find("random");
  sec.finish();
  std::vector<SequenceStep> steps;
  if (list_value.has_value() == random.has_value()) section.fail("expected exactly one of \"gestures\" or \"random\"");
  if (list_value) {
    if (!list_value->is_array() || list_value->raw().empty()) list_value->fail("expected a non-empty array");
    const json::Array list(*list_value);
    for (size_t i = 0; i < list.size(); ++i) {
      const json::Value e = list[i];
      SequenceStep st{0, s, hold, timing};
      if (e.is_object()) {
        json::Object step(e);
        st.gesture = gesture_index(step.at("gesture", "a gesture name"), library);
        st.minor_frames = read_int(step, "minor_frames", s, 1);
        st.hold_frames = read_int(step, "hold_frames", hold, 0);
        st.timing = read_timing(step, timing);
        step.finish();
      } else {
        st.gesture = gesture_index(e, library);
      }
      steps.push_back(st);
    }
  } else {
    if (!random->is_object()) random->fail("expected {\"count\": N, \"seed\": S}");
    json::Object r(*random);
    const int count = read_int(r, "count", 0, 1);
    if (count < 1) r.at("count", "the number of gestures");
    uint64_t seed = 1;
    if (const auto sv = r.find("seed")) {
      if (!sv->raw().is_number_unsigned()) sv->fail("expected a non-negative integer");
      seed = sv->raw().get<uint64_t>();
    }
    std::vector<int> pool;
    if (const auto from = r.find("from")) {
      if (!from->is_array() || from->raw().empty()) from->fail("expected a non-empty array of gesture names");
      const json::Array names(*from);
      for (size_t i = 0; i < names.size(); ++i) pool.push_back(gesture_index(names[i], library));
    } else {
      for (size_t i = 0; i < library.size(); ++i) pool.push_back(static_cast<int>(i));
    }
    r.finish();
    for (int g : random_gestures(pool, count, seed)) steps.push_back({g, s, hold, timing});
  }
  long long frames = 1;
  for (size_t i = 0; i < steps.size(); ++i) frames += (i > 0 ? steps[i].minor_frames : 0) + steps[i].hold_frames;
  if (frames > kMaxSequenceFrames)
    section.fail("the sequence is " + std::to_string(frames) + " frames long; at most " +
                 std::to_string(kMaxSequenceFrames) + " are supported");
  return Sequence(&library, std::move(steps));
}

}  // namespace gt::motion
