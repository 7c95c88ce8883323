// Integrator correctness on scenes with known answers (pbrt-v4 integrators_test.cpp style): white
// furnace, a point light inside a diffuse sphere, a plane under a directional light, and an area light
// estimated by light sampling, BSDF sampling and MIS. All use the real Bsdf and material evaluation.
#include "render/integrator.h"
#include "render/renderer.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gt::render {
namespace {

using namespace testing;
constexpr double kPi = 3.14159265358979;

// Albedo-1 objects (two intersecting spheres on a two-sided floor) in a constant environment L:
// every pixel must read L. Tolerance 1.5% on the image mean (64 spp x 1024 px; energy conservation of
// the Bsdf is exact by construction, Kulla-Conty compensated).
SceneGeometry furnace_scene() {
  SceneGeometry g;
  add_object(g, make_sphere(0.5f), diffuse(1.0f));
  add_object(g, make_sphere(0.3f), diffuse(1.0f, 0.4f), translate(0.6, 0, 0));
  add_object(g, make_floor(2.0f), diffuse(1.0f), translate(0, -0.5, 0));
  return g;
}

RenderParts furnace_parts(int max_depth) {
  RenderParts p = basic_parts(32, 32, 64);
  set_constant_environment(p, 0.5f);
  p.camera.position = {0, 0.6, 3};
  p.camera.look_at = {0, -0.1, 0};
  p.camera.fov_deg = 30;
  p.settings.max_depth = max_depth;
  return p;
}

TEST(Integrator, WhiteFurnaceReturnsEnvironmentRadiance) {
  const SceneGeometry g = furnace_scene();
  for (int max_depth : {64, 1000}) {
    Renderer r(g, furnace_parts(max_depth));
    FrameBuffers fb;
    r.render(0, fb);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_channel(fb, c, 0, 0, 32, 32), 0.5, 0.0075) << max_depth;
    // No pixel far above L (energy gain) and the objects do cover most of the image.
    int covered = 0;
    for (int i = 0; i < 32 * 32; ++i) {
      EXPECT_LT(fb.rgba[4 * i], 0.8f);
      covered += fb.depth[i] < FrameBuffers::kBackgroundDepth;
    }
    EXPECT_GT(covered, 600);
  }
  // Cut paths lose energy: the same check must fail with one bounce.
  Renderer r1(g, furnace_parts(1));
  FrameBuffers fb;
  r1.render(0, fb);
  EXPECT_LT(mean_channel(fb, 0, 0, 0, 32, 32), 0.47);
}

// A point light of intensity pi at the centre of a closed sphere of radius 1 and albedo a = 0.5:
// radiance on the wall is a E / (pi (1 - a)) with E = pi / R^2, i.e. 1.0 (pbrt-v4's analytic test).
// The real Bsdf is a diffuse base under a dielectric GGX coat (F0 0.04), whose albedo is slightly above
// the base colour and not Lambertian in shape; measured +3.5% here. Tolerance 5% (noise ~0.5%).
TEST(Integrator, PointLightInsideDiffuseSphere) {
  SceneGeometry g;
  add_object(g, make_sphere(1.0f, 64, 128, true), diffuse(0.5f));
  RenderParts p = basic_parts(24, 24, 128);
  PunctualLight light;
  light.type = PunctualLight::Type::Point;
  light.intensity = static_cast<float>(kPi);
  light.position = {0, 0, 0};
  p.lights.punctual.push_back(light);
  p.camera.position = {0.2, 0.1, 0.5};
  p.camera.look_at = {-0.3, 0, -1};
  p.camera.fov_deg = 60;
  p.settings.max_depth = 200;
  Renderer r(g, p);
  FrameBuffers fb;
  r.render(0, fb);
  EXPECT_NEAR(mean_channel(fb, 1, 0, 0, 24, 24), 1.0, 0.05);
}

