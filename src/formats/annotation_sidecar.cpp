// Annotation rows and the merged COCO JSON / keypoint CSV / part table (formats/annotation_sidecar.h).
#include "formats/annotation_sidecar.h"

#include "common/input_error.h"
#include "formats/atomic_file.h"
#include "formats/folder_lock.h"
#include "formats/row_files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gt::formats {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// Stored precision: 1e-4 px and 1e-7 m (0.1 micrometre) keep the files short and far below the 0.01 px
// the reprojection test allows; rounding once, when the row is written, makes the merged files a pure
// function of the rows.
double px(double v) { return std::round(v * 1e4) / 1e4; }
double metres(double v) { return std::round(v * 1e7) / 1e7; }
double unit(double v) { return std::round(v * 1e9) / 1e9; }
Json vec3(const Imath::V3d& p) { return Json::array({metres(p.x), metres(p.y), metres(p.z)}); }
// Boxes are rounded outward, so a stored box still holds every stored point it held.
Json box(const std::optional<BoxPx>& b) {
  if (!b) return nullptr;
  // (The 1e-7 keeps the rounding idempotent: a value already on the 1e-4 grid stays where it is.)
  const auto down = [](double v) { return std::floor(v * 1e4 + 1e-7) / 1e4; };
  const auto up = [](double v) { return std::ceil(v * 1e4 - 1e-7) / 1e4; };
  const double x0 = down(b->x), y0 = down(b->y), x1 = up(b->x + b->w), y1 = up(b->y + b->h);
  return Json::array({x0, y0, px(x1 - x0), px(y1 - y0)});
}

constexpr std::array<const char*, kLandmarkCount> kLandmarkNames = {
    "wrist",     "thumb_cmc", "thumb_mcp",  "thumb_ip",   "thumb_tip",  "index_mcp",  "index_pip",
    "index_dip", "index_tip", "middle_mcp", "middle_pip", "middle_dip", "middle_tip", "ring_mcp",
    "ring_pip",  "ring_dip",  "ring_tip",   "pinky_mcp",  "pinky_pip",  "pinky_dip",  "pinky_tip"};

int coco_v(KeypointVisibility v) {
  switch (v) {
    case KeypointVisibility::kVisible:
      return 2;
    case KeypointVisibility::kOccluded:
      return 1;
    case KeypointVisibility::kOutside:
      return 0;
  }
  return 0;
}

