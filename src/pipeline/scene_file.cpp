// Loading a scene file: the whole document is read first (one root object tracks every key; the render
// sections are read by pipeline/render_sections), then each file it names is loaded exactly once.
// Errors name the scene file and JSON pointer, or the referenced file and its own field.
#include "pipeline/scene_file.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/printable.h"
#include "common/json_reader.h"
#include "common/math.h"
#include "formats/gltf_file.h"
#include "formats/gltf_scene.h"
#include "pipeline/skin_material.h"
#include "pipeline/skin_pose.h"
#include "pipeline/render_sections.h"
#include "hand/joint_names.h"

#include <array>

#include <filesystem>
#include <optional>

namespace gt::pipeline {
namespace fs = std::filesystem;

std::string resolve_relative(const std::string& file, const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (fs::path(file).parent_path() / p).lexically_normal().string();
}

namespace {

std::string path_string(const json::Value& v) { return v.nonempty_string("a non-empty path string"); }

// "joint_map": {"Bone.012": "index-finger-phalanx-proximal", ...}; values are any joint name of
// hand/joint_names.h; two entries naming one joint fail here, entries naming no node when the hand loads.
std::vector<formats::JointMapEntry> parse_joint_map(const json::Value& v) {
  if (!v.is_object()) v.fail("expected an object {\"node name\": \"WebXR joint name\", ...}");
  std::vector<formats::JointMapEntry> out;
  std::array<std::string, kJointCount> seen;
  json::Object obj(v);
  for (const auto& [key, value] : v.raw().items()) {
    const json::Value item = *obj.find(key);
    const std::string name = item.nonempty_string("a hand joint name such as \"index-finger-phalanx-proximal\"");
    const auto jn = parse_joint_name(name);
    if (!jn || jn->palm) item.fail("'" + name + "' is not a hand joint name (WebXR or OpenXR style)");
    if (!seen[jn->joint].empty())
      item.fail("joint '" + std::string(kJointNames[jn->joint]) + "' is mapped twice (also from node '" +
                seen[jn->joint] + "')");
    seen[jn->joint] = key;
    out.push_back({key, jn->joint, item.file(), item.pointer()});
  }
  return out;
}

// A path the scene names, resolved against the scene's folder and checked against the allowed roots
// (common/input_policy.h): the error names the scene, the JSON pointer and the path as written.
std::string confined_path(const json::Value& v) {
  const std::string written = path_string(v);
  const std::string p = resolve_relative(v.file(), written);
  if (const auto why = confinement_error(p)) v.fail("path " + quote(written, 120) + " " + *why);
  return p;
}

// randomize.environment.folder: its .exr and .hdr files, sorted by name (the same list on every machine).
void resolve_environment_maps(const std::string& scene_path, Randomize::EnvironmentMaps& env) {
  const char* pointer = "/randomize/environment/folder";
  const std::string dir = resolve_relative(scene_path, env.folder);
  if (const auto why = confinement_error(dir))
    throw InputError(scene_path, pointer, "path " + quote(env.folder, 120) + " " + *why);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(scene_path, pointer, "not a folder: " + quote(env.folder, 120));
  env.maps.clear();
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if ((ext == ".exr" || ext == ".hdr") && e.is_regular_file()) env.maps.push_back(e.path().string());
  }
  if (ec) throw InputError(scene_path, pointer, "cannot list " + quote(env.folder, 120) + ": " + ec.message());
  if (env.maps.empty()) throw InputError(scene_path, pointer, "no .exr or .hdr map in " + quote(env.folder, 120));
  std::sort(env.maps.begin(), env.maps.end());
}

OutputSettings parse_output(const json::Value& v) {
  OutputSettings o;
  json::Object j(v);
  const auto folder = j.find("folder"), name = j.find("name"), format = j.find("format"), bits = j.find("png_bits");
  const auto view = j.find("view"), exposure = j.find("exposure"), compression = j.find("compression");
  const auto labels = j.find("labels"), noise = j.find("noise_aovs");
  const auto denoise = j.find("denoise"), denoise_features = j.find("denoise_features");
  const auto annotations = j.find("annotations"), crop = j.find("crop");
  j.finish();
  if (crop) {  // {"size": 256, "margin": 0.2}: square training crops around the hand (docs/training-data.md)
    json::Object c(*crop);
    o.crop.size = static_cast<int>(c.at("size", "the crop's output size in pixels").integer(8, 8192));
    if (const auto m = c.find("margin")) o.crop.margin = m->number(json::Range::closed(0, 4));
    c.finish();
  }
  // Checked where it is used (pipeline/render_job.cpp): only a default, -o overrides it.
  if (folder) o.folder = resolve_relative(v.file(), path_string(*folder));
  if (name) {
    o.name = name->nonempty_string("a file name pattern such as \"frame.####\"");
    if (o.name.find('/') != std::string::npos) name->fail("a file name, not a path");
  }
  if (format) o.format = format->choice(formats::kImageFormatNames);
  if (bits) {
    if (!bits->raw().is_number_integer() || (bits->raw() != 8 && bits->raw() != 16)) bits->fail("expected 8 or 16");
    o.png_bits = static_cast<int>(bits->integer(8, 16));
  }
  if (view) o.view = view->choice(formats::kViewTransformNames);
  if (exposure) o.exposure = exposure->number();
  if (compression) o.compression = compression->choice(formats::kExrCompressionNames);
  if (labels) o.burn_labels = labels->boolean();
  if (noise) o.noise_aovs = noise->boolean();
  if (denoise) o.denoise = denoise->boolean();
  if (denoise_features) o.denoise_features = denoise_features->boolean();
  if (annotations) o.annotations = annotations->boolean();
  return o;
}

}  // namespace

