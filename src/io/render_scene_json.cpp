// Render sections of the scene JSON -> render::RenderParts, validated field by field (type, range, NaN,
// unknown keys). Units: metres, degrees in the file (radians in code), glTF light units (candela, lux).
#include "io/render_scene_json.h"

#include "common/input_error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <sstream>

namespace gt::io {

namespace {

using nlohmann::json;
constexpr double kDegToRad = M_PI / 180.0;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& ptr, const std::string& what) const { throw InputError(file_, ptr, what); }

  void require_object(const json& j, const std::string& ptr) const {
    if (!j.is_object()) fail(ptr, "expected an object, got " + describe(j));
  }

  void only_keys(const json& j, const std::string& ptr, std::initializer_list<const char*> allowed) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok |= it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(ptr + "/" + it.key(), "unknown key \"" + it.key() + "\" (allowed: " + list + ")");
      }
    }
  }

  double number(const json& j, const std::string& ptr, double lo, double hi, bool lo_open = false,
                bool hi_open = false) const {
    if (!j.is_number()) fail(ptr, "expected a number, got " + describe(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(ptr, "expected a finite number");
    if (v < lo || v > hi || (lo_open && v == lo) || (hi_open && v == hi)) {
      std::ostringstream s;
      s << "expected a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]") << ", got "
        << v;
      fail(ptr, s.str());
    }
    return v;
  }

  long long integer(const json& j, const std::string& ptr, long long lo, long long hi) const {
    if (!j.is_number()) fail(ptr, "expected an integer, got " + describe(j));
    const double v = j.get<double>();
    if (!std::isfinite(v) || v != std::floor(v)) fail(ptr, "expected an integer, got " + j.dump());
    if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail(ptr, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j.dump());
    return static_cast<long long>(v);
  }

  bool boolean(const json& j, const std::string& ptr) const {
    if (!j.is_boolean()) fail(ptr, "expected true or false, got " + describe(j));
    return j.get<bool>();
  }

  std::string string(const json& j, const std::string& ptr) const {
    if (!j.is_string()) fail(ptr, "expected a string, got " + describe(j));
    return j.get<std::string>();
  }

  std::string choice(const json& j, const std::string& ptr, std::initializer_list<const char*> options) const {
    const std::string s = string(j, ptr);
    std::string list;
    for (const char* o : options) {
      if (s == o) return s;
      list += (list.empty() ? "\"" : ", \"") + std::string(o) + "\"";
    }
    fail(ptr, "expected one of " + list + ", got \"" + s + "\"");
  }

  Imath::V3d vec3(const json& j, const std::string& ptr, double lo = -1e6, double hi = 1e6) const {
    if (!j.is_array() || j.size() != 3) fail(ptr, "expected an array of 3 numbers, got " + describe(j));
    Imath::V3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(j[i], ptr + "/" + std::to_string(i), lo, hi);
    return v;
  }

  Imath::V3d direction(const json& j, const std::string& ptr) const {
    const Imath::V3d v = vec3(j, ptr);
    if (!(v.length() > 1e-12)) fail(ptr, "expected a non-zero direction");
    return v.normalized();
  }

  Imath::V3f color(const json& j, const std::string& ptr) const { return Imath::V3f(vec3(j, ptr, 0.0, 1e9)); }

  // An existing file resolved against the scene file's folder.
  std::string path(const json& j, const std::string& ptr) const {
    const std::string rel = string(j, ptr);
    if (rel.empty()) fail(ptr, "expected a file path");
    std::filesystem::path p(rel);
    if (p.is_relative()) p = std::filesystem::path(file_).parent_path() / p;
    if (!std::filesystem::is_regular_file(p)) fail(ptr, "file not found: " + p.string());
    return p.string();
  }

  static std::string describe(const json& j) {
    std::string d = j.dump();
    if (d.size() > 40) d = d.substr(0, 37) + "...";
    return std::string(j.type_name()) + " " + d;
  }

 private:
  std::string file_;
};