KeypointVisibility visibility_from(const std::string& s, const std::string& file) {
  if (s == "visible") return KeypointVisibility::kVisible;
  if (s == "occluded") return KeypointVisibility::kOccluded;
  if (s == "outside") return KeypointVisibility::kOutside;
  throw InputError(file, "/visibility", "expected visible, occluded or outside");
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

Json camera_json(const AnnotationRow& r) {
  Json cam;
  cam["fx"] = px(r.fx);
  cam["fy"] = px(r.fy);
  cam["cx"] = px(r.cx);
  cam["cy"] = px(r.cy);
  Json rt = Json::array();
  for (const auto& row : r.world_to_camera)
    rt.push_back(Json::array({unit(row[0]), unit(row[1]), unit(row[2]), metres(row[3])}));
  cam["world_to_camera"] = rt;
  return cam;
}

Json gesture_json(const AnnotationRow& r) {
  return {{"from", r.from},
          {"to", r.to},
          {"progress", unit(r.progress)},
          {"state", r.held ? "held" : "moving"},
          {"decoded_label", r.decoded_label}};
}

// The per-point arrays of a row, for the 25 WebXR joints (the row file, COCO's "webxr") or the 21
// landmarks in MediaPipe order (COCO's own fields): 2-D keypoints, visibility words, camera and world
// points, and COCO's flat [x, y, v] list with its count of v > 0.
struct PointArrays {
  Json uv = Json::array(), visibility = Json::array(), camera = Json::array(), world = Json::array();
  Json coco = Json::array();
  int labelled = 0;
};
PointArrays point_arrays(const AnnotationRow& r, bool landmarks) {
  PointArrays a;
  const int n = landmarks ? kLandmarkCount : kJointCount;
  for (int i = 0; i < n; ++i) {
    const Keypoint& k = r.joints[landmarks ? landmark_joint(i) : i];
    if (landmarks) {
      const int v = coco_v(k.visibility);
      a.coco.push_back(v ? px(k.u) : 0.0);
      a.coco.push_back(v ? px(k.v) : 0.0);
      a.coco.push_back(v);
      a.labelled += v > 0;
    } else {
      a.uv.push_back(Json::array({px(k.u), px(k.v)}));
    }
    a.visibility.push_back(visibility_name(k.visibility));
    a.camera.push_back(vec3(k.camera));
    a.world.push_back(vec3(k.world));
  }
  return a;
}

Json row_to_json(const AnnotationRow& r) {
  Json j;
  j["frame"] = r.frame;
  j["file"] = r.file;
  j["width"] = r.width;
  j["height"] = r.height;
  j["camera"] = camera_json(r);
  PointArrays p = point_arrays(r, false);
  j["keypoints_2d"] = std::move(p.uv);
  j["visibility"] = std::move(p.visibility);
  j["keypoints_3d_camera"] = std::move(p.camera);
  j["keypoints_3d_world"] = std::move(p.world);
  j["bbox_mask"] = box(r.mask_box);
  j["mask_pixels"] = r.mask_pixels;
  j["bbox_keypoints"] = box(r.keypoint_box);
  j["handedness"] = r.handedness;
  j["gesture"] = gesture_json(r);
  return j;
}

// The COCO bbox: the mask's box joined with the keypoints', so it holds every in-image keypoint even
// where a joint projects onto a silhouette pixel whose centre sample missed the hand.
std::optional<BoxPx> coco_box(const AnnotationRow& r) {
  if (!r.mask_box) return r.keypoint_box;
  if (!r.keypoint_box) return r.mask_box;
  const BoxPx& a = *r.mask_box;
  const BoxPx& b = *r.keypoint_box;
  const double x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const double x1 = std::max(a.x + a.w, b.x + b.w), y1 = std::max(a.y + a.h, b.y + b.h);
  return BoxPx{x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

const char* visibility_name(KeypointVisibility v) {
  switch (v) {
    case KeypointVisibility::kVisible:
      return "visible";
    case KeypointVisibility::kOccluded:
      return "occluded";
    case KeypointVisibility::kOutside:
      return "outside";
  }
  return "outside";
}

bool AnnotationRow::operator==(const AnnotationRow& o) const {
  return annotation_row_json(*this) == annotation_row_json(o);
}

const std::array<const char*, kLandmarkCount>& landmark_names() { return kLandmarkNames; }

std::string annotation_row_json(const AnnotationRow& row) { return row_to_json(row).dump(1) + "\n"; }

AnnotationRow parse_annotation_row(const std::string& text, const std::string& file) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(file, "", "annotation row is not a JSON object");
  AnnotationRow r;
  try {
    r.frame = j.at("frame").get<int>();
    r.file = j.at("file").get<std::string>();
    r.width = j.at("width").get<int>();
    r.height = j.at("height").get<int>();
    const auto& cam = j.at("camera");
    r.fx = cam.at("fx").get<double>();
    r.fy = cam.at("fy").get<double>();
    r.cx = cam.at("cx").get<double>();
    r.cy = cam.at("cy").get<double>();
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 4; ++k) r.world_to_camera[i][k] = cam.at("world_to_camera").at(i).at(k).get<double>();
    for (int i = 0; i < kJointCount; ++i) {
      Keypoint& kp = r.joints[i];
      kp.u = j.at("keypoints_2d").at(i).at(0).get<double>();
      kp.v = j.at("keypoints_2d").at(i).at(1).get<double>();
      kp.visibility = visibility_from(j.at("visibility").at(i).get<std::string>(), file);
      const auto v3 = [&](const char* key) {
        const auto& a = j.at(key).at(i);
        return Imath::V3d(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
      };
      kp.camera = v3("keypoints_3d_camera");
      kp.world = v3("keypoints_3d_world");
    }
    const auto read_box = [&](const char* key) -> std::optional<BoxPx> {
      const auto& b = j.at(key);
      if (b.is_null()) return std::nullopt;
      return BoxPx{b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>(), b.at(3).get<double>()};
    };
    r.mask_box = read_box("bbox_mask");
    r.mask_pixels = j.at("mask_pixels").get<int>();
    r.keypoint_box = read_box("bbox_keypoints");
    r.handedness = j.at("handedness").get<std::string>();
    const auto& g = j.at("gesture");
    r.from = g.at("from").get<std::string>();
    r.to = g.at("to").get<std::string>();
    r.progress = g.at("progress").get<double>();
    r.held = g.at("state").get<std::string>() == "held";
    r.decoded_label = g.at("decoded_label").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "", std::string("bad annotation row: ") + e.what());
  }
  return r;
}

std::string coco_json(const std::vector<AnnotationRow>& rows) {
  Json out;
  out["info"] = {{"description", "gesturetrace rendered hand frames (docs/training-data.md)"},
                 {"pixel_coordinates",
                  "continuous, origin at the top-left image corner, centre of the top-left pixel at (0.5, 0.5) (COCO)"},
                 {"keypoints",
                  "21 landmarks in MediaPipe order; v = 2 visible, 1 occluded by the hand itself (ray cast "
                  "from the camera), 0 outside the image (x = y = 0)"},
                 {"camera_space", "computer vision: x right, y down, z forward, metres; [u v 1]^T ~ K X_cam"},
                 {"world_space", "scene world, +Y up, metres; X_cam = R X_world + t, world_to_camera = [R | t]"},
                 {"handedness", "the subject's own hand, from the posed geometry"}};
  Json images = Json::array(), annotations = Json::array();
  for (const AnnotationRow& r : rows) {
    images.push_back({{"id", r.frame}, {"file_name", r.file}, {"width", r.width}, {"height", r.height}});
    Json a;
    a["id"] = r.frame;
    a["image_id"] = r.frame;
    a["category_id"] = 1;
    const std::optional<BoxPx> b = coco_box(r);
    a["bbox"] = b ? box(b) : Json::array({0, 0, 0, 0});
    a["area"] = r.mask_pixels;
    a["iscrowd"] = 0;
    PointArrays lm = point_arrays(r, true);
    a["keypoints"] = std::move(lm.coco);
    a["num_keypoints"] = lm.labelled;
    a["visibility"] = std::move(lm.visibility);
    a["keypoints_3d_camera"] = std::move(lm.camera);
    a["keypoints_3d_world"] = std::move(lm.world);
    a["camera"] = camera_json(r);
    a["bbox_mask"] = box(r.mask_box);
    a["bbox_keypoints"] = box(r.keypoint_box);
    a["handedness"] = r.handedness;
    a["gesture"] = gesture_json(r);
    PointArrays joints = point_arrays(r, false);
    a["webxr"] = {{"keypoints_2d", std::move(joints.uv)},
                  {"visibility", std::move(joints.visibility)},
                  {"keypoints_3d_camera", std::move(joints.camera)},
                  {"keypoints_3d_world", std::move(joints.world)}};
    annotations.push_back(std::move(a));
  }
  out["images"] = std::move(images);
  out["annotations"] = std::move(annotations);
  Json names = Json::array(), skeleton = Json::array(), webxr = Json::array();
  for (const char* n : kLandmarkNames) names.push_back(n);
  for (int i = 1; i < kLandmarkCount; ++i) {
    // Parent landmark: the wrist for each chain's first point, else the previous point of the chain.
    const int parent = (i - 1) % 4 == 0 ? 0 : i - 1;
    skeleton.push_back(Json::array({parent + 1, i + 1}));
  }
  for (const auto& n : kJointNames) webxr.push_back(std::string(n));
  out["categories"] = Json::array({{{"id", 1},
                                    {"name", "hand"},
                                    {"supercategory", "person"},
                                    {"keypoints", names},
                                    {"skeleton", skeleton},
                                    {"webxr_joints", webxr}}});
  return out.dump(1) + "\n";
}

std::string keypoint_csv(const std::vector<AnnotationRow>& rows) {
  // MediaPipe image landmarks: x, y normalised by width and height, z the depth relative to the wrist at
  // the scale of x (metres in front of the wrist's depth times fx / (z_wrist width)); smaller z is nearer.
  std::string s = "frame,file,gesture,held";
  for (int i = 0; i < kLandmarkCount; ++i) {
    const std::string n = std::to_string(i);
    s += ",x" + n + ",y" + n + ",z" + n;
  }
  s += "\n";
  for (const AnnotationRow& r : rows) {
    s += std::to_string(r.frame) + "," + csv_field(r.file) + "," + csv_field(r.held ? r.to : r.from + " -> " + r.to) +
         "," + (r.held ? "yes" : "no");
    const double zw = r.joints[kWrist].camera.z;
    for (int i = 0; i < kLandmarkCount; ++i) {
      const Keypoint& k = r.joints[landmark_joint(i)];
      const double z = zw > 0 ? (k.camera.z - zw) * r.fx / (zw * r.width) : 0.0;
      s += "," + number(k.u / r.width) + "," + number(k.v / r.height) + "," + number(z);
    }
    s += "\n";
  }
  return s;
}

std::string parts_json() {
  Json out;
  out["aov"] = "boneid.id (EXR uint32 channel)";
  out["meaning"] =
      "0 = background or prop; 1 + WebXR joint index = the bone attached to that joint (it runs from "
      "the joint to its child; the wrist's is the palm), or for a skinned hand the dominant joint of "
      "the nearest vertex";
  Json ids = Json::array();
  ids.push_back({{"id", 0}, {"joint", nullptr}, {"part", "background"}});
  for (int j = 0; j < kJointCount; ++j) {
    const std::string name(kJointNames[j]);
    std::string part = j == kWrist ? "palm" : name + " bone";
    ids.push_back({{"id", j + 1}, {"joint", name}, {"part", part}});
  }
  out["ids"] = ids;
  return out.dump(1) + "\n";
}

AnnotationSidecar::AnnotationSidecar(fs::path folder) : folder_(std::move(folder)) {}

fs::path AnnotationSidecar::row_path(int frame) const { return row_file_path(folder_ / ".annotations", frame); }

void AnnotationSidecar::record(const AnnotationRow& row) const {
  write_row_file(folder_ / ".annotations", row.frame, annotation_row_json(row));
}

std::vector<AnnotationRow> AnnotationSidecar::rows() const {
  std::vector<AnnotationRow> rows;
  for (const auto& [path, text] : read_row_files(folder_ / ".annotations"))
    rows.push_back(parse_annotation_row(text, path.string()));
  std::sort(rows.begin(), rows.end(), [](const AnnotationRow& a, const AnnotationRow& b) { return a.frame < b.frame; });
  return rows;
}

void AnnotationSidecar::rebuild() const {
  std::error_code ec;
  fs::create_directories(folder_ / ".annotations", ec);
  FolderLock lock(folder_ / ".annotations" / ".lock");
  const std::vector<AnnotationRow> all = rows();
  write_text_atomically(coco_path(), coco_json(all));
  write_text_atomically(csv_path(), keypoint_csv(all));
  write_text_atomically(parts_path(), parts_json());
}

}  // namespace gt::formats
