// Tests of the glTF scene loader (formats/gltf_scene.h): small models are built in memory with tinygltf,
// written as .glb/.gltf to a temporary folder, loaded back and checked field by field; malformed files
// (bad JSON, wrong magic, truncation, missing buffer, out-of-range accessors, NaN transforms) must end in
// an InputError naming the file and the JSON pointer. Also checks models/hand-bones.glb if present.
#include "formats/gltf_scene.h"

#include "common/input_error.h"
#include "hand/joints.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>

namespace gt::formats {
namespace {

namespace fs = std::filesystem;
using Imath::M44d;
using Imath::V3d;
using Imath::V3f;

class TempDir {
 public:
  TempDir() {
    path_ =
        fs::temp_directory_path() / ("gt_gltf_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
  static inline int counter_ = 0;
};

// Builds a tinygltf model with one buffer.
struct ModelBuilder {
  tinygltf::Model model;
  std::vector<unsigned char> bytes;

  ModelBuilder() {
    model.asset.version = "2.0";
    model.scenes.emplace_back();
    model.defaultScene = 0;
  }
  int view(const void* data, size_t size, size_t stride = 0) {
    while (bytes.size() % 4) bytes.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = bytes.size();
    v.byteLength = size;
    v.byteStride = stride;
    const auto* p = static_cast<const unsigned char*>(data);
    bytes.insert(bytes.end(), p, p + size);
    model.bufferViews.push_back(v);
    return static_cast<int>(model.bufferViews.size()) - 1;
  }
  int accessor(int view, int component_type, int type, size_t count, size_t offset = 0, bool normalized = false) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    a.byteOffset = offset;
    a.normalized = normalized;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size()) - 1;
  }
  int floats(const std::vector<float>& v, int type) {
    const int n = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(type));
    return accessor(view(v.data(), v.size() * 4), TINYGLTF_COMPONENT_TYPE_FLOAT, type, v.size() / n);
  }
  template <typename T>
  int indices(const std::vector<T>& v) {
    const int ct = sizeof(T) == 1 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE
                                  : (sizeof(T) == 2 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                                                    : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    return accessor(view(v.data(), v.size() * sizeof(T)), ct, TINYGLTF_TYPE_SCALAR, v.size());
  }
  int mesh(tinygltf::Primitive p, const std::string& name) {
    tinygltf::Mesh m;
    m.name = name;
    m.primitives.push_back(std::move(p));
    model.meshes.push_back(m);
    return static_cast<int>(model.meshes.size()) - 1;
  }
  int node(const std::string& name, int parent = -1) {
    tinygltf::Node n;
    n.name = name;
    model.nodes.push_back(n);
    const int i = static_cast<int>(model.nodes.size()) - 1;
    if (parent < 0)
      model.scenes[0].nodes.push_back(i);
    else
      model.nodes[parent].children.push_back(i);
    return i;
  }
  void finish() {
    model.buffers.clear();
    if (bytes.empty()) return;  // tinygltf cannot round-trip an empty buffer
    tinygltf::Buffer b;
    b.data = bytes;
    model.buffers.push_back(b);
  }
  std::string save(const std::string& file, bool binary, bool embed_buffers = true) {
    finish();
    tinygltf::TinyGLTF w;
    EXPECT_TRUE(w.WriteGltfSceneToFile(&model, file, true, embed_buffers, true, binary)) << file;
    return file;
  }
};

// A triangle in the XY plane, counter-clockwise seen from +Z.
tinygltf::Primitive triangle(ModelBuilder& b, bool with_normals, int material = -1) {
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.attributes["POSITION"] = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, TINYGLTF_TYPE_VEC3);
  if (with_normals) p.attributes["NORMAL"] = b.floats({0, 0, 2, 0, 0, 1, 0, 0, 1}, TINYGLTF_TYPE_VEC3);
  p.indices = b.indices(std::vector<uint16_t>{0, 1, 2});
  p.material = material;
  return p;
}

void expect_matrix_near(const M44d& a, const M44d& b, double tol = 1e-9) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[r][c], b[r][c], tol) << "element " << r << "," << c;
}

template <typename F>
void expect_input_error(F&& f, const std::string& file, const std::string& where_contains) {
  try {
    f();
    ADD_FAILURE() << "expected InputError at " << where_contains;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_NE(std::string(e.where()).find(where_contains), std::string::npos)
        << "where = '" << e.where() << "' in " << e.what();
  }
}