void parse_camera(const Reader& r, const json& j, render::CameraDesc& c) {
  const std::string p = "/camera";
  r.require_object(j, p);
  r.only_keys(j, p, {"position", "look_at", "up", "fov_deg", "f_stop", "focus_m", "gltf_camera"});
  if (j.contains("gltf_camera")) {
    for (const char* k : {"position", "look_at", "up", "fov_deg"})
      if (j.contains(k))
        r.fail(p + "/" + k, std::string("\"") + k + "\" cannot be combined with \"gltf_camera\" (allowed with it: "
                                                     "f_stop, focus_m)");
    c.gltf_camera = r.string(j["gltf_camera"], p + "/gltf_camera");
    if (c.gltf_camera.empty()) r.fail(p + "/gltf_camera", "expected a glTF camera name");
  }
  if (j.contains("position")) c.position = r.vec3(j["position"], p + "/position");
  if (j.contains("look_at")) c.look_at = r.vec3(j["look_at"], p + "/look_at");
  if (j.contains("up")) c.up = r.direction(j["up"], p + "/up");
  if (j.contains("fov_deg")) c.fov_deg = r.number(j["fov_deg"], p + "/fov_deg", 0, 179, true, false);
  if (j.contains("f_stop")) {
    c.f_stop = r.number(j["f_stop"], p + "/f_stop", 0, 1024);
    if (c.f_stop > 0 && c.f_stop < 0.5) r.fail(p + "/f_stop", "expected 0 (pinhole) or an f-number >= 0.5");
  }
  if (j.contains("focus_m")) c.focus_m = r.number(j["focus_m"], p + "/focus_m", 0, 1e6, true, false);
  if (c.gltf_camera.empty()) {
    const Imath::V3d fwd = c.look_at - c.position;
    if (!(fwd.length() > 1e-9)) r.fail(p + "/look_at", "expected look_at different from position");
    if (fwd.normalized().cross(c.up.normalized()).length() < 1e-6)
      r.fail(p + "/up", "expected an up vector not parallel to the view direction");
  }
}

render::EnvironmentDesc parse_environment_like(const Reader& r, const json& j, const std::string& p,
                                               std::initializer_list<const char*> extra_keys) {
  render::EnvironmentDesc e;
  std::vector<const char*> keys = {"color", "map", "strength", "rotation_deg"};
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : keys) ok |= it.key() == k;
    if (!ok) {
      std::string list;
      for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      r.fail(p + "/" + it.key(), "unknown key \"" + it.key() + "\" (allowed: " + list + ")");
    }
  }
  if (j.contains("color") && j.contains("map")) r.fail(p + "/map", "give either \"color\" or \"map\", not both");
  if (j.contains("map")) {
    e.type = render::EnvironmentDesc::Type::Map;
    e.map_path = r.path(j["map"], p + "/map");
    e.color = {1, 1, 1};
  } else {
    e.type = render::EnvironmentDesc::Type::Constant;
    e.color = j.contains("color") ? r.color(j["color"], p + "/color") : Imath::V3f(1, 1, 1);
    if (j.contains("rotation_deg")) r.fail(p + "/rotation_deg", "\"rotation_deg\" needs a \"map\"");
  }
  e.strength = j.contains("strength") ? static_cast<float>(r.number(j["strength"], p + "/strength", 0, 1e9)) : 1.0f;
  if (j.contains("rotation_deg"))
    e.rotation_deg = static_cast<float>(r.number(j["rotation_deg"], p + "/rotation_deg", -3600, 3600));
  return e;
}

