// Data-set frames and randomisation (pipeline/dataset.h).
#include "pipeline/dataset.h"

#include "common/math.h"

#include <cmath>
#include <string>

namespace gt::pipeline {

namespace {

// Dimensions of hash_uniform: fixed numbers, so adding a randomised quantity never shifts the others.
enum Dim : uint32_t {
  kGesture = 1,
  kMoving = 2,
  kFromGesture = 3,
  kProgress = 4,
  kDistance = 10,
  kAzimuth = 11,
  kElevation = 12,
  kRoll = 13,
  kFov = 14,
  kScale = 20,
  kWristX = 21,
  kWristY = 22,
  kWristZ = 23,
};

uint64_t splitmix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// [lo, hi] with lo <= hi, both in `domain`.
UniformRange range(const json::Value& v, const json::Range& domain, std::string_view unit = {}) {
  const json::Array a(v);
  a.expect_size(2, "[lo, hi]");
  UniformRange r{a[0].number(domain, unit), a[1].number(domain, unit)};
  if (r.lo > r.hi) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "reversed range [%g, %g]: write [%g, %g]", r.lo, r.hi, r.hi, r.lo);
    v.fail(buf);
  }
  return r;
}

}  // namespace

double hash_uniform(uint64_t seed, uint64_t frame, uint32_t dimension) {
  const uint64_t h = splitmix64(splitmix64(splitmix64(seed) ^ frame) ^ dimension);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

DatasetSpec parse_dataset(const json::Value& section, const motion::GestureLibrary& library) {
  json::Object o(section);
  DatasetSpec d;
  d.frames = static_cast<int>(o.at("frames", "the number of frames, at least 1").integer(1, 10'000'000));
  if (const auto s = o.find("seed")) d.seed = static_cast<uint64_t>(s->integer(0, 4294967295LL));
  if (const auto g = o.find("gestures")) {
    const json::Array a(*g);
    if (a.size() == 0) g->fail("expected a non-empty list of gesture names");
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string name = a[i].nonempty_string("a gesture name");
      const int idx = library.index_of(name);
      if (idx < 0) a[i].fail("unknown gesture \"" + name + "\"");
      d.gestures.push_back(idx);
    }
  } else {
    for (size_t i = 0; i < library.gestures().size(); ++i) d.gestures.push_back(static_cast<int>(i));
  }
  if (const auto m = o.find("moving_fraction")) d.moving_fraction = m->number(json::Range::closed(0, 1));
  if (const auto m = o.find("minor_frames")) d.minor_frames = static_cast<int>(m->integer(1, 10000));
  o.finish();
  return d;
}

Randomize parse_randomize(const json::Value& section) {
  json::Object o(section);
  Randomize r;
  if (const auto s = o.find("seed")) r.seed = static_cast<uint64_t>(s->integer(0, 4294967295LL));
  if (const auto p = o.find("per")) {
    const std::string per = p->string();
    if (per != "frame" && per != "sequence") p->fail("expected \"frame\" or \"sequence\"");
    r.per_frame = per == "frame";
  }
  if (const auto c = o.find("camera")) {
    json::Object co(*c);
    Randomize::Camera cam;
    if (const auto t = co.find("target")) cam.target = t->vec3();
    if (const auto d = co.find("distance_m")) cam.distance_m = range(*d, json::Range::open_closed(0, 100), "m");
    if (const auto a = co.find("azimuth_deg")) cam.azimuth_deg = range(*a, json::Range::closed(-360, 360), "deg");
    if (const auto e = co.find("elevation_deg")) cam.elevation_deg = range(*e, json::Range::closed(-89, 89), "deg");
    if (const auto l = co.find("roll_deg")) cam.roll_deg = range(*l, json::Range::closed(-180, 180), "deg");
    if (const auto f = co.find("fov_deg")) cam.fov_deg = range(*f, json::Range::closed(1, 170), "deg");
    co.finish();
    r.camera = cam;
  }
  if (const auto s = o.find("hand_scale")) r.hand_scale = range(*s, json::Range::closed(0.5, 2.0));
  if (const auto w = o.find("wrist_deg")) r.wrist_deg = range(*w, json::Range::closed(-180, 180), "deg");
  o.finish();
  return r;
}

DatasetFrame dataset_frame(const DatasetSpec& spec, int frame) {
  DatasetFrame f;
  const auto pick = [&](uint32_t dim) {
    const size_t n = spec.gestures.size();
    return spec.gestures[std::min(n - 1, static_cast<size_t>(hash_uniform(spec.seed, frame, dim) * n))];
  };
  f.to = f.from = pick(kGesture);
  if (hash_uniform(spec.seed, frame, kMoving) < spec.moving_fraction) {
    // Along a transition from another gesture of the list (the same one if the list has one), anywhere
    // strictly before the arrival: progress in (0, 1).
    f.from = pick(kFromGesture);
    for (uint32_t k = 1; f.from == f.to && k < 16 && spec.gestures.size() > 1; ++k)
      f.from = pick(kFromGesture + 100 * k);
    f.progress = 1e-3 + (1 - 2e-3) * hash_uniform(spec.seed, frame, kProgress);
    f.held = f.from == f.to;
    if (f.held) f.progress = 1;
  }
  return f;
}

render::CameraDesc randomized_camera(const Randomize& r, const render::CameraDesc& base, int frame) {
  if (!r.camera) return base;
  const Randomize::Camera& c = *r.camera;
  const auto u = [&](uint32_t dim) { return hash_uniform(r.seed, frame, dim); };
  const double d = c.distance_m.at(u(kDistance));
  const double az = c.azimuth_deg.at(u(kAzimuth)) * kDegToRad, el = c.elevation_deg.at(u(kElevation)) * kDegToRad;
  const double roll = c.roll_deg.at(u(kRoll)) * kDegToRad;
  render::CameraDesc out = base;
  out.look_at = c.target;
  const Imath::V3d dir(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
  out.position = c.target + dir * d;
  // Up: world +Y made orthogonal to the view, turned by the roll about the view axis.
  const Imath::V3d fwd = -dir;
  const Imath::V3d right = fwd.cross(Imath::V3d(0, 1, 0)).normalized();
  const Imath::V3d up0 = right.cross(fwd);
  out.up = up0 * std::cos(roll) - right * std::sin(roll);
  if (c.fov_deg) out.fov_deg = c.fov_deg->at(u(kFov));
  if (base.f_stop > 0 && base.focus_m <= 0) out.focus_m = d;
  return out;
}

Imath::M44d randomized_hand(const Randomize& r, const Imath::V3d& wrist, int frame) {
  Imath::M44d m;
  if (!r.hand_scale && !r.wrist_deg) return m;
  const auto u = [&](uint32_t dim) { return hash_uniform(r.seed, frame, dim); };
  Imath::M44d to_origin, back, s, rot;
  to_origin.setTranslation(-wrist);
  back.setTranslation(wrist);
  if (r.hand_scale) {
    const double k = r.hand_scale->at(u(kScale));
    s.setScale(Imath::V3d(k, k, k));
  }
  if (r.wrist_deg)
    rot.setEulerAngles(
        Imath::V3d(r.wrist_deg->at(u(kWristX)), r.wrist_deg->at(u(kWristY)), r.wrist_deg->at(u(kWristZ))) * kDegToRad);
  return to_origin * s * rot * back;
}

}  // namespace gt::pipeline
