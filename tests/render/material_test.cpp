// Tests of texture lookup (bilinear, repeat wrap, top-left uv origin, sRGB decode) and glTF material
// evaluation (factor * texture, B/G metallic-roughness channels, normal mapping, emission, side flips).
#include "render/material.h"
#include "render/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace gt::render {
namespace {

using Imath::V2f;
using Imath::V3f;
using Imath::V4f;

// 2x2 RGBA texture: row 0 (top) red, green; row 1 blue, white.
Texture two_by_two() {
  Texture t;
  t.width = 2;
  t.height = 2;
  t.channels = 4;
  t.texels = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 0.5f};
  return t;
}

void expect_near(const V4f& a, const V4f& b, float tol = 1e-5f) {
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], tol) << "channel " << c;
}

TEST(TextureSample, TexelCentresReturnTexelsTopRowFirst) {
  const Texture t = two_by_two();
  expect_near(t.sample(V2f(0.25f, 0.25f)), V4f(1, 0, 0, 1));  // top-left texel
  expect_near(t.sample(V2f(0.75f, 0.25f)), V4f(0, 1, 0, 1));
  expect_near(t.sample(V2f(0.25f, 0.75f)), V4f(0, 0, 1, 1));
  expect_near(t.sample(V2f(0.75f, 0.75f)), V4f(1, 1, 1, 0.5f));
}

TEST(TextureSample, BilinearBetweenTexels) {
  const Texture t = two_by_two();
  expect_near(t.sample(V2f(0.5f, 0.25f)), V4f(0.5f, 0.5f, 0, 1));
  expect_near(t.sample(V2f(0.5f, 0.5f)), V4f(0.5f, 0.5f, 0.5f, 0.875f));
  // A quarter of the way from the red centre to the green centre.
  expect_near(t.sample(V2f(0.375f, 0.25f)), V4f(0.75f, 0.25f, 0, 1));
}

TEST(TextureSample, RepeatWrap) {
  const Texture t = two_by_two();
  for (const V2f& uv : {V2f(0.3f, 0.1f), V2f(0.9f, 0.6f), V2f(0.0f, 0.0f)}) {
    expect_near(t.sample(uv + V2f(1, 0)), t.sample(uv));
    expect_near(t.sample(uv + V2f(-3, 2)), t.sample(uv));
  }
  // At uv (0,0) the four nearest texel centres are the four corners: wrap blends all of them.
  expect_near(t.sample(V2f(0, 0)), V4f(0.5f, 0.5f, 0.5f, 0.875f));
  // Left edge, top-row height: halfway between red (x=0) and green wrapped from x=1.
  expect_near(t.sample(V2f(0.0f, 0.25f)), V4f(0.5f, 0.5f, 0, 1));
}

TEST(TextureSample, MissingChannelsAndBadUv) {
  Texture g;
  g.width = 1;
  g.height = 1;
  g.channels = 1;
  g.texels = {0.25f};
  expect_near(g.sample(V2f(0.3f, 0.3f)), V4f(0.25f, 0, 0, 1));
  const V4f nan_uv = two_by_two().sample(V2f(std::nanf(""), 0.25f));
  for (int c = 0; c < 4; ++c) EXPECT_TRUE(std::isfinite(nan_uv[c]));
  expect_near(Texture{}.sample(V2f(0.5f, 0.5f)), V4f(0, 0, 0, 1));
}

TEST(Srgb, DecodeMatchesIec61966) {
  EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgb_to_linear(0.04f), 0.04f / 12.92f, 1e-7f);  // linear segment
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5f);
  EXPECT_NEAR(srgb_to_linear(188.0f / 255.0f), 0.502886f, 1e-5f);
}

TEST(Srgb, TextureFromPixelsDecodesColourNotAlpha) {
  const uint8_t px[8] = {128, 255, 0, 128, 10, 20, 30, 255};
  const Texture s = texture_from_pixels(2, 1, 4, 8, px, sizeof px, true);
  EXPECT_NEAR(s.texels[0], 0.2158605f, 1e-5f);
  EXPECT_NEAR(s.texels[1], 1.0f, 1e-6f);
  EXPECT_NEAR(s.texels[3], 128.0f / 255.0f, 1e-6f);  // alpha stays linear
  const Texture l = texture_from_pixels(2, 1, 4, 8, px, sizeof px, false);
  EXPECT_NEAR(l.texels[0], 128.0f / 255.0f, 1e-6f);
  const uint16_t px16[1] = {32768};
  const Texture s16 = texture_from_pixels(1, 1, 1, 16, reinterpret_cast<const unsigned char*>(px16), 2, true);
  EXPECT_NEAR(s16.texels[0], srgb_to_linear(32768.0f / 65535.0f), 1e-6f);
  EXPECT_THROW(texture_from_pixels(2, 2, 4, 8, px, sizeof px, true), std::invalid_argument);
}

