// One type per kind of light (pbrt-v4 chapter 12): point, spot and directional lights (KHR_lights_punctual
// photometric units read as radiometric, 1 cd -> radiant intensity 1, 1 lux -> irradiance 1, as glTF
// viewers do), an emissive triangle of a mesh instance (an area light: sampled by solid angle where it
// subtends a usable one, Arvo 1995, else uniformly by area, at the ray time), and the environment. Each
// has its own power (for selection by power) and sample; LightSet (render/lights.h) holds them in a
// std::variant and chooses among them.
#pragma once

#include "render/embree_scene.h"
#include "render/environment.h"
#include "render/scene_geometry.h"
#include "render/spherical_rectangle.h"

#include <Imath/ImathVec.h>

#include <optional>
#include <variant>

namespace gt::render {

struct LightSample {
  Imath::V3f wi{0, 0, 1};        // unit, from the shading point toward the light
  float distance = 0.0f;         // to the light point (infinity for distant lights)
  Imath::V3f radiance{0, 0, 0};  // incident radiance (delta lights: intensity / d^2, irradiance)
  float pdf = 0.0f;              // solid-angle pdf times the selection pmf; delta lights: the pmf
  bool delta = false;
};

// Every light's sample() takes the probability `pmf` with which it was chosen and folds it into the pdf,
// in the order of operations each estimator needs (so the result does not depend on the caller).

class PointLight {
 public:
  explicit PointLight(const PunctualLight& desc) : desc_(desc) {}
  // Radiant flux: 4 pi I.
  float power() const;
  std::optional<LightSample> sample(const Imath::V3f& p, float pmf) const;

 private:
  PunctualLight desc_;
};

// glTF's smooth cone: intensity I inside the inner cone, falling as t^2 with t linear in cos(angle) from
// the inner to the outer cone (KHR_lights_punctual's reference implementation).
class SpotLight {
 public:
  explicit SpotLight(const PunctualLight& desc);
  // Radiant flux: the integral of I t^2 over the sphere, 2 pi I ((1 - cos_inner) + (cos_inner - cos_outer) / 3).
  float power() const;
  std::optional<LightSample> sample(const Imath::V3f& p, float pmf) const;

 private:
  PunctualLight desc_;
};

class DirectionalLight {
 public:
  explicit DirectionalLight(const PunctualLight& desc);
  // Flux through a disc of the scene's radius facing the light: pi r^2 E.
  float power(float scene_radius) const;
  std::optional<LightSample> sample(float pmf) const;

 private:
  PunctualLight desc_;
};

// Triangle `prim` of an emissive mesh instance. Reads the scene for its vertices (at the ray time) and
// emission; a still, untextured emitter caches its world-space triangle per frame (update()).
class TriangleLight {
 public:
  TriangleLight(int instance, unsigned prim) : instance_(instance), prim_(prim) {}
  int instance() const { return instance_; }
  unsigned prim() const { return prim_; }
  // Refreshes the world-space cache after the scene's transforms changed.
  void update(const TracingScene& scene);
  // Radiant exitance times area at the middle of the shutter: pi L A (twice for a two-sided emitter).
  float power(const TracingScene& scene) const;
  std::optional<LightSample> sample(const TracingScene& scene, const Imath::V3f& p, const Imath::V2f& u, float time,
                                    float pmf) const;
  // The solid-angle pdf (times pmf) with which sample() from `from` would have chosen the point sp.
  float pdf(const TracingScene& scene, const Imath::V3f& from, const SurfacePoint& sp, float time, float pmf) const;

  // Radiance emitted toward wo (unit, away from the surface) at a surface point of an emissive instance.
  static Imath::V3f emitted(const TracingScene& scene, int instance, const SurfacePoint& sp, const Imath::V3f& wo);

