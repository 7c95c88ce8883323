// Lat-long environment importance sampling: the integral of the map over the sphere estimated with
// importance sampling and with uniform sampling both match the exact texel sum; sample() and pdf() agree;
// and a diffuse plane lit by the map renders the same with MIS and with BSDF sampling only.
#include "common/input_error.h"
#include "render/environment.h"
#include "render/renderer.h"
#include "render/sampler.h"
#include "render_test_scenes.h"

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace gt::render {
namespace {

constexpr double kPi = 3.14159265358979;

Texture spot_map(int w, int h) {
  Texture t;
  t.width = w;
  t.height = h;
  t.channels = 3;
  t.texels.assign(static_cast<size_t>(w) * h * 3, 0.05f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x - 0.3 * w, dy = y - 0.3 * h;
      if (dx * dx + dy * dy < 9) {  // a small bright "sun" above the horizon
        float* p = &t.texels[(static_cast<size_t>(y) * w + x) * 3];
        p[0] = 200;
        p[1] = 180;
        p[2] = 150;
      }
    }
  return t;
}

// Writes a map as a float EXR, so the OIIO loading path is exercised too.
void write_map(const Texture& map, const std::string& path) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(map.width, map.height, 3, OIIO::TypeDesc::FLOAT);
  ASSERT_TRUE(out->open(path, spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, map.texels.data()));
  out->close();
}

double exact_integral(const Texture& t, float strength) {
  double s = 0;
  for (int y = 0; y < t.height; ++y) {
    const double solid = 2 * kPi / t.width * (std::cos(kPi * y / t.height) - std::cos(kPi * (y + 1) / t.height));
    for (int x = 0; x < t.width; ++x) {
      const float* p = &t.texels[(static_cast<size_t>(y) * t.width + x) * 3];
      s += luminance(Imath::V3f(p[0], p[1], p[2])) * solid;
    }
  }
  return s * strength;
}

TEST(Environment, ImportanceAndUniformSamplingAgreeWithExactIntegral) {
  const Texture map = spot_map(128, 64);
  const Environment env(map, 1.5f, 30.0f);
  const double exact = exact_integral(map, 1.5f);
  const int n = 1 << 16;
  double is = 0, uni = 0, pdf_integral = 0;
  for (int i = 0; i < n; ++i) {
    PixelSampler s(7, 0, 1, 2, static_cast<uint32_t>(i));
    const EnvironmentSample es = env.sample(s.next_2d());
    const Imath::V3f L = es.radiance, dir = es.dir;
    const float pdf = es.pdf;
    ASSERT_GT(pdf, 0);
    EXPECT_NEAR(env.pdf(dir), pdf, 2e-3f * pdf + 1e-6f);
    is += luminance(L) / pdf;
    const Imath::V2f u = s.next_2d();
    const float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * float(kPi) * u.y;
    const Imath::V3f d(r * std::cos(phi), r * std::sin(phi), z);
    uni += luminance(env.eval(d)) * 4 * kPi;
    pdf_integral += env.pdf(d) * 4 * kPi;
  }
  is /= n;
  uni /= n;
  EXPECT_NEAR(is, exact, 0.01 * exact);
  EXPECT_NEAR(uni, exact, 0.05 * exact);  // uniform sampling of a small sun is noisy
  EXPECT_NEAR(pdf_integral / n, 1.0, 0.05);
}

TEST(Environment, RotationTurnsTheMapAboutY) {
  const Texture map = spot_map(64, 32);
  const Environment a(map, 1.0f, 0.0f), b(map, 1.0f, 90.0f);
  // b seen along d equals a seen along d turned by -90 degrees about +Y: (x, y, z) -> (-z, y, x).
  int same = 0, bright = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    PixelSampler s(3, 0, 0, 0, static_cast<uint32_t>(i));
    const Imath::V2f u = s.next_2d();
    const float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * float(kPi) * u.y;
    const Imath::V3f d(r * std::cos(phi), r * std::sin(phi), z);
    same += b.eval(d) == a.eval(Imath::V3f(-d.z, d.y, d.x));
    bright += luminance(b.eval(d)) > 1;
  }
  EXPECT_GT(same, n * 99 / 100);  // texel boundaries may round either way
  EXPECT_GT(bright, 10);
  // The map centre (u = 0.5) lies along -Z without rotation.
  Texture centre = map;
  std::fill(centre.texels.begin(), centre.texels.end(), 0.0f);
  for (int c = 0; c < 3; ++c) centre.texels[(16 * 64 + 32) * 3 + c] = 1.0f;
  EXPECT_EQ(Environment(centre, 1, 0).eval(Imath::V3f(0.01f, -0.03f, -1).normalized()).x, 1.0f);
}

