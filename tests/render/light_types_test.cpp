// The power of each light type (render/light_types.h) against the flux measured from its own samples:
// intensity integrated over the sphere (point, spot), irradiance over a disc (directional, environment),
// and the flux a triangle emitter sends through a sphere around it. A wrong power formula only misleads
// light selection, so these are the tests that can see it.
#include "render/light_types.h"

#include "render/embree_device.h"
#include "render/studio_rig.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gt::render {
namespace {

using Imath::V3f;
constexpr double kPi = 3.14159265358979323846;

// N points spread evenly over the unit sphere (Fibonacci lattice).
std::vector<V3f> sphere_points(int n) {
  std::vector<V3f> out;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) * 2.0 / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    out.emplace_back(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                     static_cast<float>(z));
  }
  return out;
}

// Flux of a point-like light: its intensity (radiance * d^2 seen from a sphere of radius d around it)
// integrated over all directions.
double measured_intensity_flux(const Light& light, const V3f& centre) {
  const std::vector<V3f> dirs = sphere_points(200000);
  double sum = 0;
  for (const V3f& d : dirs) {
    const V3f p = centre + d * 2.0f;
    const auto s = std::holds_alternative<PointLight>(light) ? std::get<PointLight>(light).sample(p, 1.0f)
                                                             : std::get<SpotLight>(light).sample(p, 1.0f);
    if (s) sum += luminance(s->radiance) * s->distance * s->distance;
  }
  return sum * 4 * kPi / dirs.size();
}

TEST(LightPower, PointLightIsFourPiIntensity) {
  PunctualLight d;
  d.position = {0.1f, 0.2f, 0.3f};
  d.color = {1.0f, 0.5f, 0.25f};
  d.intensity = 3.0f;
  const PointLight l(d);
  EXPECT_NEAR(l.power(), 4 * kPi * luminance(d.color) * 3.0, 1e-5 * l.power());
  EXPECT_NEAR(measured_intensity_flux(l, d.position), l.power(), 1e-4 * l.power());
}

TEST(LightPower, SpotLightIntegratesItsSmoothCone) {
  for (const auto& [inner, outer] : {std::pair{0.0f, 0.7853982f}, std::pair{0.3f, 0.5f}, std::pair{1.2f, 1.5707f}}) {
    PunctualLight d;
    d.type = PunctualLight::Type::Spot;
    d.position = {0, 1, 0};
    d.direction = {0, -2, 0};  // not unit: the light normalises it
    d.intensity = 5.0f;
    d.inner_cone_rad = inner;
    d.outer_cone_rad = outer;
    const SpotLight l(d);
    EXPECT_NEAR(measured_intensity_flux(l, d.position), l.power(), 2e-3 * l.power()) << inner << " " << outer;
    // Between the flux of the inner and of the outer cone at full intensity.
    EXPECT_GT(l.power(), 2 * kPi * 5.0 * (1 - std::cos(inner)));
    EXPECT_LT(l.power(), 2 * kPi * 5.0 * (1 - std::cos(outer)));
  }
}

TEST(LightPower, DirectionalLightThroughTheSceneDisc) {
  PunctualLight d;
  d.type = PunctualLight::Type::Directional;
  d.direction = {0, 0, -3};
  d.intensity = 2.0f;
  const DirectionalLight l(d);
  const auto s = l.sample(1.0f);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->wi.z, 1.0f, 1e-6f);
  const float r = 0.7f;
  // Irradiance E on a disc facing the light, times its area.
  EXPECT_NEAR(l.power(r), kPi * r * r * luminance(s->radiance), 1e-5 * l.power(r));
}

TEST(LightPower, EnvironmentIsTheIrradianceOfOneSideOfTheSceneDisc) {
  const Environment env(EnvironmentDesc{EnvironmentDesc::Type::Constant, {0.5f, 0.6f, 0.7f}, 2.0f, "", 0});
  const EnvironmentLight l(env);
  // E = integral of L cos over the hemisphere above a disc (normal +Z), from the light's own samples.
  double e = 0;
  const int n = 1 << 18;
  for (int i = 0; i < n; ++i) {
    const Imath::V2f u((i + 0.5f) / n, std::fmod(i * 0.6180339887f, 1.0f));
    const auto s = l.sample(u, 1.0f);
    ASSERT_TRUE(s);
    if (s->wi.z > 0) e += luminance(s->radiance) * s->wi.z / s->pdf;
  }
  e /= n;
  const float r = 0.4f;
  EXPECT_NEAR(l.power(r), kPi * r * r * e, 3e-3 * l.power(r));
}

// The flux through a sphere around an emissive quad, from the quad's light samples (irradiance at each
// sphere point, the normal pointing inward), equals the two triangles' powers.
TEST(LightPower, TriangleLightsCarryTheQuadsFlux) {
  for (const bool two_sided : {false, true}) {
    SceneGeometry g;
    AreaLightDesc quad = testing::area_light({0, 0, 0}, {0, 0, 1}, {0.3f, 0.2f}, 4.0f);
    quad.two_sided = two_sided;
    const int inst = append_area_light(g, quad);
    EmbreeDevice device;
    TracingScene scene(device, g);
    scene.set_instance_transforms({{g.instances[inst].offset}});
    TriangleLight t0(inst, 0), t1(inst, 1);
    t0.update(scene);
    t1.update(scene);
    const double power = t0.power(scene) + t1.power(scene);
    const double area = 0.3 * 0.2, radiance = luminance(quad.color) * 4.0;
    EXPECT_NEAR(power, kPi * radiance * area * (two_sided ? 2 : 1), 1e-4 * power);

    const float radius = 1.5f;
    const std::vector<V3f> points = sphere_points(4000);
    double flux = 0;
    for (const V3f& d : points) {
      const V3f p = d * radius, inward = -d;
      double e = 0;
      constexpr int kSamples = 64;
      for (int k = 0; k < kSamples; ++k) {
        const Imath::V2f u((k % 8 + 0.5f) / 8, (k / 8 + 0.5f) / 8);
        for (const TriangleLight* t : {&t0, &t1}) {
          const auto s = t->sample(scene, p, u, 0.5f, 1.0f);
          if (s && s->wi.dot(inward) > 0) e += luminance(s->radiance) * s->wi.dot(inward) / s->pdf;
        }
      }
      flux += e / kSamples;
    }
    flux *= 4 * kPi * radius * radius / points.size();
    EXPECT_NEAR(flux, power, 0.01 * power) << (two_sided ? "two-sided" : "one-sided");
  }
}

}  // namespace
}  // namespace gt::render