TEST(GltfScene, TriangleGlbComputesNormalsAndIsStatic) {
  TempDir dir;
  ModelBuilder b;
  b.mesh(triangle(b, false), "tri");
  const int n = b.node("prop");
  b.model.nodes[n].mesh = 0;
  b.model.nodes[n].translation = {1, 2, 3};
  const std::string file = b.save(dir.file("tri.glb"), true);

  const tinygltf::Model model = load_gltf_model(file);
  M44d extra;
  extra.setTranslation(V3d(10, 0, 0));
  const render::SceneGeometry g = load_gltf_geometry(model, file, extra);
  ASSERT_EQ(g.meshes.size(), 1u);
  const render::Mesh& m = g.meshes[0];
  EXPECT_EQ(m.name, "tri");
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.positions[1], V3f(1, 0, 0));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
  ASSERT_EQ(m.normals.size(), 3u);
  for (const V3f& nn : m.normals) EXPECT_NEAR((nn - V3f(0, 0, 1)).length(), 0.0f, 1e-6f);
  EXPECT_TRUE(m.uvs.empty());
  EXPECT_TRUE(m.tangents.empty());
  EXPECT_EQ(m.material, -1);
  ASSERT_EQ(g.instances.size(), 1u);
  EXPECT_EQ(g.instances[0].joint, -1);
  EXPECT_EQ(g.instances[0].node_name, "prop");
  M44d expected;
  expected.setTranslation(V3d(11, 2, 3));
  expect_matrix_near(g.instances[0].offset, expected);
  EXPECT_TRUE(g.lights.empty());
  EXPECT_TRUE(g.cameras.empty());
}

TEST(GltfScene, IndexTypesStridesStripsAndSkippedLines) {
  TempDir dir;
  ModelBuilder b;
  // Interleaved POSITION + NORMAL at stride 24.
  const std::vector<float> inter = {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1};
  const int v = b.view(inter.data(), inter.size() * 4, 24);
  const int pos = b.accessor(v, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 4, 0);
  const int nrm = b.accessor(v, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 4, 12);
  tinygltf::Primitive p8, p32, strip, lines, flat;
  for (tinygltf::Primitive* p : {&p8, &p32, &strip, &lines, &flat}) {
    p->attributes["POSITION"] = pos;
    p->attributes["NORMAL"] = nrm;
  }
  p8.mode = TINYGLTF_MODE_TRIANGLES;
  p8.indices = b.indices(std::vector<uint8_t>{0, 1, 3, 0, 3, 2});
  p32.mode = TINYGLTF_MODE_TRIANGLES;
  p32.indices = b.indices(std::vector<uint32_t>{2, 1, 0});
  strip.mode = TINYGLTF_MODE_TRIANGLE_STRIP;
  strip.indices = b.indices(std::vector<uint16_t>{0, 1, 2, 3});
  lines.mode = TINYGLTF_MODE_LINE;
  lines.indices = b.indices(std::vector<uint16_t>{0, 1});
  flat.mode = TINYGLTF_MODE_TRIANGLE_FAN;  // non-indexed fan 0-1-2, 0-2-3
  tinygltf::Mesh mesh;
  mesh.name = "quad";
  mesh.primitives = {p8, p32, strip, lines, flat};
  b.model.meshes.push_back(mesh);
  b.model.nodes.emplace_back();
  b.model.nodes[0].mesh = 0;
  b.model.scenes[0].nodes = {0};
  const std::string file = b.save(dir.file("quad.gltf"), false);
  const render::SceneGeometry g = load_gltf_geometry(load_gltf_model(file), file);
  ASSERT_EQ(g.meshes.size(), 4u);  // the LINES primitive is skipped with a warning
  EXPECT_EQ(g.meshes[0].name, "quad#0");
  EXPECT_EQ(g.meshes[0].indices, (std::vector<uint32_t>{0, 1, 3, 0, 3, 2}));
  EXPECT_EQ(g.meshes[0].positions[3], V3f(1, 1, 0));
  EXPECT_EQ(g.meshes[0].normals[3], V3f(0, 0, 1));
  EXPECT_EQ(g.meshes[1].indices, (std::vector<uint32_t>{2, 1, 0}));
  EXPECT_EQ(g.meshes[2].indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3}));  // strip keeps winding
  EXPECT_EQ(g.meshes[3].name, "quad#4");
  EXPECT_EQ(g.meshes[3].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(g.instances.size(), 4u);
}