void parse_light(const Reader& r, const json& j, const std::string& p, render::RenderParts& parts,
                 bool& dome_seen) {
  r.require_object(j, p);
  if (!j.contains("type")) r.fail(p + "/type", "missing \"type\" (point, spot, directional, area or dome)");
  const std::string type = r.choice(j["type"], p + "/type", {"point", "spot", "directional", "area", "dome"});
  const auto str = [&](const char* k, const std::string& def) {
    return j.contains(k) ? r.string(j[k], p + "/" + k) : def;
  };
  if (type == "dome") {
    if (dome_seen) r.fail(p, "only one dome light is allowed");
    if (parts.environment_given) r.fail(p, "a dome light and an \"environment\" section both set the environment");
    dome_seen = true;
    parts.environment = parse_environment_like(r, j, p, {"type", "name"});
    parts.environment_given = true;
    return;
  }
  if (type == "area") {
    r.only_keys(j, p, {"type", "name", "position", "look_at", "up", "size", "color", "intensity",
                       "visible_to_camera", "two_sided"});
    render::AreaLightDesc a;
    a.name = str("name", "area-light-" + p.substr(p.rfind('/') + 1));
    for (const char* k : {"position", "look_at", "size", "intensity"})
      if (!j.contains(k)) r.fail(p + "/" + k, std::string("missing \"") + k + "\" for an area light");
    a.position = Imath::V3f(r.vec3(j["position"], p + "/position"));
    a.look_at = Imath::V3f(r.vec3(j["look_at"], p + "/look_at"));
    if ((a.look_at - a.position).length() <= 0) r.fail(p + "/look_at", "expected look_at different from position");
    if (j.contains("up")) a.up = Imath::V3f(r.direction(j["up"], p + "/up"));
    const json& s = j["size"];
    if (!s.is_array() || s.size() != 2) r.fail(p + "/size", "expected [width, height] in metres");
    a.size = Imath::V2f(static_cast<float>(r.number(s[0], p + "/size/0", 0, 1e4, true)),
                        static_cast<float>(r.number(s[1], p + "/size/1", 0, 1e4, true)));
    if (j.contains("color")) a.color = r.color(j["color"], p + "/color");
    a.intensity = static_cast<float>(r.number(j["intensity"], p + "/intensity", 0, 1e9));
    if (j.contains("visible_to_camera")) a.visible_to_camera = r.boolean(j["visible_to_camera"], p + "/visible_to_camera");
    if (j.contains("two_sided")) a.two_sided = r.boolean(j["two_sided"], p + "/two_sided");
    parts.lights.areas.push_back(a);
    return;
  }
  render::PunctualLight l;
  l.name = str("name", type + "-light-" + p.substr(p.rfind('/') + 1));
  if (type == "point") {
    r.only_keys(j, p, {"type", "name", "position", "color", "intensity", "range"});
    l.type = render::PunctualLight::Type::Point;
  } else if (type == "spot") {
    r.only_keys(j, p, {"type", "name", "position", "direction", "look_at", "color", "intensity", "range",
                       "inner_cone_deg", "outer_cone_deg"});
    l.type = render::PunctualLight::Type::Spot;
  } else {
    r.only_keys(j, p, {"type", "name", "direction", "color", "intensity"});
    l.type = render::PunctualLight::Type::Directional;
  }
  if (!j.contains("intensity"))
    r.fail(p + "/intensity", type == "directional" ? "missing \"intensity\" (lux)" : "missing \"intensity\" (candela)");
  l.intensity = static_cast<float>(r.number(j["intensity"], p + "/intensity", 0, 1e12));
  if (j.contains("color")) l.color = r.color(j["color"], p + "/color");
  if (type != "directional") {
    if (!j.contains("position")) r.fail(p + "/position", "missing \"position\" for a " + type + " light");
    l.position = Imath::V3f(r.vec3(j["position"], p + "/position"));
    if (j.contains("range")) l.range = static_cast<float>(r.number(j["range"], p + "/range", 0, 1e9));
  }
  if (type == "spot" || type == "directional") {
    if (j.contains("direction") && j.contains("look_at"))
      r.fail(p + "/look_at", "give either \"direction\" or \"look_at\", not both");
    if (j.contains("direction")) {
      l.direction = Imath::V3f(r.direction(j["direction"], p + "/direction"));
    } else if (j.contains("look_at")) {
      const Imath::V3d d = r.vec3(j["look_at"], p + "/look_at") - Imath::V3d(l.position);
      if (!(d.length() > 0)) r.fail(p + "/look_at", "expected look_at different from position");
      l.direction = Imath::V3f(d.normalized());
    } else {
      r.fail(p + "/direction", "missing \"direction\" (the way the light points)");
    }
  }
  if (type == "spot") {
    const double outer = j.contains("outer_cone_deg")
                             ? r.number(j["outer_cone_deg"], p + "/outer_cone_deg", 0, 90, true, false)
                             : 45.0;
    const double inner =
        j.contains("inner_cone_deg") ? r.number(j["inner_cone_deg"], p + "/inner_cone_deg", 0, 90) : 0.0;
    if (inner >= outer) r.fail(p + "/inner_cone_deg", "expected inner_cone_deg < outer_cone_deg");
    l.inner_cone_rad = static_cast<float>(inner * kDegToRad);
    l.outer_cone_rad = static_cast<float>(outer * kDegToRad);
  }
  parts.lights.punctual.push_back(l);
}