Imath::M44d parse_placement(json::Object& j) {
  const auto scale = j.find("scale"), rotation = j.find("rotation_deg"), translation = j.find("translation");
  j.finish();
  Imath::M44d s, r, t;
  if (scale) {
    const double k = scale->number(json::Range::open_closed(0, std::numeric_limits<double>::max()));
    s.setScale(Imath::V3d(k, k, k));
  }
  if (rotation) r.setEulerAngles(rotation->vec3() * kDegToRad);
  if (translation) t.setTranslation(translation->vec3());
  return s * r * t;
}

std::unique_ptr<Scene> load_scene(const std::string& path) {
  auto scene = std::make_unique<Scene>();
  scene->path = path;
  const nlohmann::json doc = json::read_file(path);
  const json::Value rv = json::root(doc, path);
  if (!rv.is_object()) rv.fail("expected a scene object");
  json::Object root(rv);
  root.allow({"description"});

  // 1. The whole document: names, paths and values, no file opened yet.
  scene->hand_path = confined_path(root.at("hand", "the hand model glTF path"));
  scene->gestures_path = confined_path(root.at("gestures", "the gesture library path"));
  if (const auto d = root.find("decoding")) scene->decoding_path = confined_path(*d);
  // A data set instead of a sequence: N independent frames (pipeline/dataset.h).
  const std::optional<json::Value> dataset = root.find("dataset");
  const std::optional<json::Value> sequence =
      dataset ? root.find("sequence") : root.at("sequence", "the gesture sequence");
  if (dataset && sequence) sequence->fail("a scene has either a sequence or a dataset, not both");
  if (const auto r = root.find("randomize")) scene->randomize = parse_randomize(*r);
  if (const auto m = root.find("joint_map")) scene->joint_map = parse_joint_map(*m);
  std::optional<Imath::M44d> hand_placement;
  if (const auto hp = root.find("hand_placement")) {
    if (!hp->is_object()) hp->fail("expected {\"translation\": [x,y,z], \"rotation_deg\": [x,y,z], \"scale\": s}");
    json::Object o(*hp);
    hand_placement = parse_placement(o);
  }
  if (const auto k = root.find("skinning")) scene->skinning = k->choice(render::kSkinningMethodNames);
  if (const auto k = root.find("hand_parts")) scene->hand_parts = k->choice(kHandPartsNames);
  std::optional<SkinMaterial>& skin_material = scene->skin_material;
  if (const auto k = root.find("skin")) skin_material = parse_skin_material(*k);
  if (const auto pv = root.find("props")) {
    if (!pv->is_array()) pv->fail("expected an array of {\"gltf\": path, ...}");
    const json::Array props(*pv);
    for (size_t i = 0; i < props.size(); ++i) {
      const json::Value item = props[i];
      if (!item.is_object()) item.fail("expected {\"gltf\": path, \"translation\": [...]}");
      json::Object o(item);
      const json::Value gltf = o.at("gltf", "a path string");
      Prop prop;
      prop.path = confined_path(gltf);
      prop.transform = parse_placement(o);
      if (!fs::exists(prop.path)) gltf.fail("file not found: " + prop.path);
      scene->props.push_back(std::move(prop));
    }
  }
  if (const auto o = root.find("output")) scene->output = parse_output(*o);
  parse_render_sections(root, scene->render);
  root.finish();
  if (scene->randomize && scene->randomize->camera && !scene->render.camera.gltf_camera.empty())
    throw InputError(path, "/randomize/camera", "the randomised camera is the scene camera: remove camera.gltf_camera");
  if (scene->output.crop.size > 0 && !scene->render.camera.gltf_camera.empty())
    throw InputError(path, "/output/crop", "a crop moves the scene camera's film: remove camera.gltf_camera");
  if (scene->randomize && scene->randomize->lights && !scene->render.lights.use_studio_rig)
    throw InputError(path, "/randomize/lights", "randomised lights vary the studio rig: remove the scene's \"lights\"");
  if (scene->randomize && scene->randomize->environment) resolve_environment_maps(path, *scene->randomize->environment);

  // 2. The files it names, each read once.
  formats::GltfBudget budget;  // textures and triangles of all the scene's models together
  scene->hand_model = formats::load_gltf_model(scene->hand_path, &budget);
  if (hand_placement) {  // one new root node carries the placement: skeleton, meshes and export all see it
    tinygltf::Model& m = scene->hand_model;
    tinygltf::Node n;
    n.name = "gesturetrace-hand-placement";
    n.matrix.assign(&(*hand_placement)[0][0], &(*hand_placement)[0][0] + 16);
    const int s = m.scenes.empty() ? -1 : (m.defaultScene < 0 ? 0 : m.defaultScene);
    if (s >= 0 && s < static_cast<int>(m.scenes.size())) {
      n.children = m.scenes[s].nodes;
      m.nodes.push_back(n);
      m.scenes[s].nodes = {static_cast<int>(m.nodes.size()) - 1};
    }
  }
  scene->hand = formats::skeleton_from_gltf(scene->hand_model, scene->hand_path, scene->joint_map);
  // Geometry too, so a bad mesh or skin fails here, before any output exists.
  scene->hand_geometry =
      formats::load_gltf_geometry(scene->hand_model, scene->hand_path, Imath::M44d(), &scene->hand.node_joint);
  if (scene->hand_parts == HandParts::Skin && scene->hand_geometry.skinned.empty())
    throw InputError(path, "/hand_parts", "\"skin\", but " + scene->hand_path + " has no skinned mesh");
  bind_skins(scene->hand_model, scene->hand_path, scene->hand, scene->hand_geometry);  // skins follow hand joints
  if (skin_material) {
    if (scene->hand_geometry.skinned.empty())
      throw InputError(path, "/skin", "a skin material, but " + scene->hand_path + " has no skinned mesh");
    apply_skin_material(*skin_material, scene->hand_geometry);
  }
  scene->library = motion::load_gesture_library(scene->gestures_path);
  if (dataset) {
    scene->dataset = parse_dataset(*dataset, scene->library);
    // The frame range of the rest of the pipeline: one step held for N frames (poses come from the data set).
    scene->sequence = motion::Sequence(&scene->library, {{0, 1, scene->dataset->frames - 1, motion::Timing::Linear}});
  } else {
    scene->sequence = motion::parse_sequence(*sequence, scene->library);
  }
  check_limit(path, "/sequence", "frames", scene->sequence.frame_count(),
              "a sequence of " + std::to_string(scene->sequence.frame_count()) + " frames");
  if (!scene->decoding_path.empty()) scene->decoding = decode::load_decoding_library(scene->decoding_path);
  for (Prop& p : scene->props) p.model = formats::load_gltf_model(p.path, &budget);
  return scene;
}

}  // namespace gt::pipeline