TEST(GltfScene, MeshesAttachToNearestJointAncestor) {
  TempDir dir;
  ModelBuilder b;
  const int mesh = b.mesh(triangle(b, true), "bone");
  const int root = b.node("hand-root");
  b.model.nodes[root].translation = {0, 1, 0};
  const int wrist = b.node("wrist", root);
  b.model.nodes[wrist].mesh = mesh;  // self: offset identity
  const int joint = b.node("index-finger-phalanx-proximal", wrist);
  b.model.nodes[joint].rotation = {0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)};
  b.model.nodes[joint].translation = {0, 0, -0.05};
  const int holder = b.node("bone-holder", joint);
  b.model.nodes[holder].translation = {0, 0, -0.01};
  const int cube = b.node("bone-mesh", holder);
  b.model.nodes[cube].mesh = mesh;
  b.model.nodes[cube].scale = {2, 2, 2};
  const int loose = b.node("loose", root);
  b.model.nodes[loose].mesh = mesh;
  const std::string file = b.save(dir.file("hand.glb"), true);
  const render::SceneGeometry g = load_gltf_geometry(load_gltf_model(file), file);
  ASSERT_EQ(g.instances.size(), 3u);
  // Depth-first in child order: wrist, bone-mesh, loose.
  EXPECT_EQ(g.instances[0].node_name, "wrist");
  EXPECT_EQ(g.instances[0].joint, *joint_index("wrist"));
  expect_matrix_near(g.instances[0].offset, M44d());
  EXPECT_EQ(g.instances[1].node_name, "bone-mesh");
  EXPECT_EQ(g.instances[1].joint, *joint_index("index-finger-phalanx-proximal"));
  M44d expected;  // scale 2 then translate (0, 0, -0.01) into the joint frame
  expected.setScale(V3d(2, 2, 2));
  expected[3][2] = -0.01;
  expect_matrix_near(g.instances[1].offset, expected);
  EXPECT_EQ(g.instances[2].joint, -1);
  M44d up;
  up.setTranslation(V3d(0, 1, 0));
  expect_matrix_near(g.instances[2].offset, up);
  // The first normal (0, 0, 2) is normalised.
  EXPECT_NEAR((g.meshes[0].normals[0] - V3f(0, 0, 1)).length(), 0.0f, 1e-6f);
}

TEST(GltfScene, TrsAndMatrixAgreeAndQuaternionRotatesCounterClockwise) {
  ModelBuilder b;
  const int n = b.node("trs");
  b.model.nodes[n].rotation = {0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)};  // +90 deg about +Z
  b.model.nodes[n].translation = {1, 2, 3};
  b.model.nodes[n].scale = {2, 1, 1};
  const M44d m = gltf_node_local_transform(b.model, n, "mem");
  V3d p;
  m.multVecMatrix(V3d(1, 0, 0), p);  // scale -> (2,0,0), rotate -> (0,2,0), translate -> (1,4,3)
  EXPECT_NEAR((p - V3d(1, 4, 3)).length(), 0.0, 1e-12);
  // The same transform as a glTF column-major matrix.
  const int k = b.node("matrix");
  b.model.nodes[k].matrix = {0, 2, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1};
  expect_matrix_near(gltf_node_local_transform(b.model, k, "mem"), m, 1e-12);
}