 private:
  void vertices(const TracingScene& scene, float time, Imath::V3f v[3]) const;
  int instance_;
  unsigned prim_;
  // World-space triangle of a still, untextured emitter: a light sample then needs no transform and no
  // surface_point() call.
  Imath::V3f world_[3];
  Imath::V3f world_ng_{0, 0, 1};  // unit, by winding
  float world_area_ = 0;
  bool world_valid_ = false;
  bool one_sided_ = false;  // emits toward +world_ng_ only (set with world_valid_)
  Imath::V3f radiance_{0, 0, 0};  // emissive factor times strength (set with world_valid_)
};

// An emissive quad (two triangles sharing a diagonal, forming a rectangle: area lights, the studio rig's
// lights, quads in glTF files) of a still, untextured emitter, sampled as one light: in solid angle
// (render/spherical_rectangle.h), warped by the receiver's cosines toward the corners where a normal is given,
// where usable, else uniformly by area.
class RectangleLight {
 public:
  RectangleLight(int instance) : instance_(instance) {}
  int instance() const { return instance_; }
  // Is mesh `mesh` a rectangle in its own space (4 vertices, indices {a, b, c, a, c, d})?
  static bool is_rectangle(const Mesh& mesh);
  // The world corner and edges after the scene's transforms changed (a shear makes it a parallelogram:
  // then area sampling).
  void update(const TracingScene& scene);
  float power(const TracingScene& scene) const;
  // n: the receiving surface's geometric normal, or 0 for none. With a normal, a point that sees the whole
  // rectangle below its tangent plane gets no sample (pdf 0), and the solid-angle sample is warped toward the
  // corners of larger cos theta by the bilinear density of the four corners' cosines (pbrt-v4's practice): the
  // receiver's cosine, which uniform solid-angle sampling leaves in the estimate, mostly cancels.
  std::optional<LightSample> sample(const TracingScene& scene, const Imath::V3f& p, const Imath::V3f& n,
                                    const Imath::V2f& u, float pmf) const;
  float pdf(const Imath::V3f& from, const Imath::V3f& n, const SurfacePoint& sp, float pmf) const;

 private:
  // The rectangle seen from p (receiver normal n, or 0): its set-up and, with a normal and a usable set-up, the
  // warp's corner weights. False where sample() gives no sample (behind a one-sided emitter, wholly below the
  // tangent plane). sample() and pdf() both start here, so that they agree by construction.
  struct View {
    SphericalRectangle sr;
    bool warp = false;
    float w[4] = {1, 1, 1, 1};
  };
  bool view(const Imath::V3f& p, const Imath::V3f& n, View& v) const;
  static constexpr float kMinCornerWeight = 0.01f;
  int instance_;
  Imath::V3f corner_{0, 0, 0}, ex_{1, 0, 0}, ey_{0, 1, 0};
  Imath::V3f ng_{0, 0, 1};  // unit, by the first triangle's winding
  float area_ = 0;
  bool rectangular_ = false;  // edges perpendicular in world space
  bool one_sided_ = false;    // emits toward +ng_ only
  Imath::V3f radiance_{0, 0, 0};  // the material's emissive factor times strength (never textured)
};

// The environment (constant or a lat-long map) as a light: a map importance-sampled by its luminance, a
// constant one uniformly over the sphere (render/environment.h). LightSet uses it for maps only.
class EnvironmentLight {
 public:
  // part: -1 the whole map, else one of its Environment::parts() (a sun and the rest, sampled as two lights).
  explicit EnvironmentLight(const Environment& environment, int part = -1) : env_(&environment), part_(part) {}
  // Irradiance pi L on a disc of the scene's radius (one side), pi^2 r^2 L, not pbrt's full-sphere
  // 4 pi^2 r^2 L: in studio scenes most of the environment is hidden by the backdrop, and this only
  // steers variance.
  float power(float scene_radius) const;
  std::optional<LightSample> sample(const Imath::V2f& u, float pmf) const;
  float pdf(const Imath::V3f& dir) const;

 private:
  const Environment* env_;
  int part_ = -1;
};

using Light = std::variant<PointLight, SpotLight, DirectionalLight, TriangleLight, RectangleLight, EnvironmentLight>;

// The light for a punctual description.
Light make_punctual_light(const PunctualLight& desc);

}  // namespace gt::render