Texture constant(const V4f& v) {
  Texture t;
  t.width = 1;
  t.height = 1;
  t.channels = 4;
  t.texels = {v.x, v.y, v.z, v.w};
  return t;
}

const V3f kN(0, 0, 1), kT(1, 0, 0);
const V4f kTangent(1, 0, 0, 1);

TEST(Material, WhiteClay) {
  const Material m = Material::white_clay();
  const SurfaceSample s = evaluate_material(m, {}, V2f(0, 0), kN, kTangent, kN, V3f(0, 0, 1));
  EXPECT_NEAR(s.base_color.x, 0.8f, 1e-6f);
  EXPECT_NEAR(s.roughness, 0.6f, 1e-6f);
  EXPECT_EQ(s.metallic, 0.0f);
  EXPECT_EQ(s.emission, V3f(0.0f));
}

TEST(Material, FactorsTimesTexturesAndChannels) {
  Material m;
  m.base_color_factor = V4f(0.5f, 1.0f, 0.25f, 1);
  m.base_color_texture = 0;
  m.metallic_factor = 0.5f;
  m.roughness_factor = 0.8f;
  m.metallic_roughness_texture = 1;
  m.emissive_factor = V3f(1, 0.5f, 0);
  m.emissive_texture = 2;
  m.emissive_strength = 4.0f;
  const std::vector<Texture> tex = {constant(V4f(0.8f, 0.4f, 0.2f, 1)), constant(V4f(0.9f, 0.5f, 0.6f, 1)),
                                    constant(V4f(0.5f, 0.5f, 0.5f, 1))};
  const SurfaceSample s = evaluate_material(m, tex, V2f(0.5f, 0.5f), kN, kTangent, kN, V3f(0, 0, 1));
  EXPECT_NEAR(s.base_color.x, 0.4f, 1e-6f);
  EXPECT_NEAR(s.base_color.y, 0.4f, 1e-6f);
  EXPECT_NEAR(s.base_color.z, 0.05f, 1e-6f);
  EXPECT_NEAR(s.metallic, 0.3f, 1e-6f);   // B
  EXPECT_NEAR(s.roughness, 0.4f, 1e-6f);  // G
  EXPECT_NEAR(s.emission.x, 2.0f, 1e-6f);
  EXPECT_NEAR(s.emission.y, 1.0f, 1e-6f);
  EXPECT_NEAR(s.emission.z, 0.0f, 1e-6f);
}

Material normal_mapped(float scale = 1.0f) {
  Material m;
  m.normal_texture = 0;
  m.normal_scale = scale;
  return m;
}

TEST(NormalMap, FlatMapLeavesNormalUnchanged) {
  const std::vector<Texture> tex = {constant(V4f(0.5f, 0.5f, 1.0f, 1))};
  const V3f n = V3f(0.2f, -0.3f, 1.0f).normalized();
  const V3f t = V3f(1, 0, 0) - n * n.x;
  const SurfaceSample s = evaluate_material(normal_mapped(), tex, V2f(0, 0), n, V4f(t.x, t.y, t.z, 1), n, n);
  EXPECT_NEAR((s.shading_normal - n).length(), 0.0f, 1e-6f);
}