TEST(GltfScene, LightsAndCamera) {
  TempDir dir;
  ModelBuilder b;
  tinygltf::Light point, spot, sun;
  point.type = "point";
  point.name = "bulb";
  point.intensity = 50;
  point.color = {1, 0.5, 0.25};
  point.range = 4;
  spot.type = "spot";
  spot.intensity = 200;
  spot.spot.innerConeAngle = 0.2;
  spot.spot.outerConeAngle = 0.5;
  sun.type = "directional";
  sun.intensity = 3;
  b.model.lights = {point, spot, sun};
  for (int i = 0; i < 3; ++i) {
    const int n = b.node("light" + std::to_string(i));
    tinygltf::Value::Object o;
    o["light"] = tinygltf::Value(i);
    b.model.nodes[n].extensions["KHR_lights_punctual"] = tinygltf::Value(o);
    b.model.nodes[n].translation = {double(i), 1, 0};
    if (i == 2) b.model.nodes[n].rotation = {-std::sin(M_PI / 4), 0, 0, std::cos(M_PI / 4)};  // -Z -> -Y
  }
  tinygltf::Camera cam;
  cam.type = "perspective";
  cam.name = "shot";
  cam.perspective.yfov = 0.7;
  cam.perspective.aspectRatio = 1.5;
  cam.perspective.znear = 0.05;
  b.model.cameras.push_back(cam);
  const int c = b.node("camera");
  b.model.nodes[c].camera = 0;
  b.model.nodes[c].translation = {0, 0.1, 0.5};
  const std::string file = b.save(dir.file("lights.gltf"), false);
  M44d extra;
  extra.setTranslation(V3d(0, 0, -1));
  const render::SceneGeometry g = load_gltf_geometry(load_gltf_model(file), file, extra);
  ASSERT_EQ(g.lights.size(), 3u);
  const render::PunctualLight& l0 = g.lights[0];
  EXPECT_EQ(l0.type, render::PunctualLight::Type::Point);
  EXPECT_EQ(l0.name, "bulb");
  EXPECT_FLOAT_EQ(l0.intensity, 50.0f);
  EXPECT_EQ(l0.color, V3f(1, 0.5f, 0.25f));
  EXPECT_FLOAT_EQ(l0.range, 4.0f);
  EXPECT_NEAR((l0.position - V3f(0, 1, -1)).length(), 0.0f, 1e-6f);
  const render::PunctualLight& l1 = g.lights[1];
  EXPECT_EQ(l1.type, render::PunctualLight::Type::Spot);
  EXPECT_FLOAT_EQ(l1.inner_cone_rad, 0.2f);
  EXPECT_FLOAT_EQ(l1.outer_cone_rad, 0.5f);
  EXPECT_NEAR((l1.direction - V3f(0, 0, -1)).length(), 0.0f, 1e-6f);
  EXPECT_EQ(l1.color, V3f(1, 1, 1));
  const render::PunctualLight& l2 = g.lights[2];
  EXPECT_EQ(l2.type, render::PunctualLight::Type::Directional);
  EXPECT_FLOAT_EQ(l2.intensity, 3.0f);
  EXPECT_NEAR((l2.direction - V3f(0, -1, 0)).length(), 0.0f, 1e-6f);
  ASSERT_EQ(g.cameras.size(), 1u);
  EXPECT_EQ(g.cameras[0].name, "shot");
  EXPECT_FLOAT_EQ(g.cameras[0].yfov_rad, 0.7f);
  EXPECT_FLOAT_EQ(g.cameras[0].aspect, 1.5f);
  EXPECT_FLOAT_EQ(g.cameras[0].znear, 0.05f);
  M44d cw;
  cw.setTranslation(V3d(0, 0.1, -0.5));
  expect_matrix_near(g.cameras[0].world, cw);
}

// A 2x2 RGBA8 image: texel values chosen to check sRGB vs linear decoding.
tinygltf::Image test_image(const std::string& name) {
  tinygltf::Image img;
  img.name = name;
  img.width = 2;
  img.height = 2;
  img.component = 4;
  img.bits = 8;
  img.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  img.mimeType = "image/png";
  img.image = {128, 0, 255, 255, 0, 64, 0, 255, 255, 255, 255, 255, 10, 20, 30, 255};
  return img;
}