// Diffuse plane of albedo 0.5 under a directional light of E = 2 lux: L = a E / pi = 0.318.
TEST(Integrator, PlaneUnderDirectionalLight) {
  SceneGeometry g;
  add_object(g, make_floor(20.0f), diffuse(0.5f));
  RenderParts p = basic_parts(16, 16, 64);
  PunctualLight sun;
  sun.type = PunctualLight::Type::Directional;
  sun.intensity = 2.0f;
  sun.direction = {0, -1, 0};
  p.lights.punctual.push_back(sun);
  p.camera.position = {0, 1, 1};
  p.camera.look_at = {0, 0, 0};
  p.camera.fov_deg = 20;
  p.settings.max_depth = 4;
  Renderer r(g, p);
  FrameBuffers fb;
  r.render(0, fb);
  EXPECT_NEAR(mean_channel(fb, 0, 0, 0, 16, 16), 0.5 * 2.0 / kPi, 0.03 * 0.318);
}

// Irradiance at a point right below the centre of a parallel emitting rectangle (2a x 2b at height d,
// radiance Le): pi Le * 4 F_quarter, F from the standard differential-area-to-rectangle form factor.
double irradiance_below_rectangle(double Le, double a, double b, double d) {
  const double X = a / d, Y = b / d;
  const double F = (X / std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) +
                    Y / std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y))) /
                   (2 * kPi);
  return kPi * Le * 4 * F;
}

TEST(Integrator, AreaLightAgreesAcrossStrategiesAndAnalytic) {
  SceneGeometry g;
  add_object(g, make_floor(5.0f), diffuse(0.5f));
  RenderParts p = basic_parts(9, 9, 256);
  AreaLightDesc quad = area_light({0, 0.5f, 0}, {0, 0, 0}, {0.8f, 0.8f}, 2.0f, {0, 0, -1});
  quad.visible_to_camera = true;
  p.lights.areas.push_back(quad);
  p.camera.position = {0, 0.3, 1.2};
  p.camera.look_at = {0, 0, 0};
  p.camera.fov_deg = 2;  // 9 px cover ~4 cm around the origin
  p.settings.max_depth = 1;
  const double expected = 0.5 / kPi * irradiance_below_rectangle(2.0, 0.4, 0.4, 0.5);
  double results[3];
  int k = 0;
  for (SamplingStrategy st : {SamplingStrategy::Mis, SamplingStrategy::LightsOnly, SamplingStrategy::BsdfOnly}) {
    p.settings.strategy = st;
    Renderer r(g, p);
    FrameBuffers fb;
    r.render(0, fb);
    results[k] = mean_channel(fb, 0, 0, 0, 9, 9);
    EXPECT_NEAR(results[k], expected, 0.03 * expected) << "strategy " << k;
    ++k;
  }
  EXPECT_NEAR(results[1], results[0], 0.03 * results[0]);
  EXPECT_NEAR(results[2], results[0], 0.03 * results[0]);

  // Seen directly, the emitter reads its radiance exactly.
  RenderParts direct = p;
  direct.settings.strategy = SamplingStrategy::Mis;
  direct.camera.position = {0, 0.1, 0};
  direct.camera.look_at = {0, 1, 0};
  direct.camera.up = {0, 0, -1};
  direct.camera.fov_deg = 20;
  Renderer r(g, direct);
  FrameBuffers fb;
  r.render(0, fb);
  EXPECT_NEAR(fb.rgba[4 * (4 * 9 + 4)], 2.0f, 1e-4f);
}