void parse_render(const Reader& r, const json& j, render::RenderSettings& s, render::LightRig& rig) {
  const std::string p = "/render";
  r.require_object(j, p);
  r.only_keys(j, p, {"resolution", "spp", "max_depth", "seed", "shutter", "motion_steps", "filter",
                     "filter_radius_px", "clamp", "transparent", "material_override", "studio_backdrop",
                     "adaptive", "light_sampling"});
  if (j.contains("resolution")) {
    const json& res = j["resolution"];
    if (!res.is_array() || res.size() != 2) r.fail(p + "/resolution", "expected [width, height] in pixels");
    s.width = static_cast<int>(r.integer(res[0], p + "/resolution/0", 1, 16384));
    s.height = static_cast<int>(r.integer(res[1], p + "/resolution/1", 1, 16384));
  }
  if (j.contains("spp")) s.spp = static_cast<int>(r.integer(j["spp"], p + "/spp", 1, 1 << 20));
  if (j.contains("max_depth")) s.max_depth = static_cast<int>(r.integer(j["max_depth"], p + "/max_depth", 0, 1024));
  if (j.contains("seed")) s.seed = static_cast<uint32_t>(r.integer(j["seed"], p + "/seed", 0, 4294967295LL));
  if (j.contains("shutter")) s.shutter = r.number(j["shutter"], p + "/shutter", 0, 1);
  if (j.contains("motion_steps"))
    s.motion_steps = static_cast<int>(r.integer(j["motion_steps"], p + "/motion_steps", 1, 129));
  if (j.contains("filter"))
    s.filter = r.choice(j["filter"], p + "/filter", {"blackman-harris", "gaussian"}) == "gaussian"
                   ? render::PixelFilter::Gaussian
                   : render::PixelFilter::BlackmanHarris;
  if (j.contains("filter_radius_px"))
    s.filter_radius_px = static_cast<float>(r.number(j["filter_radius_px"], p + "/filter_radius_px", 0.5, 4));
  if (j.contains("clamp")) {
    const json& c = j["clamp"];
    if (c.is_null() || (c.is_boolean() && !c.get<bool>())) s.clamp = 0;
    else if (c.is_boolean()) r.fail(p + "/clamp", "expected false, null or a positive radiance limit");
    else s.clamp = static_cast<float>(r.number(c, p + "/clamp", 0, 1e12));
  }
  if (j.contains("transparent")) s.transparent = r.boolean(j["transparent"], p + "/transparent");
  if (j.contains("light_sampling"))
    s.sample_all_lights = r.choice(j["light_sampling"], p + "/light_sampling", {"all", "one"}) == "all";
  if (j.contains("material_override")) {
    const json& m = j["material_override"];
    s.material_override = m.is_null() ? "" : r.choice(m, p + "/material_override", {"white-clay", "lambert"});
  }
  if (j.contains("adaptive")) {
    // "adaptive": false | null | {"threshold": 0.004, "min_spp": 32}
    const json& a = j["adaptive"];
    const std::string ap = p + "/adaptive";
    if (a.is_null() || (a.is_boolean() && !a.get<bool>())) {
      s.adaptive_threshold = 0;
    } else {
      if (!a.is_object()) r.fail(ap, "expected false, null or {\"threshold\": T, \"min_spp\": N}");
      r.only_keys(a, ap, {"threshold", "min_spp"});
      if (!a.contains("threshold")) r.fail(ap + "/threshold", "missing: the display-value noise threshold, e.g. 0.004");
      s.adaptive_threshold = static_cast<float>(r.number(a["threshold"], ap + "/threshold", 0, 1));
      if (a.contains("min_spp")) s.adaptive_min_spp = static_cast<int>(r.integer(a["min_spp"], ap + "/min_spp", 2, 1 << 20));
    }
  }
  if (j.contains("studio_backdrop")) rig.studio_backdrop = r.boolean(j["studio_backdrop"], p + "/studio_backdrop");
}

}  // namespace

render::RenderParts parse_render_parts(const nlohmann::json& scene, const std::string& scene_path) {
  const Reader r(scene_path);
  render::RenderParts parts;
  if (!scene.is_object()) r.fail("", "expected the scene to be a JSON object");
  if (scene.contains("camera")) parse_camera(r, scene["camera"], parts.camera);
  if (scene.contains("render")) parse_render(r, scene["render"], parts.settings, parts.lights);
  if (scene.contains("environment")) {
    r.require_object(scene["environment"], "/environment");
    parts.environment = parse_environment_like(r, scene["environment"], "/environment", {});
    parts.environment_given = true;
  }
  if (scene.contains("lights")) {
    const json& l = scene["lights"];
    if (l.is_string()) {
      if (l.get<std::string>() != "studio")
        r.fail("/lights", "expected an array of lights or \"studio\" (the default rig)");
      parts.lights.use_studio_rig = true;
    } else if (l.is_array()) {
      parts.lights.use_studio_rig = false;
      bool dome_seen = false;
      for (size_t i = 0; i < l.size(); ++i) parse_light(r, l[i], "/lights/" + std::to_string(i), parts, dome_seen);
    } else {
      r.fail("/lights", "expected an array of lights or \"studio\", got " + Reader::describe(l));
    }
  }
  return parts;
}

}  // namespace gt::io