TEST(GltfScene, TexturedQuadMaterialsAndTextures) {
  TempDir dir;
  ModelBuilder b;
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.attributes["POSITION"] = b.floats({0, 1, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0}, TINYGLTF_TYPE_VEC3);
  p.attributes["TEXCOORD_0"] = b.floats({0, 0, 1, 0, 0, 1, 1, 1}, TINYGLTF_TYPE_VEC2);
  p.indices = b.indices(std::vector<uint32_t>{2, 1, 0, 2, 3, 1});
  p.material = 0;
  b.mesh(p, "quad");
  b.model.nodes.emplace_back();
  b.model.nodes[0].mesh = 0;
  b.model.scenes[0].nodes = {0};
  b.model.images.push_back(test_image("albedo"));
  tinygltf::Texture tex;
  tex.source = 0;
  b.model.textures.push_back(tex);
  tinygltf::Material mat;
  mat.name = "painted";
  mat.pbrMetallicRoughness.baseColorFactor = {1, 0.5, 1, 1};
  mat.pbrMetallicRoughness.baseColorTexture.index = 0;
  mat.pbrMetallicRoughness.metallicRoughnessTexture.index = 0;  // same image, linear
  mat.pbrMetallicRoughness.metallicFactor = 0.25;
  mat.pbrMetallicRoughness.roughnessFactor = 0.75;
  mat.normalTexture.index = 0;
  mat.normalTexture.scale = 0.5;
  mat.emissiveFactor = {1, 1, 0};
  mat.emissiveTexture.index = 0;
  tinygltf::Value::Object es;
  es["emissiveStrength"] = tinygltf::Value(6.0);
  mat.extensions["KHR_materials_emissive_strength"] = tinygltf::Value(es);
  mat.doubleSided = true;
  b.model.materials.push_back(mat);
  b.model.extensionsUsed.push_back("KHR_materials_emissive_strength");

  for (const bool binary : {true, false}) {
    const std::string file = b.save(dir.file(binary ? "quad.glb" : "quad.gltf"), binary);
    const render::SceneGeometry g = load_gltf_geometry(load_gltf_model(file), file);
    ASSERT_EQ(g.materials.size(), 1u);
    const render::Material& m = g.materials[0];
    EXPECT_EQ(m.name, "painted");
    EXPECT_EQ(m.base_color_factor, Imath::V4f(1, 0.5f, 1, 1));
    EXPECT_FLOAT_EQ(m.metallic_factor, 0.25f);
    EXPECT_FLOAT_EQ(m.roughness_factor, 0.75f);
    EXPECT_FLOAT_EQ(m.normal_scale, 0.5f);
    EXPECT_EQ(m.emissive_factor, V3f(1, 1, 0));
    EXPECT_FLOAT_EQ(m.emissive_strength, 6.0f);
    EXPECT_TRUE(m.double_sided);
    // One sRGB-decoded texture (base colour, emissive) and one linear (metallic-roughness, normal).
    ASSERT_EQ(g.textures.size(), 2u);
    EXPECT_EQ(m.base_color_texture, m.emissive_texture);
    EXPECT_EQ(m.metallic_roughness_texture, m.normal_texture);
    EXPECT_NE(m.base_color_texture, m.normal_texture);
    const render::Texture& srgb = g.textures[m.base_color_texture];
    const render::Texture& lin = g.textures[m.normal_texture];
    ASSERT_EQ(srgb.width, 2);
    ASSERT_EQ(srgb.channels, 4);
    EXPECT_NEAR(srgb.texels[0], 0.2158605f, 1e-5f);  // 128 decoded
    EXPECT_NEAR(lin.texels[0], 128.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(srgb.texels[3], 1.0f, 1e-6f);
    EXPECT_NEAR(srgb.texels[12], render::srgb_to_linear(10.0f / 255.0f), 1e-6f);  // bottom-right, row 1
    // Sampling through the texture at the bottom-right texel centre.
    EXPECT_NEAR(lin.sample(Imath::V2f(0.75f, 0.75f)).z, 30.0f / 255.0f, 1e-6f);
    // Normal-mapped without TANGENT: tangents generated along +u (= +X here), w = +1 (v runs down = -Y).
    const render::Mesh& q = g.meshes[0];
    ASSERT_EQ(q.uvs.size(), 4u);
    EXPECT_EQ(q.uvs[3], Imath::V2f(1, 1));
    ASSERT_EQ(q.tangents.size(), 4u);
    for (const Imath::V4f& t : q.tangents) {
      EXPECT_NEAR(t.x, 1.0f, 1e-6f);
      EXPECT_NEAR(std::fabs(t.y) + std::fabs(t.z), 0.0f, 1e-6f);
      EXPECT_EQ(t.w, 1.0f);
    }
  }
}

TEST(GltfScene, ExternalImageFileRelativeToTheGltf) {
  TempDir dir;
  ModelBuilder b;
  b.mesh(triangle(b, true, 0), "tri");
  b.node("n");
  b.model.nodes[0].mesh = 0;
  tinygltf::Image img = test_image("ext");
  img.uri = "ext.png";
  b.model.images.push_back(img);
  tinygltf::Texture tex;
  tex.source = 0;
  b.model.textures.push_back(tex);
  tinygltf::Material mat;
  mat.pbrMetallicRoughness.baseColorTexture.index = 0;
  b.model.materials.push_back(mat);
  b.finish();
  tinygltf::TinyGLTF w;
  ASSERT_TRUE(w.WriteGltfSceneToFile(&b.model, dir.file("ext.gltf"), false, true, true, false));
  {  // tinygltf writes only the reference; the PNG itself is written with OIIO.
    auto out = OIIO::ImageOutput::create(dir.file("ext.png"));
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(dir.file("ext.png"), OIIO::ImageSpec(2, 2, 4, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, img.image.data()));
    ASSERT_TRUE(out->close());
  }
  const std::string file = dir.file("ext.gltf");
  const render::SceneGeometry g = load_gltf_geometry(load_gltf_model(file), file);
  ASSERT_EQ(g.textures.size(), 1u);
  EXPECT_NEAR(g.textures[0].texels[1], 0.0f, 1e-6f);
  EXPECT_NEAR(g.textures[0].texels[5], render::srgb_to_linear(64.0f / 255.0f), 1e-6f);
  // Removing the image file must fail loudly.
  fs::remove(dir.file("ext.png"));
  EXPECT_THROW(load_gltf_geometry(load_gltf_model(file), file), InputError);
}

TEST(GltfScene, GlbImageInABufferView) {
  TempDir dir;
  // PNG bytes (written by OIIO) stored in the GLB's binary chunk through a buffer view.
  const tinygltf::Image pixels = test_image("bv");
  const std::string png = dir.file("bv.png");
  {
    auto out = OIIO::ImageOutput::create(png);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(png, OIIO::ImageSpec(2, 2, 4, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.image.data()));
    ASSERT_TRUE(out->close());
  }
  std::ifstream in(png, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 8u);
  ModelBuilder b;
  b.mesh(triangle(b, true, 0), "tri");
  b.node("n");
  b.model.nodes[0].mesh = 0;
  tinygltf::Image img;
  img.name = "bv";
  img.mimeType = "image/png";
  img.bufferView = b.view(bytes.data(), bytes.size());
  b.model.images.push_back(img);
  tinygltf::Texture tex;
  tex.source = 0;
  b.model.textures.push_back(tex);
  tinygltf::Material mat;
  mat.emissiveFactor = {1, 1, 1};
  mat.emissiveTexture.index = 0;
  b.model.materials.push_back(mat);
  const std::string file = b.save(dir.file("bv.glb"), true);
  const render::SceneGeometry g = load_gltf_geometry(load_gltf_model(file), file);
  ASSERT_EQ(g.textures.size(), 1u);
  ASSERT_EQ(g.textures[0].width, 2);
  EXPECT_NEAR(g.textures[0].texels[0], render::srgb_to_linear(128.0f / 255.0f), 1e-6f);  // emissive: sRGB
  EXPECT_NEAR(g.textures[0].texels[14], render::srgb_to_linear(30.0f / 255.0f), 1e-6f);
}

// ---- malformed input -----------------------------------------------------------------------------

TEST(GltfSceneErrors, MalformedJson) {
  TempDir dir;
  const std::string file = dir.file("bad.gltf");
  std::ofstream(file) << "{ \"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {\"name\": ";
  expect_input_error([&] { load_gltf_model(file); }, file, "");
  try {
    load_gltf_model(file);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos);
  }
}