TEST(Environment, MapLightsPlaneSameWithMisAndBsdfSampling) {
  const Texture map = spot_map(64, 32);
  const std::string path = std::string(GT_BINARY_DIR) + "/environment_test_map.exr";
  write_map(map, path);
  SceneGeometry g;
  testing::add_object(g, testing::make_floor(50.0f), testing::diffuse(0.5f));
  RenderParts p = testing::basic_parts(8, 8, 512);
  p.environment.type = EnvironmentDesc::Type::Map;
  p.environment.map_path = path;
  p.environment.strength = 0.5f;
  p.environment_given = true;
  p.camera.position = {0, 1, 0.3};
  p.camera.look_at = {0, 0, 0};
  p.camera.fov_deg = 5;
  p.settings.max_depth = 1;
  double mean[2];
  int k = 0;
  for (SamplingStrategy st : {SamplingStrategy::Mis, SamplingStrategy::BsdfOnly}) {
    p.settings.strategy = st;
    Renderer r(g, p);
    FrameBuffers fb;
    r.render(0, fb);
    mean[k++] = testing::mean_channel(fb, 1, 0, 0, 8, 8);
  }
  EXPECT_GT(mean[0], 0.01);
  EXPECT_NEAR(mean[1], mean[0], 0.05 * mean[0]);
  std::filesystem::remove(path);
}

// spot_map with a dimmer sun (20 instead of ~190): about 60% of the sampling weight, so the map splits.
Texture sun_and_sky_map(int w, int h) {
  Texture t = spot_map(w, h);
  for (float& v : t.texels)
    if (v > 1) v = 20.0f;
  return t;
}

// A sun holding 10-90% of the map's weight is a part of its own (Environment::parts): the two parts are
// disjoint, each part's samples have the density pdf_part gives them, and their estimates sum to the integral.
TEST(Environment, SunAndSkyPartsAreDisjointAndEachSampledExactly) {
  EXPECT_EQ(Environment(spot_map(128, 64), 1.0f, 0.0f).parts(), 1);  // ~94% in the sun: one part
  const Texture map = sun_and_sky_map(128, 64);
  const Environment env(map, 1.5f, 30.0f);
  ASSERT_EQ(env.parts(), 2);
  EXPECT_NEAR(env.part_share(0) + env.part_share(1), 1.0f, 1e-6f);
  EXPECT_GT(env.part_share(0), 0.4f);
  EXPECT_LT(env.part_share(0), 0.8f);
  const double exact = exact_integral(map, 1.5f);
  const int n = 1 << 15;
  double est[2] = {0, 0};
  for (int part = 0; part < 2; ++part)
    for (int i = 0; i < n; ++i) {
      PixelSampler s(9, 0, 1, 2, static_cast<uint32_t>(i));
      const EnvironmentSample es = env.sample_part(s.next_2d(), part);
      ASSERT_GT(es.pdf, 0);
      int got = -1;
      const float pdf = env.pdf_part(es.dir, got);
      ASSERT_EQ(got, part);
      EXPECT_NEAR(pdf, es.pdf, 2e-3f * es.pdf + 1e-6f);
      EXPECT_EQ(part == 0, luminance(es.radiance) > 10);
      est[part] += luminance(es.radiance) / es.pdf / n;
    }
  EXPECT_NEAR(est[0] + est[1], exact, 0.01 * exact);
  EXPECT_NEAR(est[0] / (est[0] + est[1]), env.part_share(0), 0.02);
}

// Sampling both parts at every vertex (light_sampling "all") against picking one by power ("one"): the same
// mean (and BSDF sampling's), less noise: seed-to-seed rms ratio 0.775 measured (direct light only; the rest
// is the sphere's penumbra). Without the split both modes take the same one sample: ratio 1.
TEST(Environment, SunAndSkySampledTogetherAgreeAndAreQuieter) {
  const Texture map = sun_and_sky_map(64, 32);
  const std::string path = std::string(GT_BINARY_DIR) + "/environment_test_sun_sky.exr";
  write_map(map, path);
  SceneGeometry g;
  testing::add_object(g, testing::make_floor(50.0f), testing::diffuse(0.5f));
  testing::add_object(g, testing::make_sphere(0.1f), testing::diffuse(0.5f), testing::translate(0, 0.1, 0));
  RenderParts p = testing::basic_parts(16, 16, 16);
  p.environment.type = EnvironmentDesc::Type::Map;
  p.environment.map_path = path;
  p.environment.strength = 0.5f;
  p.environment_given = true;
  p.camera.position = {0, 1, 0.6};
  p.camera.look_at = {0, 0, 0};
  p.camera.fov_deg = 30;
  p.settings.max_depth = 1;
  double mean[3], rms[3];
  for (int mode = 0; mode < 3; ++mode) {
    p.settings.sample_all_lights = mode == 0;
    p.settings.strategy = mode == 2 ? SamplingStrategy::BsdfOnly : SamplingStrategy::Mis;
    p.settings.spp = mode == 2 ? 256 : 16;
    const testing::SeedPairNoise n = testing::seed_pair_noise(g, p, 5u);
    mean[mode] = n.mean;
    rms[mode] = n.rms;
  }
  std::printf("both parts: mean %.5f rms %.5f; one picked: mean %.5f rms %.5f; BSDF only (256 spp): mean %.5f\n",
              mean[0], rms[0], mean[1], rms[1], mean[2]);
  EXPECT_NEAR(mean[0], mean[1], 0.02 * mean[1]);
  EXPECT_NEAR(mean[0], mean[2], 0.03 * mean[2]);
  EXPECT_LT(rms[0], 0.85 * rms[1]);
  std::filesystem::remove(path);
}

TEST(Environment, MissingMapIsAnInputError) {
  EnvironmentDesc d;
  d.type = EnvironmentDesc::Type::Map;
  d.map_path = "/nonexistent/sky.exr";
  EXPECT_THROW(Environment{d}, gt::InputError);
}

}  // namespace
}  // namespace gt::render