// A point light and an area light over a diffuse floor: sampling every light group per vertex and
// picking one by power are both unbiased (they agree to 1%; analytic irradiance at the centre within 3%:
// the 9 px see a ~4 x 17 cm patch over which the bulb's irradiance falls by up to 10%), and sampling
// every light removes the pick's noise: two seeds differ by far less.
TEST(Integrator, SampleAllLightsAgreesWithPickingOneAndIsQuieter) {
  SceneGeometry g;
  add_object(g, make_floor(5.0f), diffuse(0.5f));
  RenderParts p = basic_parts(9, 9, 32);
  p.lights.areas.push_back(area_light({0, 0.5f, 0}, {0, 0, 0}, {0.8f, 0.8f}, 2.0f, {0, 0, -1}));
  PunctualLight bulb;
  bulb.type = PunctualLight::Type::Point;
  bulb.position = {0, 0.3f, 0};
  bulb.intensity = 0.2f;
  p.lights.punctual.push_back(bulb);
  p.camera.position = {0, 0.3, 1.2};
  p.camera.look_at = {0, 0, 0};
  p.camera.fov_deg = 2;
  p.settings.max_depth = 1;
  const double expected = 0.5 / kPi * (irradiance_below_rectangle(2.0, 0.4, 0.4, 0.5) + 0.2 / (0.3 * 0.3));
  double mean[2], rms_seed_diff[2];
  for (int mode = 0; mode < 2; ++mode) {
    p.settings.sample_all_lights = mode == 0;
    FrameBuffers fb[2];
    for (int seed = 0; seed < 2; ++seed) {
      p.settings.seed = 11u + static_cast<uint32_t>(seed);
      Renderer r(g, p);
      r.render(0, fb[seed]);
    }
    mean[mode] = mean_channel(fb[0], 0, 0, 0, 9, 9);
    double se = 0;
    for (int i = 0; i < 81; ++i) se += std::pow(fb[0].rgba[4 * i] - fb[1].rgba[4 * i], 2.0);
    rms_seed_diff[mode] = std::sqrt(se / 81);
    EXPECT_NEAR(mean[mode], expected, 0.03 * expected) << (mode == 0 ? "all lights" : "one light");
  }
  EXPECT_NEAR(mean[1], mean[0], 0.01 * mean[0]);
  std::printf("all lights: mean %.4f seed-to-seed rms %.5f; one light: mean %.4f rms %.5f (expected %.4f)\n", mean[0],
              rms_seed_diff[0], mean[1], rms_seed_diff[1], expected);
  EXPECT_LT(rms_seed_diff[0], 0.5 * rms_seed_diff[1]);
}

// A constant sky alone over dark surfaces (albedo 0.2: a floor and a sphere on it), 24x24 at 16 spp: the mean and
// seed-to-seed rms of two renders in each of two settings (mode 0 and 1, set by `set`).
struct DarkSkyNoise {
  double mean[2], rms[2];
};
SceneGeometry dark_sky_geometry() {
  SceneGeometry g;
  add_object(g, make_floor(3.0f), diffuse(0.2f));
  add_object(g, make_sphere(0.3f), diffuse(0.2f), translate(0, 0.3, 0));
  EXPECT_NEAR(scene_mean_albedo(g), 0.2, 1e-6);
  return g;
}
RenderParts dark_sky_parts() {
  RenderParts p = basic_parts(24, 24, 16);
  set_constant_environment(p, 1.0f);
  p.camera.position = {0, 0.9, 1.6};
  p.camera.look_at = {0, 0.15, 0};
  p.camera.fov_deg = 40;
  p.settings.max_depth = 4;
  return p;
}
template <typename Set>
DarkSkyNoise dark_sky_noise(uint32_t seed, Set set) {
  const SceneGeometry g = dark_sky_geometry();
  RenderParts p = dark_sky_parts();
  DarkSkyNoise out;
  for (int mode = 0; mode < 2; ++mode) {
    set(mode, p.settings);
    const SeedPairNoise n = seed_pair_noise(g, p, seed);
    out.mean[mode] = n.mean;
    out.rms[mode] = n.rms;
  }
  return out;
}

// The dark scene is sampled twice per vertex under MIS, once by the BSDF and once cosine-distributed toward the
// sky (PathIntegrator::environment_nee). The image must agree with BSDF sampling alone (the estimator before, and
// still SamplingStrategy::BsdfOnly) and be quieter: with a hidden direction returning rho = 0.2 of the sky, the
// variance over visibility falls from (1 - rho)^2 = 0.64 to c^2 + (1 - c - rho)^2 = 0.32 (c = 0.4); measured
// seed-to-seed rms ratio 0.62 here with the first two vertices' 4 samples (RenderSettings::sky_samples; ~0.75
// with one; the BSDF's own weight noise and the indirect part are unchanged). Without the sky sample the ratio
// is 1.
TEST(Integrator, ConstantSkySampleAgreesWithBsdfSamplingAndIsQuieter) {
  const DarkSkyNoise n = dark_sky_noise(21u, [](int mode, RenderSettings& s) {
    s.strategy = mode == 0 ? SamplingStrategy::Mis : SamplingStrategy::BsdfOnly;
  });
  std::printf("sky sample + BSDF: mean %.5f seed-to-seed rms %.5f; BSDF alone: mean %.5f rms %.5f\n", n.mean[0],
              n.rms[0], n.mean[1], n.rms[1]);
  EXPECT_NEAR(n.mean[0], n.mean[1], 0.01 * n.mean[1]);
  EXPECT_LT(n.rms[0], 0.85 * n.rms[1]);
}