TEST(GltfSceneErrors, MissingFile) {
  expect_input_error([&] { load_gltf_model("/nonexistent/hand.glb"); }, "/nonexistent/hand.glb", "");
}

std::string good_glb(const TempDir& dir, const std::string& name) {
  ModelBuilder b;
  b.mesh(triangle(b, true), "tri");
  b.node("n");
  b.model.nodes[0].mesh = 0;
  return b.save(dir.file(name), true);
}

std::vector<char> read_all(const std::string& f) {
  std::ifstream in(f, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_all(const std::string& f, const std::vector<char>& data) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
}

TEST(GltfSceneErrors, WrongMagic) {
  TempDir dir;
  const std::string file = good_glb(dir, "magic.glb");
  std::vector<char> data = read_all(file);
  std::memcpy(data.data(), "glTX", 4);
  write_all(file, data);
  expect_input_error([&] { load_gltf_model(file); }, file, "");
}

TEST(GltfSceneErrors, TruncatedGlb) {
  TempDir dir;
  const std::string file = good_glb(dir, "cut.glb");
  std::vector<char> data = read_all(file);
  ASSERT_GT(data.size(), 40u);
  for (const size_t keep : {data.size() - 8, data.size() / 2, size_t(16)}) {
    write_all(file, std::vector<char>(data.begin(), data.begin() + static_cast<long>(keep)));
    expect_input_error([&] { load_gltf_geometry(load_gltf_model(file), file); }, file, "");
    try {
      load_gltf_model(file);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("truncated GLB"), std::string::npos) << e.what();
    }
  }
}

