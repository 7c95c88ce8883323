// Data-set frames and randomisation (pipeline/dataset.h).
#include "pipeline/dataset.h"

#include "common/math.h"
#include "render/studio_rig.h"

#include <algorithm>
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
  kPalm = 30,
  kFingerLength = 31,  // + finger (0..4)
  kSegment = 40,       // + joint (0..24)
  kAlbedo = 70,
  kRoughness = 71,
  kBackdrop = 72,  // + channel (0..2)
  kKeyAzimuth = 80,
  kKeyElevation = 81,
  kTemperature = 82,
  kIntensity = 83,
  kEnvMap = 90,
  kEnvRotation = 91,
  kEnvStrength = 92,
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

// [[r, g, b], [r, g, b]], every channel in [0, 1].
Randomize::ColorRange color_range(const json::Value& v) {
  const json::Array a(v);
  a.expect_size(2, "[[r, g, b], [r, g, b]]");
  Randomize::ColorRange c;
  c.lo = Imath::V3f(a[0].vec3(json::Range::closed(0, 1)));
  c.hi = Imath::V3f(a[1].vec3(json::Range::closed(0, 1)));
  return c;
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
  if (const auto p = o.find("proportions")) {
    json::Object po(*p);
    Randomize::Proportions pr;
    const json::Range anatomical = json::Range::closed(0.8, 1.2);
    if (const auto v = po.find("palm")) pr.palm = range(*v, anatomical);
    if (const auto v = po.find("fingers")) pr.fingers = range(*v, anatomical);
    if (const auto v = po.find("segments")) pr.segments = range(*v, anatomical);
    po.finish();
    r.proportions = pr;
  }
  if (const auto m = o.find("materials")) {
    json::Object mo(*m);
    Randomize::Materials mat;
    if (const auto v = mo.find("albedo")) mat.albedo = color_range(*v);
    if (const auto v = mo.find("roughness")) mat.roughness = range(*v, json::Range::closed(0, 1));
    mo.finish();
    r.materials = mat;
  }
  if (const auto b = o.find("backdrop")) {
    json::Object bo(*b);
    r.backdrop_albedo = color_range(bo.at("albedo", "[[r, g, b], [r, g, b]]"));
    bo.finish();
  }
  if (const auto l = o.find("lights")) {
    json::Object lo(*l);
    Randomize::Lights li;
    if (const auto v = lo.find("key_azimuth_deg"))
      li.key_azimuth_deg = range(*v, json::Range::closed(-360, 360), "deg");
    if (const auto v = lo.find("key_elevation_deg"))
      li.key_elevation_deg = range(*v, json::Range::closed(-89, 89), "deg");
    if (const auto v = lo.find("temperature_k")) li.temperature_k = range(*v, json::Range::closed(1667, 25000), "K");
    if (const auto v = lo.find("intensity")) li.intensity = range(*v, json::Range::closed(0, 100));
    lo.finish();
    r.lights = li;
  }
  if (const auto e = o.find("environment")) {
    json::Object eo(*e);
    Randomize::EnvironmentMaps env;
    env.folder = eo.at("folder", "a folder of .exr or .hdr lat-long maps").nonempty_string("a folder path");
    if (const auto v = eo.find("rotation_deg")) env.rotation_deg = range(*v, json::Range::closed(-360, 360), "deg");
    if (const auto v = eo.find("strength")) env.strength = range(*v, json::Range::closed(0, 1000));
    eo.finish();
    r.environment = env;
  }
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

std::array<double, kJointCount> segment_factors(const Randomize& r, int frame) {
  std::array<double, kJointCount> f;
  f.fill(1.0);
  if (!r.proportions) return f;
  const Randomize::Proportions& p = *r.proportions;
  const auto u = [&](uint32_t dim) { return hash_uniform(r.seed, frame, dim); };
  const double palm = p.palm ? p.palm->at(u(kPalm)) : 1.0;
  for (int finger = 0; finger < kFingerCount; ++finger) {
    const double digit = p.fingers ? p.fingers->at(u(kFingerLength + finger)) : 1.0;
    const int first = finger_first_joint(finger);
    // The first joint's translation places the ray's base on the palm (kept); each later one is a segment.
    for (int j = first + 1; j < first + finger_joint_count(finger); ++j) {
      const bool metacarpal = finger > 0 && j == first + 1;
      f[j] = (metacarpal ? palm : digit) * (p.segments ? p.segments->at(u(kSegment + j)) : 1.0);
    }
  }
  return f;
}

std::array<JointRest, kJointCount> scaled_rest(const std::array<JointRest, kJointCount>& base,
                                               const std::array<double, kJointCount>& factors) {
  std::array<JointRest, kJointCount> out = base;
  for (int j = 0; j < kJointCount; ++j) out[j].translation *= factors[j];
  return out;
}

double bone_mesh_factor(const std::array<double, kJointCount>& factors, int joint) {
  if (joint == kWrist) return 1.0;
  // Within a digit joints are consecutive: the bone of joint j spans to j + 1; a tip carries the distal's.
  for (int finger = 0; finger < kFingerCount; ++finger) {
    const int first = finger_first_joint(finger), last = first + finger_joint_count(finger) - 1;
    if (joint >= first && joint < last) return factors[joint + 1];
    if (joint == last) return factors[joint];
  }
  return 1.0;
}

Imath::V3f blackbody_rgb(double t) {
  // Kim et al. 2002 cubic fits of the Planckian locus in CIE 1931 xy.
  const double t1 = 1e3 / t, t2 = t1 * t1, t3 = t2 * t1;
  const double x = t <= 4000 ? -0.2661239 * t3 - 0.2343589 * t2 + 0.8776956 * t1 + 0.179910
                             : -3.0258469 * t3 + 2.1070379 * t2 + 0.2226347 * t1 + 0.240390;
  const double x2 = x * x, x3 = x2 * x;
  const double y = t <= 2222   ? -1.1063814 * x3 - 1.34811020 * x2 + 2.18555832 * x - 0.20219683
                   : t <= 4000 ? -0.9549476 * x3 - 1.37418593 * x2 + 2.09137015 * x - 0.16748867
                               : 3.0817580 * x3 - 5.87338670 * x2 + 3.75112997 * x - 0.37001483;
  const double X = x / y, Y = 1.0, Z = (1 - x - y) / y;  // luminance 1
  double rgb[3] = {3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z, -0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z,
                   0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z};
  for (double& c : rgb) c = std::max(c, 0.0);
  // Clipping a negative channel changes the luminance a little: put it back to 1.
  const double lum = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
  return Imath::V3f(float(rgb[0] / lum), float(rgb[1] / lum), float(rgb[2] / lum));
}

bool look_varies(const Randomize& r) {
  return (r.materials && (r.materials->albedo || r.materials->roughness)) || r.backdrop_albedo || r.lights ||
         r.environment;
}

void make_studio_rig_explicit(render::SceneGeometry& geo, render::RenderParts& parts) {
  if (!parts.lights.use_studio_rig) return;
  const render::StudioRig rig = render::default_studio_rig();
  parts.lights.areas.insert(parts.lights.areas.end(), rig.areas.begin(), rig.areas.end());
  if (!parts.environment_given) {
    parts.environment = rig.environment;
    parts.environment_given = true;
  }
  if (rig.cyclorama && parts.lights.studio_backdrop) render::append_cyclorama(geo);
  parts.lights.use_studio_rig = false;
}

void randomized_look(const Randomize& r, int frame, render::SceneGeometry& geo, render::RenderParts& parts) {
  const auto u = [&](uint32_t dim) { return hash_uniform(r.seed, frame, dim); };
  if (r.lights) {
    const Randomize::Lights& l = *r.lights;
    const float k = l.intensity ? static_cast<float>(l.intensity->at(u(kIntensity))) : 1.0f;
    for (render::AreaLightDesc& key : parts.lights.areas) {
      if (key.name.rfind("studio-", 0) != 0) continue;
      key.intensity *= k;
      if (key.name != "studio-key") continue;
      const Imath::V3f rel = key.position - key.look_at;
      const double dist = rel.length();
      double az = std::atan2(rel.x, rel.z), el = std::asin(rel.y / dist);
      if (l.key_azimuth_deg) az = l.key_azimuth_deg->at(u(kKeyAzimuth)) * kDegToRad;
      if (l.key_elevation_deg) el = l.key_elevation_deg->at(u(kKeyElevation)) * kDegToRad;
      key.position = key.look_at + Imath::V3f(float(dist * std::cos(el) * std::sin(az)), float(dist * std::sin(el)),
                                              float(dist * std::cos(el) * std::cos(az)));
      if (l.temperature_k) key.color = blackbody_rgb(l.temperature_k->at(u(kTemperature)));
    }
    if (!r.environment) parts.environment.strength *= k;
  }
  if (r.environment && !r.environment->maps.empty()) {
    const Randomize::EnvironmentMaps& e = *r.environment;
    const size_t n = e.maps.size();
    render::EnvironmentDesc env;
    env.type = render::EnvironmentDesc::Type::Map;
    env.map_path = e.maps[std::min(n - 1, static_cast<size_t>(u(kEnvMap) * n))];
    env.rotation_deg = static_cast<float>(e.rotation_deg.at(u(kEnvRotation)));
    env.strength = static_cast<float>(e.strength.at(u(kEnvStrength)));
    parts.environment = env;
    parts.environment_given = true;
  }
  std::vector<char> hand(geo.materials.size(), 0);
  for (const render::MeshInstance& inst : geo.instances) {
    if (inst.joint < 0 && !inst.deforms) continue;
    const int m = geo.meshes[inst.mesh].material;
    if (m >= 0) hand[m] = 1;
  }
  for (size_t m = 0; m < geo.materials.size(); ++m) {
    render::Material& mat = geo.materials[m];
    if (mat.is_emissive()) continue;
    if (hand[m] && r.materials) {
      if (r.materials->albedo) {
        const float t = static_cast<float>(u(kAlbedo));
        const Imath::V3f c = r.materials->albedo->lo + (r.materials->albedo->hi - r.materials->albedo->lo) * t;
        mat.base_color_factor = Imath::V4f(c.x, c.y, c.z, mat.base_color_factor.w);
      }
      if (r.materials->roughness) mat.roughness_factor = static_cast<float>(r.materials->roughness->at(u(kRoughness)));
    } else if (!hand[m] && r.backdrop_albedo) {
      const Randomize::ColorRange& c = *r.backdrop_albedo;
      for (int ch = 0; ch < 3; ++ch)
        mat.base_color_factor[ch] = c.lo[ch] + (c.hi[ch] - c.lo[ch]) * static_cast<float>(u(kBackdrop + ch));
    }
  }
}

}  // namespace gt::pipeline