// RenderSettings::sky_samples: K sky samples at the first two vertices with the MIS count of K (1 - rho) / (K + 1)
// must agree with one sample (both unbiased) and be quieter. In the model of the constructor's comment the
// visibility part of the variance falls from (1 - rho)^2 / 2 to (1 - rho)^2 / 5 at K = 4; the seed-to-seed rms
// measured here falls to 0.79x (the later vertices, the indirect light and the BSDF's own noise are unchanged).
TEST(Integrator, SkySamplesNearTheCameraAgreeWithOneAndAreQuieter) {
  const DarkSkyNoise n = dark_sky_noise(31u, [](int mode, RenderSettings& s) { s.sky_samples = mode == 0 ? 4 : 1; });
  std::printf("4 sky samples near the camera: mean %.5f seed-to-seed rms %.5f; 1: mean %.5f rms %.5f\n", n.mean[0],
              n.rms[0], n.mean[1], n.rms[1]);
  EXPECT_NEAR(n.mean[0], n.mean[1], 0.01 * n.mean[1]);
  EXPECT_LT(n.rms[0], 0.87 * n.rms[1]);
}

// More sky samples at the camera vertex than at the next (16 there, kSkySamplesAfterCamera = 4 at the next, both at
// the MIS count of 16), at 1 spp, where more of them pay: unbiased (agrees with 4 at both, 16 spp) and quieter. The
// dark-sky scene, the camera seeing only the floor beside the sphere that hides part of its sky, so the noise is the
// sky's visibility and the indirect light, not the pixel's coverage.
TEST(Integrator, SixteenSkySamplesAtTheCameraAgreeWithFourAndAreQuieter) {
  const SceneGeometry g = dark_sky_geometry();
  RenderParts p = dark_sky_parts();
  p.camera.position = {0.75, 0.8, 0.25};
  p.camera.look_at = {0.5, 0, 0};
  p.camera.fov_deg = 20;
  double mean[2], rms[2];
  for (int mode = 0; mode < 2; ++mode) {
    p.settings.sky_samples = mode == 0 ? 16 : 4;
    p.settings.spp = 16;
    mean[mode] = seed_pair_noise(g, p, 41u).mean;
    p.settings.spp = 1;
    rms[mode] = seed_pair_noise(g, p, 43u).rms;
  }
  std::printf("16 sky samples at the camera vertex: mean %.5f, 1-spp seed-to-seed rms %.5f; 4: mean %.5f rms %.5f\n",
              mean[0], rms[0], mean[1], rms[1]);
  // 0.3%: the means agree to 0.01%; the next vertex's samples weighed 1/16 each instead of 1/4 read 0.7% low.
  EXPECT_NEAR(mean[0], mean[1], 0.003 * mean[1]);
  EXPECT_LT(rms[0], 0.8 * rms[1]);  // measured 0.48x
}

// RenderSettings::indirect_samples: a split camera vertex averages its n directions' next-vertex direct light and
// takes the deeper light from one direction at full weight. Weighted wrongly (the deeper light also divided by n, or
// the split-off paths' light not divided), the white furnace would read darker or brighter than L; it reads L
// within the furnace's 1.5% for n = 2 and 4.
TEST(Integrator, IndirectSamplesKeepTheWhiteFurnace) {
  const SceneGeometry g = furnace_scene();
  for (int n : {2, 4}) {
    RenderParts p = furnace_parts(64);
    p.settings.indirect_samples = n;
    Renderer r(g, p);
    FrameBuffers fb;
    r.render(0, fb);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_channel(fb, c, 0, 0, 32, 32), 0.5, 0.0075) << n;
  }
}