TEST(GltfSceneErrors, MissingExternalBuffer) {
  TempDir dir;
  ModelBuilder b;
  b.mesh(triangle(b, true), "tri");
  b.node("n");
  b.model.nodes[0].mesh = 0;
  b.finish();
  b.model.buffers[0].uri = "tri.bin";
  tinygltf::TinyGLTF w;
  ASSERT_TRUE(w.WriteGltfSceneToFile(&b.model, dir.file("tri.gltf"), true, false, true, false));
  ASSERT_TRUE(fs::exists(dir.file("tri.bin")));
  const std::string file = dir.file("tri.gltf");
  EXPECT_NO_THROW(load_gltf_geometry(load_gltf_model(file), file));
  fs::remove(dir.file("tri.bin"));
  expect_input_error([&] { load_gltf_geometry(load_gltf_model(file), file); }, file, "");
}

TEST(GltfSceneErrors, AccessorOutOfRangeIsNamed) {
  TempDir dir;
  ModelBuilder b;
  tinygltf::Primitive p = triangle(b, true);
  b.model.accessors[p.attributes["NORMAL"]].count = 4;  // 4 * 12 bytes from a 36-byte view
  b.mesh(p, "tri");
  b.node("n");
  b.model.nodes[0].mesh = 0;
  const std::string file = b.save(dir.file("oob.glb"), true);
  expect_input_error([&] { load_gltf_geometry(load_gltf_model(file), file); }, file,
                     "/accessors/" + std::to_string(p.attributes["NORMAL"]));
}

TEST(GltfSceneErrors, IndexBeyondVertexCountAndBadReferences) {
  ModelBuilder b;
  tinygltf::Primitive p = triangle(b, true);
  const uint16_t bad[3] = {0, 1, 7};
  std::memcpy(b.bytes.data() + b.model.bufferViews[b.model.accessors[p.indices].bufferView].byteOffset, bad, 6);
  b.mesh(p, "tri");
  b.node("n");
  b.model.nodes[0].mesh = 0;
  b.finish();
  expect_input_error([&] { load_gltf_geometry(b.model, "mem.glb"); }, "mem.glb",
                     "/accessors/" + std::to_string(p.indices));
  ModelBuilder c;
  tinygltf::Primitive q = triangle(c, true, 3);  // material 3 does not exist
  c.mesh(q, "tri");
  c.finish();
  expect_input_error([&] { load_gltf_geometry(c.model, "mem.glb"); }, "mem.glb", "/meshes/0/primitives/0/material");
  ModelBuilder d;
  d.mesh(triangle(d, true), "tri");
  d.model.meshes[0].primitives[0].attributes.erase("POSITION");
  d.finish();
  expect_input_error([&] { load_gltf_geometry(d.model, "mem.glb"); }, "mem.glb", "/meshes/0/primitives/0/attributes");
  ModelBuilder e;
  e.mesh(triangle(e, true), "tri");
  e.model.accessors[0].count = size_t(1) << 40;  // absurd count
  e.finish();
  expect_input_error([&] { load_gltf_geometry(e.model, "mem.glb"); }, "mem.glb", "/accessors/0/count");
  ModelBuilder f;
  f.mesh(triangle(f, true), "tri");
  f.model.bufferViews[0].byteOffset = 1000;  // beyond the buffer
  f.finish();
  expect_input_error([&] { load_gltf_geometry(f.model, "mem.glb"); }, "mem.glb", "/bufferViews/0");
}

