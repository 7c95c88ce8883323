// Random gesture sequences through a StreamDecoder, scored per transition (decoded, wrong, missed, spurious):
// shared by the stream decoder tests and the noise evaluation (tests/decode/stream_noise_test.cpp).
#pragma once

#include "decode/stream_decoder.h"
#include "synthetic_hand.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace gt::decode::test {

inline DecodingLibrary default_library() {
  return load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
}

enum class Timing { Linear, MinimumJerk };

struct SequenceResult {
  int gestures = 0, decoded = 0, wrong = 0, missed = 0, spurious = 0;
  bool start_right = false;                 // the first observation was decoded (cause start) as the gesture shown
  int max_late = -1000, max_early = -1000;  // first snapshot frame minus completion frame (late > 0)
  double mean_offset = 0;
  double scale = 1;                   // the hand's size against the reference hand (0.6-1.5)
  std::vector<std::string> failures;  // per missed or wrong transition: from -> to, the events in its window
};

// Runs `count` random gestures (11 render gestures, no immediate repeat) through a StreamDecoder.
// noise: Gaussian white noise of noise_mm per coordinate, or with `tracker` the TrackerNoise model.
inline SequenceResult run_sequence(uint64_t seed, int count, Timing timing, int hold, double noise_mm,
                                   DetectorSettings settings, const TrackerNoise* tracker = nullptr) {
  const auto all = render_gestures();
  const int kinds = 11;  // the library's own gestures; variations are tested statically
  // Randomly rotated hands have no meaningful up: read orientation-free (thumbs-down never fits).
  StreamDecoder decoder(default_library(), settings, ReadingSettings{std::nullopt, -1});
  Placement pl;
  pl.scale = 0.6 + 0.9 * hash_uniform(seed, 0, 90);
  pl.axis = V3d(hash_gaussian(seed, 0, 91), hash_gaussian(seed, 0, 92), hash_gaussian(seed, 0, 93));
  pl.angle = 2 * kPi * hash_uniform(seed, 0, 94);
  pl.mirror = hash_uniform(seed, 0, 95) < 0.5;
  pl.translate = V3d(0.1, -0.2, 0.5);

  struct Segment {
    int completion, window_begin, window_end;
    std::string label, from;
  };
  std::vector<Segment> segments;
  std::vector<std::pair<long long, std::string>> events;
  long long frame = 0;
  std::string start_label;
  TrackerNoiseModel model(tracker ? *tracker : TrackerNoise{}, seed);
  auto observe = [&](const HandPoseDeg& pose) {
    Landmarks p = place(pose_landmarks(pose), pl);
    if (tracker)
      p = model.apply(p);
    else if (noise_mm > 0)
      p = add_noise(p, noise_mm * 0.001, seed, uint64_t(frame));
    const auto e = decoder.observe(p);
    if (e && e->snapshot && e->cause == CompletionCause::Start)
      start_label = e->label;
    else if (e && e->snapshot)
      events.emplace_back(frame, e->label);
    ++frame;
  };
  int current = int(hash_uniform(seed, 1, 0) * kinds);
  observe(all[current].pose);
  const std::string first_label = expected_label(all[current].name);
  for (int k = 0; k < count; ++k) {
    int next = int(hash_uniform(seed, k + 2, 0) * (kinds - 1));
    if (next >= current) ++next;
    const int s = 8 + int(hash_uniform(seed, k + 2, 1) * 23);  // 8..30 minor frames
    const long long start = frame;
    for (int j = 1; j <= s; ++j) {
      const double t = double(j) / s;
      observe(lerp_pose(all[current].pose, all[next].pose, timing == Timing::Linear ? t : minimum_jerk(t)));
    }
    const int completion = int(frame - 1);
    for (int h = 0; h < hold; ++h) observe(all[next].pose);
    segments.push_back({completion, int(start + s / 2), 0, expected_label(all[next].name), all[current].name});
    current = next;
  }
  // The stream goes on after the last gesture (a finger can only be seen to stop by a later observation).
  for (int h = 0; h < 2; ++h) observe(all[current].pose);
  for (size_t i = 0; i < segments.size(); ++i)
    segments[i].window_end = i + 1 < segments.size() ? segments[i + 1].window_begin : int(frame);
  SequenceResult r;
  r.gestures = count;
  r.scale = pl.scale;
  r.start_right = start_label == first_label;
  size_t e = 0;
  double offsets = 0;
  for (const auto& seg : segments) {
    while (e < events.size() && events[e].first < seg.window_begin) {
      ++r.spurious;
      ++e;
    }
    bool first = true, ok = false, bad = false;
    std::string seen;
    while (e < events.size() && events[e].first < seg.window_end) {
      seen += " " + events[e].second + "@" + std::to_string(events[e].first - seg.completion);
      if (first) {
        const int offset = int(events[e].first) - seg.completion;
        r.max_late = std::max(r.max_late, offset);
        r.max_early = std::max(r.max_early, -offset);
        offsets += offset;
        first = false;
      }
      (events[e].second == seg.label ? ok : bad) = true;
      ++e;
    }
    if (first || bad) r.failures.push_back(seg.from + " -> " + seg.label + (first ? ": missed" : ":") + seen);
    if (first) ++r.missed;
    if (bad) ++r.wrong;
    if ((first || bad) && r.missed + r.wrong <= 5)
      std::printf("  %s: %s -> %s at frame %d\n", first ? "missed" : "wrong", seg.from.c_str(), seg.label.c_str(),
                  seg.completion);
    if (ok && !bad) ++r.decoded;
  }
  r.mean_offset = offsets / std::max(1, count - r.missed);
  return r;
}

inline void print(const char* name, const SequenceResult& r) {
  std::printf(
      "[ %s ] %d gestures: %d decoded, %d wrong, %d missed, %d spurious; first snapshot late by <= %d, "
      "early by <= %d frames, mean offset %.2f\n",
      name, r.gestures, r.decoded, r.wrong, r.missed, r.spurious, r.max_late, r.max_early, r.mean_offset);
}

}  // namespace gt::decode::test
