// Render sections of the scene JSON -> render::RenderParts, validated field by field through the one JSON
// reader (type, declared range, NaN, unknown keys). Units: metres, degrees in the file (radians in code),
// glTF light units (candela, lux).
#include "pipeline/render_sections.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/math.h"
#include "common/printable.h"

#include <cmath>
#include <filesystem>

namespace gt::pipeline {

namespace {

using json::Object;
using json::Range;
using json::Value;

Imath::V3d direction(const Value& v) {
  const Imath::V3d d = v.vec3(Range::closed(-1e6, 1e6));
  if (!(d.length() > 1e-12)) v.fail("expected a non-zero direction");
  return d.normalized();
}

Imath::V3f color(const Value& v) { return Imath::V3f(v.vec3(Range::closed(0.0, 1e9))); }
Imath::V3d position(const Value& v) { return v.vec3(Range::closed(-1e6, 1e6)); }

// An existing file resolved against the scene file's folder.
std::string existing_file(const Value& v) {
  const std::string rel = v.string();
  if (rel.empty()) v.fail("expected a file path");
  std::filesystem::path p(rel);
  if (p.is_relative()) p = std::filesystem::path(v.file()).parent_path() / p;
  if (const auto why = confinement_error(p)) v.fail("path " + quote(rel, 120) + " " + *why);
  if (!std::filesystem::is_regular_file(p)) v.fail("file not found: " + quote(p.string(), 120));
  return p.string();
}

void parse_camera(const Value& v, render::CameraDesc& c) {
  Object j(v);
  const auto gltf = j.find("gltf_camera");
  const auto pos = j.find("position"), look = j.find("look_at"), up = j.find("up"), fov = j.find("fov_deg");
  const auto f_stop = j.find("f_stop"), focus = j.find("focus_m");
  j.finish();
  if (gltf) {
    for (const auto* k : {&pos, &look, &up, &fov})
      if (*k)
        (*k)->fail(quote((*k)->pointer().substr(j.pointer().size() + 1)) +
                   " cannot be combined with \"gltf_camera\" (allowed with it: f_stop, focus_m)");
    c.gltf_camera = gltf->string();
    if (c.gltf_camera.empty()) gltf->fail("expected a glTF camera name");
  }
  if (pos) c.position = position(*pos);
  if (look) c.look_at = position(*look);
  if (up) c.up = direction(*up);
  if (fov) c.fov_deg = fov->number(Range::open_closed(0, 179));
  if (f_stop) {
    c.f_stop = f_stop->number(Range::closed(0, 1024));
    if (c.f_stop > 0 && c.f_stop < 0.5) f_stop->fail("expected 0 (pinhole) or an f-number >= 0.5");
  }
  if (focus) c.focus_m = focus->number(Range::open_closed(0, 1e6));
  if (c.gltf_camera.empty()) {
    const Imath::V3d fwd = c.look_at - c.position;
    if (!(fwd.length() > 1e-9))
      throw InputError(v.file(), v.pointer() + "/look_at", "expected look_at different from position");
    if (fwd.normalized().cross(c.up.normalized()).length() < 1e-6)
      throw InputError(v.file(), v.pointer() + "/up", "expected an up vector not parallel to the view direction");
  }
}

// An environment ("environment" section or a dome light; `j` has had its other keys asked already).
render::EnvironmentDesc parse_environment(Object& j) {
  render::EnvironmentDesc e;
  const auto col = j.find("color"), map = j.find("map"), strength = j.find("strength"), rot = j.find("rotation_deg");
  j.finish();
  if (col && map) map->fail("give either \"color\" or \"map\", not both");
  if (map) {
    e.type = render::EnvironmentDesc::Type::Map;
    e.map_path = existing_file(*map);
    e.color = {1, 1, 1};
  } else {
    e.type = render::EnvironmentDesc::Type::Constant;
    e.color = col ? color(*col) : Imath::V3f(1, 1, 1);
    if (rot) rot->fail("\"rotation_deg\" needs a \"map\"");
  }
  e.strength = strength ? static_cast<float>(strength->number(Range::closed(0, 1e9))) : 1.0f;
  if (rot) e.rotation_deg = static_cast<float>(rot->number(Range::closed(-3600, 3600)));
  return e;
}

enum class LightType { Point, Spot, Directional, Area, Dome };
constexpr NameTable<LightType, 5> kLightTypeNames{{{"point", LightType::Point},
                                                   {"spot", LightType::Spot},
                                                   {"directional", LightType::Directional},
                                                   {"area", LightType::Area},
                                                   {"dome", LightType::Dome}}};

void parse_area_light(Object& j, const std::string& index, render::RenderParts& parts) {
  render::AreaLightDesc a;
  const auto name = j.find("name"), pos = j.find("position"), look = j.find("look_at"), up = j.find("up");
  const auto size = j.find("size"), col = j.find("color"), intensity = j.find("intensity");
  const auto visible = j.find("visible_to_camera"), two_sided = j.find("two_sided");
  j.finish();
  a.name = name ? name->string() : "area-light-" + index;
  for (const char* k : {"position", "look_at", "size", "intensity"})
    if (!j.self().raw().contains(k)) j.at(k, std::string(k) + " of the area light");
  a.position = Imath::V3f(position(*pos));
  a.look_at = Imath::V3f(position(*look));
  if ((a.look_at - a.position).length() <= 0) look->fail("expected look_at different from position");
  if (up) a.up = Imath::V3f(direction(*up));
  if (!size->is_array() || size->raw().size() != 2) size->fail("expected [width, height] in metres");
  const json::Array s(*size);
  a.size = Imath::V2f(static_cast<float>(s[0].number(Range::open_closed(0, 1e4))),
                      static_cast<float>(s[1].number(Range::open_closed(0, 1e4))));
  if (col) a.color = color(*col);
  a.intensity = static_cast<float>(intensity->number(Range::closed(0, 1e9)));
  if (visible) a.visible_to_camera = visible->boolean();
  if (two_sided) a.two_sided = two_sided->boolean();
  parts.lights.areas.push_back(a);
}

void parse_punctual_light(Object& j, LightType type, const std::string& type_name, const std::string& index,
                          render::RenderParts& parts) {
  render::PunctualLight l;
  const auto name = j.find("name");
  const auto intensity = j.find("intensity"), col = j.find("color");
  std::optional<Value> pos, range, dir, look, inner, outer;
  if (type != LightType::Directional) {
    pos = j.find("position");
    range = j.find("range");
  }
  if (type != LightType::Point) {
    dir = j.find("direction");
    if (type == LightType::Spot) look = j.find("look_at");
  }
  if (type == LightType::Spot) {
    inner = j.find("inner_cone_deg");
    outer = j.find("outer_cone_deg");
  }
  j.finish();
  l.name = name ? name->string() : type_name + "-light-" + index;
  l.type = type == LightType::Point  ? render::PunctualLight::Type::Point
           : type == LightType::Spot ? render::PunctualLight::Type::Spot
                                     : render::PunctualLight::Type::Directional;
  if (!intensity)
    j.at("intensity", type == LightType::Directional ? "the illuminance in lux" : "the intensity in candela");
  l.intensity = static_cast<float>(intensity->number(Range::closed(0, 1e12)));
  if (col) l.color = color(*col);
  if (type != LightType::Directional) {
    if (!pos) j.at("position", "the position of a " + type_name + " light");
    l.position = Imath::V3f(position(*pos));
    if (range) l.range = static_cast<float>(range->number(Range::closed(0, 1e9)));
  }
  if (type != LightType::Point) {
    if (dir && look) look->fail("give either \"direction\" or \"look_at\", not both");
    if (dir) {
      l.direction = Imath::V3f(direction(*dir));
    } else if (look) {
      const Imath::V3d d = position(*look) - Imath::V3d(l.position);
      if (!(d.length() > 0)) look->fail("expected look_at different from position");
      l.direction = Imath::V3f(d.normalized());
    } else {
      j.at("direction", "the way the light points");
    }
  }
  if (type == LightType::Spot) {
    const double o = outer ? outer->number(Range::open_closed(0, 90)) : 45.0;
    const double in = inner ? inner->number(Range::closed(0, 90)) : 0.0;
    if (in >= o)
      throw InputError(j.file(), j.pointer() + "/inner_cone_deg", "expected inner_cone_deg < outer_cone_deg");
    l.inner_cone_rad = static_cast<float>(in * kDegToRad);
    l.outer_cone_rad = static_cast<float>(o * kDegToRad);
  }
  parts.lights.punctual.push_back(l);
}

void parse_light(const Value& v, render::RenderParts& parts, bool& dome_seen) {
  Object j(v);
  const std::string index = v.pointer().substr(v.pointer().rfind('/') + 1);
  const LightType type = j.at("type", "\"type\": point, spot, directional, area or dome").choice(kLightTypeNames);
  const std::string type_name(name_of(kLightTypeNames, type));
  if (type == LightType::Dome) {
    if (dome_seen) v.fail("only one dome light is allowed");
    if (parts.environment_given) v.fail("a dome light and an \"environment\" section both set the environment");
    dome_seen = true;
    j.allow({"name"});
    parts.environment = parse_environment(j);
    parts.environment_given = true;
    return;
  }
  if (type == LightType::Area) {
    parse_area_light(j, index, parts);
    return;
  }
  parse_punctual_light(j, type, type_name, index, parts);
}

void parse_render(const Value& v, render::RenderSettings& s, render::LightRig& rig) {
  Object j(v);
  const auto res = j.find("resolution"), spp = j.find("spp"), depth = j.find("max_depth"), seed = j.find("seed");
  const auto shutter = j.find("shutter"), steps = j.find("motion_steps"), filter = j.find("filter");
  const auto radius = j.find("filter_radius_px"), clamp = j.find("clamp"), transparent = j.find("transparent");
  const auto material = j.find("material_override"), backdrop = j.find("studio_backdrop");
  const auto adaptive = j.find("adaptive"), lights = j.find("light_sampling");
  const auto feature_spp = j.find("feature_spp"), edge_spp = j.find("edge_spp"), edge_radius = j.find("edge_radius_px");
  const auto hand_spp = j.find("hand_spp"), indirect = j.find("indirect_samples"), sky = j.find("sky_samples");
  const auto hand_radius = j.find("hand_radius_px");
  j.finish();
  if (res) {
    if (!res->is_array() || res->raw().size() != 2) res->fail("expected [width, height] in pixels");
    const json::Array r(*res);
    s.width = static_cast<int>(r[0].integer(1, 16384));
    s.height = static_cast<int>(r[1].integer(1, 16384));
  }
  if (spp) s.spp = static_cast<int>(spp->integer(1, 1 << 20));
  if (feature_spp) s.feature_spp = static_cast<int>(feature_spp->integer(0, 1 << 16));
  if (edge_spp) s.edge_spp = static_cast<int>(edge_spp->integer(0, 1 << 20));
  if (hand_spp) s.hand_spp = static_cast<int>(hand_spp->integer(0, 1 << 20));
  if (hand_radius) s.hand_radius_px = static_cast<int>(hand_radius->integer(0, render::kMaxHandRadius));
  if (indirect) s.indirect_samples = static_cast<int>(indirect->integer(1, render::kMaxIndirectSamples));
  if (sky) s.sky_samples = static_cast<int>(sky->integer(1, render::kMaxSkySamples));
  if (edge_radius) s.edge_radius_px = static_cast<float>(edge_radius->number(Range::closed(0, 64)));
  if (depth) s.max_depth = static_cast<int>(depth->integer(0, render::kMaxPathDepth));
  if (seed) s.seed = static_cast<uint32_t>(seed->integer(0, 4294967295LL));
  if (shutter) s.shutter = shutter->number(Range::closed(0, 1));
  if (steps) s.motion_steps = static_cast<int>(steps->integer(1, 129));
  if (filter) s.filter = filter->choice(render::kPixelFilterNames);
  if (radius) s.filter_radius_px = static_cast<float>(radius->number(Range::closed(0.5, 4)));
  if (clamp) {
    if (clamp->is_null() || (clamp->is_bool() && !clamp->boolean()))
      s.clamp = 0;
    else if (clamp->is_bool())
      clamp->fail("expected false, null or a positive radiance limit");
    else
      s.clamp = static_cast<float>(clamp->number(Range::closed(0, 1e12)));
  }
  if (transparent) s.transparent = transparent->boolean();
  if (lights) s.sample_all_lights = lights->choice(render::kLightSamplingNames);
  if (material)
    s.material_override =
        material->is_null() ? render::MaterialOverride::kNone : material->choice(render::kMaterialOverrideNames);
  if (adaptive) {
    // "adaptive": false | null | {"threshold": 0.004, "min_spp": 32}
    if (adaptive->is_null() || (adaptive->is_bool() && !adaptive->boolean())) {
      s.adaptive_threshold = 0;
    } else {
      if (!adaptive->is_object()) adaptive->fail("expected false, null or {\"threshold\": T, \"min_spp\": N}");
      Object a(*adaptive);
      const Value t = a.at("threshold", "the display-value noise threshold, e.g. 0.004");
      const auto min = a.find("min_spp");
      a.finish();
      s.adaptive_threshold = static_cast<float>(t.number(Range::closed(0, 1)));
      if (min) s.adaptive_min_spp = static_cast<int>(min->integer(2, 1 << 20));
    }
  }
  if (backdrop) rig.studio_backdrop = backdrop->boolean();
}

}  // namespace

void parse_render_sections(json::Object& scene, render::RenderParts& parts) {
  if (const auto v = scene.find("camera")) parse_camera(*v, parts.camera);
  if (const auto v = scene.find("render")) parse_render(*v, parts.settings, parts.lights);
  if (const auto v = scene.find("environment")) {
    Object e(*v);
    parts.environment = parse_environment(e);
    parts.environment_given = true;
  }
  if (const auto l = scene.find("lights")) {
    if (l->is_string()) {
      if (l->string() != "studio") l->fail("expected an array of lights or \"studio\" (the default rig)");
      parts.lights.use_studio_rig = true;
    } else if (l->is_array()) {
      parts.lights.use_studio_rig = false;
      bool dome_seen = false;
      const json::Array list(*l);
      for (size_t i = 0; i < list.size(); ++i) parse_light(list[i], parts, dome_seen);
    } else {
      l->fail("expected an array of lights or \"studio\", got " + Value::describe(l->raw()));
    }
  }
}

render::RenderParts parse_render_parts(const nlohmann::json& scene, const std::string& scene_path) {
  const Value root = json::root(scene, scene_path);
  if (!root.is_object()) root.fail("expected the scene to be a JSON object");
  Object o(root);
  render::RenderParts parts;
  parse_render_sections(o, parts);
  return parts;
}

}  // namespace gt::pipeline