TEST(GltfSceneErrors, NanAndSingularTransforms) {
  ModelBuilder b;
  b.node("ok");
  const int n = b.node("bad", 0);
  b.model.nodes[n].translation = {0, std::nan(""), 0};
  b.finish();
  expect_input_error([&] { load_gltf_geometry(b.model, "mem.gltf"); }, "mem.gltf", "/nodes/1/translation/1");
  b.model.nodes[n].translation.clear();
  b.model.nodes[n].matrix = std::vector<double>(16, 0.0);
  b.model.nodes[n].matrix[15] = 1.0;
  expect_input_error([&] { load_gltf_geometry(b.model, "mem.gltf"); }, "mem.gltf", "/nodes/1/matrix");
  b.model.nodes[n].matrix.clear();
  b.model.nodes[n].scale = {1, 0, 1};
  expect_input_error([&] { load_gltf_geometry(b.model, "mem.gltf"); }, "mem.gltf", "/nodes/1/scale");
  b.model.nodes[n].scale.clear();
  b.model.nodes[n].rotation = {0, 0, 0, 0};
  expect_input_error([&] { load_gltf_geometry(b.model, "mem.gltf"); }, "mem.gltf", "/nodes/1/rotation");
  b.model.nodes[n].rotation.clear();
  b.model.nodes[n].children = {0};  // cycle
  expect_input_error([&] { load_gltf_geometry(b.model, "mem.gltf"); }, "mem.gltf", "/nodes/0");
}

TEST(GltfSceneErrors, NaNVertexAndBadLight) {
  ModelBuilder b;
  tinygltf::Primitive p;
  p.attributes["POSITION"] = b.floats({0, 0, 0, 1, std::nanf(""), 0, 0, 1, 0}, TINYGLTF_TYPE_VEC3);
  b.mesh(p, "tri");
  b.finish();
  expect_input_error([&] { load_gltf_geometry(b.model, "mem.gltf"); }, "mem.gltf", "/accessors/0");
  ModelBuilder c;
  tinygltf::Light l;
  l.type = "area";
  c.model.lights.push_back(l);
  const int n = c.node("lamp");
  tinygltf::Value::Object o;
  o["light"] = tinygltf::Value(0);
  c.model.nodes[n].extensions["KHR_lights_punctual"] = tinygltf::Value(o);
  c.finish();
  expect_input_error([&] { load_gltf_geometry(c.model, "mem.gltf"); }, "mem.gltf",
                     "/extensions/KHR_lights_punctual/lights/0/type");
}

// ---- the project's hand model ----------------------------------------------------------------------

TEST(HandBonesModel, LoadsWithEveryBoneOnAJoint) {
  const std::string file = std::string(GT_SOURCE_DIR) + "/models/hand-bones.glb";
  if (!fs::exists(file)) GTEST_SKIP() << file << " not generated yet";
  const tinygltf::Model model = load_gltf_model(file);
  std::set<std::string> names;
  for (const auto& n : model.nodes) names.insert(n.name);
  for (const auto& j : kJointNames) EXPECT_TRUE(names.count(std::string(j))) << "joint node missing: " << j;
  const render::SceneGeometry g = load_gltf_geometry(model, file);
  ASSERT_FALSE(g.instances.empty());
  std::set<int> joints;
  for (const auto& inst : g.instances) {
    EXPECT_GE(inst.joint, 0) << "bone mesh node '" << inst.node_name << "' is under no joint";
    joints.insert(inst.joint);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(inst.offset[r][c]));
  }
  EXPECT_GE(joints.size(), 15u) << "bones should hang under most joints";
  for (const auto& m : g.meshes) {
    ASSERT_FALSE(m.indices.empty()) << m.name;
    ASSERT_EQ(m.normals.size(), m.positions.size()) << m.name;
    for (size_t i = 0; i < m.positions.size(); ++i) {
      const V3f& p = m.positions[i];
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << m.name;
      ASSERT_NEAR(m.normals[i].length(), 1.0f, 1e-5f) << m.name << " vertex " << i;
    }
  }
}

}  // namespace
}  // namespace gt::formats
