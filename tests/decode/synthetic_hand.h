// Test-only forward kinematics for the decoder tests: a right hand built from the reference tables
// (docs/reference/hand-kinematics.md sections 1, 2, 5; knuckles and thumb base from MANO, lengths from Buchholz), posed
// by per-finger flexions and spread with the spread-then-flex convention the decoder inverts. Independent of src/hand
// and src/motion on purpose: test_decode links only gt_decode.
#pragma once

#include "decode/landmarks.h"

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace gt::decode::test {

using Imath::V3d;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

struct FingerPose {
  double a = 0, b = 0, c = 0, r = 0;  // degrees: flexions A, B, C and spread R
};
using HandPoseDeg = std::array<FingerPose, 5>;

struct NamedPose {
  std::string name;
  HandPoseDeg pose;
};

// docs/reference/hand-kinematics.md section 5 (and the render library's variations), thumb first.
inline std::vector<NamedPose> render_gestures() {
  const FingerPose C{85, 100, 67, 0}, tuck{20, 50, 40, -25};
  auto e = [](double r) { return FingerPose{0, 0, 0, r}; };
  return {
      {"fist", {tuck, C, C, C, C}},
      {"one", {tuck, e(0), C, C, C}},
      {"two", {tuck, e(17.5), e(-17.5), C, C}},
      {"three", {tuck, e(15), e(0), e(-15), C}},
      {"four", {FingerPose{35, 55, 70, -30}, e(12), e(0), e(-10), e(-20)}},
      {"five", {FingerPose{0, 0, 0, 20}, e(12), e(0), e(-10), e(-20)}},
      {"L", {FingerPose{0, 0, 0, 45}, e(0), C, C, C}},
      {"horns", {tuck, e(10), C, C, e(-15)}},
      {"OK", {FingerPose{25, 30, 30, 10}, FingerPose{40, 55, 37, 0}, e(0), e(-8), e(-15)}},
      {"thumbs-up", {FingerPose{0, 0, 0, 0}, C, C, C, C}},
      {"call", {FingerPose{0, 0, 0, 40}, C, C, C, e(-25)}},
      {"one-relaxed",
       {FingerPose{15, 40, 30, -20}, FingerPose{8, 10, 5, 3}, FingerPose{75, 95, 60, 0}, FingerPose{80, 95, 60, -2},
        FingerPose{85, 95, 60, -4}}},
      {"one-pointing",
       {FingerPose{5, 20, 20, -5}, e(0), FingerPose{90, 100, 70, 0}, FingerPose{90, 100, 70, 0},
        FingerPose{90, 100, 70, 0}}},
  };
}

// The label each render gesture should decode to with the default library (variations of "one" -> "one").
inline std::string expected_label(const std::string& render_name) {
  if (render_name.rfind("one-", 0) == 0) return "one";
  return render_name;
}

// Right hand, millimetres, +x radial, +y distal, +z palmar (MANO's +z dorsal flipped).
struct HandModel {
  V3d wrist{0, 0, 0};
  std::array<V3d, 5> base{V3d(26.7, 23.4, 15.2), V3d(23.8, 87.4, 3.8), V3d(0, 94.7, 0), V3d(-23.8, 82.7, 2.7),
                          V3d(-40.7, 70.4, 8.8)};
  std::array<std::array<double, 3>, 5> length{
      {{47.7, 37.2, 30.0}, {46.5, 27.2, 18.4}, {50.5, 32.3, 20.5}, {46.4, 31.4, 20.3}, {38.8, 22.2, 17.7}}};
};

inline V3d rotate_toward(const V3d& u, const V3d& toward, double angle) {
  return u * std::cos(angle) + toward * std::sin(angle);
}

// Forward kinematics: pose -> 21 landmarks in millimetres, model frame.
inline Landmarks pose_landmarks(const HandPoseDeg& pose, const HandModel& model = {}) {
  Landmarks out;
  out[0] = model.wrist;
  // The palm frame exactly as the decoder builds it from wrist and knuckles.
  const V3d d = (model.base[2] - model.wrist).normalized();
  V3d a = model.base[1] - model.base[4];
  const V3d r = (a - d * a.dot(d)).normalized();
  const V3d n = r.cross(d);
  for (int f = 0; f < 5; ++f) {
    V3d m, nf;
    if (f == 0) {
      V3d idx = model.base[1] - model.wrist;
      idx = (idx - n * idx.dot(n)).normalized();
      m = rotate_toward(idx, idx.cross(n), 45 * kDeg);
      nf = (n + n.cross(m)).normalized();
    } else {
      m = (model.base[f] - model.wrist).normalized();
      nf = (n - m * n.dot(m)).normalized();
    }
    const FingerPose& p = pose[f];
    const V3d m1 = rotate_toward(m, m.cross(nf), p.r * kDeg);
    const V3d lateral = m1.cross(nf);
    V3d u = rotate_toward(m1, nf, p.a * kDeg);
    V3d at = model.base[f];
    out[1 + 4 * f] = at;
    const double flex[3] = {0, p.b * kDeg, p.c * kDeg};
    for (int k = 0; k < 3; ++k) {
      if (k > 0) u = rotate_toward(u, lateral.cross(u), flex[k]);
      at = at + u * model.length[f][k];
      out[2 + 4 * f + k] = at;
    }
  }
  return out;
}

inline HandPoseDeg lerp_pose(const HandPoseDeg& from, const HandPoseDeg& to, double t) {
  HandPoseDeg out;
  for (int f = 0; f < 5; ++f) {
    out[f].a = from[f].a + (to[f].a - from[f].a) * t;
    out[f].b = from[f].b + (to[f].b - from[f].b) * t;
    out[f].c = from[f].c + (to[f].c - from[f].c) * t;
    out[f].r = from[f].r + (to[f].r - from[f].r) * t;
  }
  return out;
}

inline double minimum_jerk(double t) { return t * t * t * (10 - 15 * t + 6 * t * t); }

// Deterministic hashing random numbers (seed, index, dimension) -> [0, 1).
inline double hash_uniform(uint64_t seed, uint64_t index, uint64_t dim) {
  uint64_t x = seed * 0x9E3779B97F4A7C15ull ^ (index + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull ^
               (dim + 1) * 0x94D049BB133111EBull;
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return double(x >> 11) * (1.0 / 9007199254740992.0);
}

inline double hash_gaussian(uint64_t seed, uint64_t index, uint64_t dim) {
  const double u1 = std::fmax(hash_uniform(seed, index, 2 * dim), 1e-300);
  const double u2 = hash_uniform(seed, index, 2 * dim + 1);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

// A rigid placement: scale, rotation (axis-angle), translation, optional mirror (x -> -x, a left hand).
struct Placement {
  double scale = 1;
  V3d axis{0, 1, 0};
  double angle = 0;
  V3d translate{0, 0, 0};
  bool mirror = false;
};

inline Landmarks place(const Landmarks& mm, const Placement& p, double unit = 0.001) {
  Imath::M44d rot;
  rot.setAxisAngle(p.axis.normalized(), p.angle);
  Landmarks out;
  for (int i = 0; i < kLandmarks; ++i) {
    V3d v = mm[i];
    if (p.mirror) v.x = -v.x;
    V3d w;
    rot.multDirMatrix(v * (p.scale * unit), w);
    out[i] = w + p.translate;
  }
  return out;
}

inline Landmarks add_noise(const Landmarks& in, double sigma, uint64_t seed, uint64_t index) {
  Landmarks out = in;
  for (int i = 0; i < kLandmarks; ++i)
    for (int k = 0; k < 3; ++k) out[i][k] += sigma * hash_gaussian(seed, index, uint64_t(3 * i + k));
  return out;
}

// A tracker noise model (issue 16): temporally correlated jitter plus occasional outlier frames.
// Jitter: every landmark coordinate carries its own AR(1) process n_t = rho n_{t-1} + sqrt(1 - rho^2) sigma e_t
// (stationary standard deviation sigma; rho = 0.8 per observation, a correlation time of about 4.5 frames, as
// video trackers smooth over a few frames). Outliers: with probability outlier_rate an observation
// mis-tracks one digit: its four landmarks jump together by outlier_mm in a random direction.
struct TrackerNoise {
  double sigma_mm = 2;
  double correlation = 0.8;
  double outlier_rate = 0.02;
  double outlier_mm = 20;
};

class TrackerNoiseModel {
 public:
  TrackerNoiseModel(TrackerNoise n, uint64_t seed) : n_(n), seed_(seed) {}

  // Adds this observation's noise (metres) to landmarks in metres.
  Landmarks apply(const Landmarks& in) {
    const double sigma = n_.sigma_mm * 0.001, rho = n_.correlation;
    const double innovation = std::sqrt(1 - rho * rho) * sigma;
    Landmarks out = in;
    for (int i = 0; i < kLandmarks; ++i)
      for (int k = 0; k < 3; ++k) {
        double& s = state_[3 * i + k];
        const double e = hash_gaussian(seed_, frame_, uint64_t(3 * i + k));
        s = frame_ == 0 ? sigma * e : rho * s + innovation * e;
        out[i][k] += s;
      }
    if (hash_uniform(seed_, frame_, 200) < n_.outlier_rate) {
      const int digit = int(hash_uniform(seed_, frame_, 201) * 5);
      V3d jump(hash_gaussian(seed_, frame_, 202), hash_gaussian(seed_, frame_, 203), hash_gaussian(seed_, frame_, 204));
      jump = jump.normalized() * (n_.outlier_mm * 0.001);
      for (int k = 0; k < 4; ++k) out[1 + 4 * digit + k] += jump;
      ++outliers_;
    }
    ++frame_;
    return out;
  }
  int outliers() const { return outliers_; }

 private:
  TrackerNoise n_;
  uint64_t seed_;
  uint64_t frame_ = 0;
  int outliers_ = 0;
  std::array<double, 3 * kLandmarks> state_{};
};

}  // namespace gt::decode::test