// The split-off paths under Russian roulette from the first bounce on (each with its own roulette numbers and 1 / q):
// the furnace still reads L. Out-of-range settings are refused.
TEST(Integrator, IndirectSamplesKeepTheFurnaceUnderRoulette) {
  const SceneGeometry g = furnace_scene();
  RenderParts p = furnace_parts(64);
  p.settings.indirect_samples = 2;
  p.settings.rr_start_depth = 1;
  Renderer r(g, p);
  FrameBuffers fb;
  r.render(0, fb);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_channel(fb, c, 0, 0, 32, 32), 0.5, 0.0075);
  for (int bad : {0, 17}) {
    p.settings.indirect_samples = bad;
    EXPECT_THROW(Renderer(g, p), std::invalid_argument) << bad;
  }
  p.settings.indirect_samples = 1;
  p.settings.max_depth = kMaxPathDepth + 1;  // past the sampler layout's room
  EXPECT_THROW(Renderer(g, p), std::invalid_argument);
}

// Under a lamp the first bounce's noise is which surface point the bounce finds: a floor lit by an area light
// through the gap beside a wall that shades part of it and bounces light onto it (a rough, grey scene like the
// benchmark's backdrop). n = 4 directions agree with one (1%; measured 0.06%) and cut the seed-to-seed rms to 0.75x
// or less (measured 0.68x: the camera vertex's own light sample, its AA and the deeper light are not split).
TEST(Integrator, IndirectSamplesAgreeWithOneAndAreQuieterUnderALamp) {
  SceneGeometry g;
  add_object(g, make_floor(2.0f), diffuse(0.6f));
  Imath::M44d upright;
  upright.setAxisAngle(Imath::V3d(0, 0, 1), kPi / 2);
  add_object(g, make_floor(0.3f), diffuse(0.8f), upright * translate(0.3, 0.3, 0));  // the wall: x = 0.3, y 0..0.6
  RenderParts p = basic_parts(24, 24, 32);
  p.lights.areas.push_back(area_light({-0.2f, 0.8f, 0.2f}, {0.2f, 0, 0}, {0.3f, 0.3f}, 6.0f));
  p.camera.position = {-0.4, 0.7, 1.0};
  p.camera.look_at = {0.1, 0, 0};
  p.camera.fov_deg = 40;
  p.settings.max_depth = 4;
  double mean[2], rms[2];
  for (int mode = 0; mode < 2; ++mode) {
    p.settings.indirect_samples = mode == 0 ? 4 : 1;
    const SeedPairNoise n = seed_pair_noise(g, p, 41u);
    mean[mode] = n.mean;
    rms[mode] = n.rms;
  }
  std::printf("4 first-bounce directions: mean %.5f seed-to-seed rms %.5f; 1: mean %.5f rms %.5f\n", mean[0], rms[0],
              mean[1], rms[1]);
  EXPECT_NEAR(mean[0], mean[1], 0.01 * mean[1]);
  EXPECT_LT(rms[0], 0.75 * rms[1]);
}

// The split with the sky sample on (a constant sky alone over dark surfaces): a split-off path's next vertex takes the
// K sky samples of the vertex after the camera's, and its emission found by the BSDF is weighed against the camera
// vertex's sky samples. 4 directions agree with one (1%).
TEST(Integrator, IndirectSamplesAgreeWithOneUnderASkyAlone) {
  const DarkSkyNoise n = dark_sky_noise(61u, [](int mode, RenderSettings& s) { s.indirect_samples = mode == 0 ? 4 : 1; });
  std::printf("4 first-bounce directions under the sky: mean %.5f seed-to-seed rms %.5f; 1: mean %.5f rms %.5f\n",
              n.mean[0], n.rms[0], n.mean[1], n.rms[1]);
  EXPECT_NEAR(n.mean[0], n.mean[1], 0.01 * n.mean[1]);
}

// The sky sample's weight comes from the area-weighted mean base colour of the non-emitting surfaces.
TEST(Integrator, SceneMeanAlbedoIsAreaWeighted) {
  SceneGeometry g;
  EXPECT_EQ(scene_mean_albedo(g), 0.0f);
  add_object(g, make_floor(1.0f), diffuse(0.2f));                                    // area 4
  add_object(g, make_floor(0.5f), diffuse(0.7f), translate(0, 1, 0));                // area 1
  Material lamp = diffuse(1.0f);
  lamp.emissive_factor = {1, 1, 1};
  add_object(g, make_floor(2.0f), lamp, translate(0, 2, 0));                         // emitter: not counted
  Imath::M44d scaled;
  scaled.setScale(Imath::V3d(2, 1, 2));
  add_object(g, make_floor(0.5f), diffuse(0.45f), scaled);                           // area 4 after the offset
  EXPECT_NEAR(scene_mean_albedo(g), (4 * 0.2 + 1 * 0.7 + 4 * 0.45) / 9.0, 1e-5);
}

