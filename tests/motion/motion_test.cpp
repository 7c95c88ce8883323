// The motion model (paper section 3) on the shipped gesture library: rigid bones in every minor
// frame, every joint stepping by (final - start) / s and arriving together at minor frame s,
// transitions in both directions, child offsets changing only by rotation, size independence.
#include "motion/gesture_library.h"
#include "motion/sequence.h"
#include "support/synthetic_hand.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gt::motion {
namespace {

GestureLibrary shipped_library() { return load_gesture_library(GT_SOURCE_DIR "/models/gestures.json"); }

std::vector<double> angles_of(const HandPose& p) {
  std::vector<double> v;
  for (const auto& f : p.fingers) {
    for (double a : f.flex_rad) v.push_back(a);
    v.push_back(f.spread_rad);
  }
  return v;
}

TEST(Motion, BoneLengthsConstantInEveryMinorFrameOfRandom200GestureSequence) {
  const GestureLibrary lib = shipped_library();
  std::vector<int> pool(lib.size());
  for (size_t i = 0; i < pool.size(); ++i) pool[i] = static_cast<int>(i);
  std::vector<SequenceStep> steps;
  int s = 3;
  for (int g : random_gestures(pool, 200, 42)) steps.push_back({g, 1 + (s++ % 23), (s % 3), Timing::Linear});
  const Sequence seq(&lib, steps);
  const Skeleton sk = test::synthetic_skeleton();
  int frames = 0;
  for (int f = 1; f <= seq.frame_count(); ++f) {
    const BonePose p = sk.solve(seq.pose(f));
    for (int j = 1; j < kJointCount; ++j) {
      const double len = (p.position[j] - p.position[joint_parent(j)]).length();
      ASSERT_NEAR(len / sk.bone_length(j), 1.0, 1e-6) << "frame " << f << " joint " << kJointNames[j];
    }
    ++frames;
  }
  EXPECT_GT(frames, 2000);
}

TEST(Motion, EveryAngleStepsLinearlyAndArrivesExactlyAtMinorFrameS) {
  const GestureLibrary lib = shipped_library();
  const int s = 7;
  for (size_t a = 0; a < lib.size(); ++a) {
    for (size_t b = 0; b < lib.size(); ++b) {
      if (a == b) continue;
      const Sequence seq(&lib,
                         {{static_cast<int>(a), s, 0, Timing::Linear}, {static_cast<int>(b), s, 2, Timing::Linear}});
      const auto start = angles_of(lib.gestures()[a].pose), final_ = angles_of(lib.gestures()[b].pose);
      for (int k = 0; k <= s; ++k) {
        const int frame = 1 + k;  // frame 1 shows gesture a, the move takes frames 2 .. 1 + s
        const FrameState st = seq.state(frame);
        if (k > 0) {
          EXPECT_EQ(st.k, k);
          EXPECT_EQ(st.s, s);
        }
        const auto now = angles_of(seq.pose(frame));
        for (size_t i = 0; i < now.size(); ++i) {
          const double expect = start[i] + k * (final_[i] - start[i]) / s;
          if (k == s) {
            EXPECT_EQ(now[i], final_[i]) << "arrives exactly";
          } else {
            EXPECT_NEAR(now[i], expect, 1e-12);
            if (start[i] != final_[i]) {
              EXPECT_NE(now[i], final_[i]) << "never earlier: " << lib.gestures()[a].name << "->"
                                           << lib.gestures()[b].name << " angle " << i << " k " << k;
            }
          }
        }
      }
      // Held afterwards.
      EXPECT_EQ(angles_of(seq.pose(2 + s)), final_);
      EXPECT_TRUE(seq.state(2 + s).holding());
    }
  }
}

TEST(Motion, MinimumJerkKeepsArrivalTogetherAndEasesAtBothEnds) {
  const GestureLibrary lib = shipped_library();
  const int a = lib.index_of("fist"), b = lib.index_of("five");
  const int s = 10;
  const Sequence seq(&lib, {{a, s, 0, Timing::MinimumJerk}, {b, s, 0, Timing::MinimumJerk}});
  const auto start = angles_of(lib.gestures()[a].pose), final_ = angles_of(lib.gestures()[b].pose);
  for (int k = 1; k <= s; ++k) {
    const auto now = angles_of(seq.pose(1 + k));
    const double u = static_cast<double>(k) / s;
    const double prog = 10 * u * u * u - 15 * u * u * u * u + 6 * u * u * u * u * u;
    for (size_t i = 0; i < now.size(); ++i) {
      if (k == s) {
        EXPECT_EQ(now[i], final_[i]);
      } else {
        EXPECT_NEAR(now[i], start[i] + prog * (final_[i] - start[i]), 1e-12);
      }
    }
  }
  // Every joint shares one progress value: the ratio of travelled to total is equal across joints.
  const auto mid = angles_of(seq.pose(1 + 3));
  double ratio = -1;
  for (size_t i = 0; i < mid.size(); ++i) {
    if (std::abs(final_[i] - start[i]) < 1e-9) continue;
    const double r = (mid[i] - start[i]) / (final_[i] - start[i]);
    if (ratio < 0) ratio = r;
    EXPECT_NEAR(r, ratio, 1e-12);
  }
  EXPECT_LT(timing_progress(Timing::MinimumJerk, 0.1), 0.1);  // slow start
}

TEST(Motion, ChildOffsetChangesOnlyByRotation) {
  const GestureLibrary lib = shipped_library();
  const Skeleton sk = test::synthetic_skeleton();
  const Sequence seq(&lib, {{lib.index_of("five"), 5}, {lib.index_of("fist"), 9}, {lib.index_of("OK"), 4}});
  for (int f = 1; f <= seq.frame_count(); ++f) {
    const BonePose p = sk.solve(seq.pose(f));
    for (int j = 1; j < kJointCount; ++j) {
      const int parent = joint_parent(j);
      // The offset expressed in the parent's frame is the rest translation: only rotated in world.
      const Imath::V3d off = p.position[j] - p.position[parent];
      Imath::M44d rot = p.world[parent];
      rot[3][0] = rot[3][1] = rot[3][2] = 0;
      const Imath::V3d local = off * rot.transposed();
      EXPECT_NEAR((local - sk.rest()[j].translation).length(), 0.0, 1e-12) << "frame " << f << " " << kJointNames[j];
    }
  }
}

// Interior angle at joint b of the chain a-b-c, from positions alone.
double angle_at(const Imath::V3d& a, const Imath::V3d& b, const Imath::V3d& c) {
  const Imath::V3d u = (a - b).normalized(), v = (c - b).normalized();
  return std::atan2(u.cross(v).length(), u.dot(v));  // well conditioned near 0 and pi
}

TEST(Motion, SameGestureOnScaledHandsGivesSameAngles) {
  const GestureLibrary lib = shipped_library();
  const Skeleton base = test::synthetic_skeleton(1.0);
  for (double scale : {0.7, 1.3}) {
    const Skeleton scaled = test::synthetic_skeleton(scale);
    for (const auto& g : lib.gestures()) {
      const BonePose p = base.solve(g.pose), q = scaled.solve(g.pose);
      for (int j = 1; j < kJointCount; ++j) {
        EXPECT_NEAR((q.position[j] - q.position[0]).length(), scale * (p.position[j] - p.position[0]).length(), 1e-12);
        const int parent = joint_parent(j), gp = joint_parent(parent);
        if (gp < 0) continue;
        EXPECT_NEAR(angle_at(q.position[gp], q.position[parent], q.position[j]),
                    angle_at(p.position[gp], p.position[parent], p.position[j]), 1e-9)
            << g.name << " " << kJointNames[j];
      }
    }
  }
}

TEST(Motion, RandomSequencesAreReproducibleAndNeverRepeatAGesture) {
  const std::vector<int> pool = {0, 1, 2, 3, 4};
  const auto a = random_gestures(pool, 500, 9), b = random_gestures(pool, 500, 9), c = random_gestures(pool, 500, 10);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (size_t i = 1; i < a.size(); ++i) EXPECT_NE(a[i], a[i - 1]);
  std::array<int, 5> counts{};
  for (int g : a) counts[g]++;
  for (int n : counts) EXPECT_GT(n, 60);  // roughly uniform: 100 expected each
}

TEST(Motion, FractionalTimesInterpolateBetweenMinorFrames) {
  const GestureLibrary lib = shipped_library();
  const Sequence seq(&lib, {{lib.index_of("five"), 4}, {lib.index_of("fist"), 4}});
  const auto a = angles_of(seq.pose(2)), b = angles_of(seq.pose(3)), m = angles_of(seq.pose(2.5));
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(m[i], 0.5 * (a[i] + b[i]), 1e-12);
  EXPECT_EQ(angles_of(seq.pose(-3.0)), angles_of(seq.pose(1)));
  EXPECT_EQ(seq.frame_count(), 5);
}

}  // namespace
}  // namespace gt::motion