TEST(NormalMap, TiltedMapTiltsByTheEncodedAngle) {
  const float theta = 30.0f * 3.14159265f / 180.0f;
  // Encodes (sin, 0, cos): tilt toward +tangent by 30 degrees.
  const std::vector<Texture> tex = {
      constant(V4f(0.5f + 0.5f * std::sin(theta), 0.5f, 0.5f + 0.5f * std::cos(theta), 1))};
  const SurfaceSample s = evaluate_material(normal_mapped(), tex, V2f(0, 0), kN, kTangent, kN, kN);
  EXPECT_NEAR(std::acos(std::clamp(s.shading_normal.dot(kN), -1.0f, 1.0f)), theta, 1e-4f);
  EXPECT_NEAR(s.shading_normal.dot(kT), std::sin(theta), 1e-5f);
  EXPECT_NEAR(s.geometric_normal.dot(kN), 1.0f, 1e-6f);

  // Green tilts along the bitangent w * cross(n, t): +Y for w = +1, -Y for w = -1.
  const std::vector<Texture> green = {
      constant(V4f(0.5f, 0.5f + 0.5f * std::sin(theta), 0.5f + 0.5f * std::cos(theta), 1))};
  const SurfaceSample pos = evaluate_material(normal_mapped(), green, V2f(0, 0), kN, V4f(1, 0, 0, 1), kN, kN);
  const SurfaceSample neg = evaluate_material(normal_mapped(), green, V2f(0, 0), kN, V4f(1, 0, 0, -1), kN, kN);
  EXPECT_NEAR(pos.shading_normal.y, std::sin(theta), 1e-5f);
  EXPECT_NEAR(neg.shading_normal.y, -std::sin(theta), 1e-5f);

  // normal_scale scales the tangent-plane part: scale 0 flattens the map.
  const SurfaceSample flat = evaluate_material(normal_mapped(0.0f), tex, V2f(0, 0), kN, kTangent, kN, kN);
  EXPECT_NEAR(flat.shading_normal.z, 1.0f, 1e-6f);
  // scale 2: tan of the tilt doubles.
  const SurfaceSample twice = evaluate_material(normal_mapped(2.0f), tex, V2f(0, 0), kN, kTangent, kN, kN);
  EXPECT_NEAR(twice.shading_normal.x / twice.shading_normal.z, 2.0f * std::tan(theta), 1e-4f);
}

TEST(NormalMap, MissingTangentStillGivesAUnitNormalAtTheEncodedAngle) {
  const float theta = 20.0f * 3.14159265f / 180.0f;
  const std::vector<Texture> tex = {
      constant(V4f(0.5f + 0.5f * std::sin(theta), 0.5f, 0.5f + 0.5f * std::cos(theta), 1))};
  const SurfaceSample s = evaluate_material(normal_mapped(), tex, V2f(0, 0), kN, V4f(0, 0, 0, 0), kN, kN);
  EXPECT_NEAR(s.shading_normal.length(), 1.0f, 1e-6f);
  EXPECT_NEAR(s.shading_normal.dot(kN), std::cos(theta), 1e-5f);
}

TEST(Material, NormalsFlipToTheViewerSide) {
  const Material m;
  // Viewer behind the surface: both normals flip.
  const SurfaceSample back =
      evaluate_material(m, {}, V2f(0, 0), V3f(0.1f, 0, 1).normalized(), kTangent, kN, V3f(0, 0, -1));
  EXPECT_LT(back.geometric_normal.z, 0.0f);
  EXPECT_LT(back.shading_normal.z, 0.0f);
  EXPECT_NEAR(back.shading_normal.x, -0.1f / std::sqrt(1.01f), 1e-6f);
  // Geometric normal from the winding opposite to the authored normal: made to agree first.
  const SurfaceSample front = evaluate_material(m, {}, V2f(0, 0), kN, kTangent, -kN, V3f(0, 0.6f, 0.8f));
  EXPECT_GT(front.geometric_normal.z, 0.0f);
  EXPECT_GT(front.shading_normal.z, 0.0f);
}

TEST(TriangleTangent, FollowsUvDerivatives) {
  // Quad in the XY plane, u along +X, glTF v increasing downward (toward -Y).
  const V3f p0(0, 1, 0), p1(1, 1, 0), p2(0, 0, 0);
  const V2f uv0(0, 0), uv1(1, 0), uv2(0, 1);
  const V4f t = triangle_tangent(p0, p1, p2, uv0, uv1, uv2, kN);
  EXPECT_NEAR(t.x, 1.0f, 1e-6f);
  EXPECT_NEAR(t.y, 0.0f, 1e-6f);
  // Bitangent w * cross(n, t) = +Y = -dP/dv: w = +1.
  EXPECT_EQ(t.w, 1.0f);
  // Mirrored uvs flip the sign.
  const V4f m = triangle_tangent(p0, p1, p2, V2f(0, 1), V2f(1, 1), V2f(0, 0), kN);
  EXPECT_EQ(m.w, -1.0f);
  EXPECT_EQ(triangle_tangent(p0, p1, p2, uv0, uv0, uv0, kN), V4f(0, 0, 0, 0));
}

}  // namespace
}  // namespace gt::render