// The studio rig lights a camera-invisible-light scene without black or blown-out object pixels.
TEST(Integrator, StudioRigLightsObjectWithoutClipping) {
  SceneGeometry g;
  add_object(g, make_box(0.04f), diffuse(0.8f, 0.6f), translate(0, 0.09, 0));
  RenderParts p = basic_parts(32, 18, 32);
  p.lights.use_studio_rig = true;
  Renderer r(g, p);
  FrameBuffers fb;
  r.render(0, fb);
  const float centre = fb.rgba[4 * (9 * 32 + 16) + 1];
  EXPECT_GT(centre, 0.05f);
  EXPECT_LT(centre, 1.0f);
  // The backdrop fills the background: alpha 1 and finite depth everywhere.
  for (int i = 0; i < 32 * 18; ++i) EXPECT_LT(fb.depth[i], 10.0f);
}

// A material override covers every non-emissive surface, the studio cyclorama the renderer adds included (the
// Cycles comparison overrides it too; before, the cyclorama kept its 0.42 grey and the studio preset's
// Lambertian level disagreed with Cycles by 2x). The albedo AOV of the backdrop shows which material it has.
TEST(Integrator, MaterialOverrideCoversTheStudioCyclorama) {
  SceneGeometry g;
  add_object(g, make_box(0.01f), diffuse(0.3f), translate(0, 0.09, 0));
  RenderParts p = basic_parts(32, 18, 1);
  p.lights.use_studio_rig = true;
  for (const MaterialOverride o : {MaterialOverride::kNone, MaterialOverride::kLambert}) {
    p.settings.material_override = o;
    Renderer r(g, p);
    FrameBuffers fb;
    r.render(0, fb);
    const float want = o == MaterialOverride::kNone ? 0.42f : Material::lambert().base_color_factor.x;
    for (const int x : {1, 30}) {  // the corners: backdrop, not the box
      EXPECT_NEAR(fb.albedo[3 * (1 * 32 + x)], want, 1e-3f) << "override " << static_cast<int>(o) << " x " << x;
    }
  }
}

// lambert-sss (the skin preset of tools/cycles-benchmark.sh): every surface lambert except subsurface
// materials, which keep their colour and random walk, so the level comparison with Cycles is the skin's.
TEST(Integrator, LambertSssOverrideKeepsSubsurfaceMaterials) {
  SceneGeometry g;
  Material skin = diffuse(0.5f);
  skin.base_color_factor = Imath::V4f(0.9f, 0.3f, 0.2f, 1.0f);
  skin.subsurface.enabled = true;
  add_object(g, make_box(0.04f), skin, translate(0, 0.09, 0));
  RenderParts p = basic_parts(32, 18, 1);
  p.lights.use_studio_rig = true;
  const float grey = Material::lambert().base_color_factor.x;
  for (const MaterialOverride o : {MaterialOverride::kLambert, MaterialOverride::kLambertKeepSubsurface}) {
    p.settings.material_override = o;
    Renderer r(g, p);
    FrameBuffers fb;
    r.render(0, fb);
    const float* box = &fb.albedo[3 * (9 * 32 + 16)];
    const float* backdrop = &fb.albedo[3 * (1 * 32 + 1)];
    EXPECT_NEAR(backdrop[0], grey, 1e-3f) << static_cast<int>(o);
    EXPECT_NEAR(backdrop[1], grey, 1e-3f) << static_cast<int>(o);
    if (o == MaterialOverride::kLambert) {
      EXPECT_NEAR(box[0], grey, 1e-3f);
      EXPECT_NEAR(box[1], grey, 1e-3f);
    } else {
      EXPECT_NEAR(box[0], 0.9f, 1e-3f);
      EXPECT_NEAR(box[1], 0.3f, 1e-3f);
      EXPECT_NEAR(box[2], 0.2f, 1e-3f);
    }
  }
}

}  // namespace
}  // namespace gt::render
