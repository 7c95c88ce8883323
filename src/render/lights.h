// The scene's lights for next-event estimation: every punctual light, every triangle of every emissive
// instance and the environment, each a Light (render/light_types.h, one type per kind behind a
// std::variant). One light is picked per shading point by a power-proportional distribution (pbrt-v4
// PowerLightSampler), or every light group is sampled once (light splitting).
#pragma once

#include "render/distribution.h"
#include "render/embree_scene.h"
#include "render/environment.h"
#include "render/light_types.h"
#include "render/scene_geometry.h"

#include <Imath/ImathVec.h>

#include <optional>
#include <vector>

namespace gt::render {

class LightSet {
 public:
  LightSet(const TracingScene& scene, const std::vector<PunctualLight>& punctual, const Environment& environment);
  // Recomputes emitter areas, cached world triangles and the selection distribution; call after the
  // scene's transforms change.
  void update();

  bool empty() const { return lights_.empty(); }
  // One light picked by power from one 2-D point: u.x picks the light and, rescaled within the light's
  // share, becomes the first coordinate of the point on it (as Cycles does), keeping each light's samples
  // stratified.
  // n: the receiver's geometric normal (0: none), which rectangle lights use (RectangleLight::sample); pass the
  // same to pdf_emitter() for the BSDF's MIS weights.
  std::optional<LightSample> sample(const Imath::V3f& p, const Imath::V2f& u, float time,
                                    const Imath::V3f& n = Imath::V3f(0.0f)) const;

  // Light splitting (Arnold's "sample every light"; Cycles 2.x branched path tracing): with few lights,
  // next-event estimation can take one sample of every light group -- each punctual light, each emissive
  // instance (a triangle of it picked by power), an environment map -- instead of picking one light. That
  // removes the selection noise, which on a flat wall lit by two lights is most of the direct-light noise:
  // at 16 spp the stratified pick gives a light 7 or 8 samples, a 9% swing. 0 when there are more groups
  // than kMaxSplitGroups (then pick one light).
  static constexpr int kMaxSplitGroups = 8;
  int split_groups() const {
    return static_cast<int>(groups_.size()) <= kMaxSplitGroups ? static_cast<int>(groups_.size()) : 0;
  }
  // One sample of light group g (its pdf without any selection between groups).
  std::optional<LightSample> sample_group(int g, const Imath::V3f& p, const Imath::V2f& u, float time,
                                          const Imath::V3f& n = Imath::V3f(0.0f)) const;

  // Is instance inst an emitter? (its mesh has an emissive material)
  bool is_emitter(int inst) const { return tri_base_[inst] >= 0; }
  // Radiance emitted toward wo (unit, away from the surface) from a surface point of an emitter instance.
  Imath::V3f emitted(int inst, const SurfacePoint& sp, const Imath::V3f& wo) const;
  // Solid-angle pdf with which sample() (split: sample_group()) from point `from` (geometric normal n, as
  // passed to sample()) at ray time `time` would have chosen this emitter point.
  float pdf_emitter(int inst, unsigned prim, const Imath::V3f& from, const SurfacePoint& sp, float time,
                    bool split = false, const Imath::V3f& n = Imath::V3f(0.0f)) const;
  // Solid-angle pdf with which sample() (split: sample_group()) would have chosen direction dir toward
  // the environment (0 for a constant environment: BSDF sampling alone finds it).
  float pdf_environment(const Imath::V3f& dir, bool split = false) const;
  // pdf_environment(dir, split) = environment_pdf_scale(split) * Environment::pdf(dir) (0 when the
  // environment is not a sampled light).
  float environment_pdf_scale(bool split = false) const;
  // The map is two lights (Environment::parts() == 2): use pdf_environment, not environment_pdf_scale.
  bool environment_split() const { return env_parts_ == 2; }

 private:
  // Light k, chosen with probability pmf, sampled at u from point p.
  std::optional<LightSample> sample_chosen(int k, float pmf, const Imath::V3f& p, const Imath::V2f& u,
                                           float time, const Imath::V3f& n) const;
  float power(const Light& light) const;

  const TracingScene& scene_;
  const Environment& environment_;
  std::vector<Light> lights_;  // punctual lights, then triangle lights (by instance), then the environment
  std::vector<int> tri_base_;  // per instance: index of its first triangle light (or its rectangle), -1 none
  std::vector<char> rect_;     // per instance: lit by one RectangleLight instead of triangle lights
  int env_index_ = -1;
  int env_parts_ = 1;  // 2: the map's bright part is light env_index_, the rest env_index_ + 1
  float scene_radius_ = 1.0f;
  Distribution1D select_;
  struct Group {
    int first = 0, end = 0;  // light indices [first, end)
    Distribution1D within;   // by power among them
  };
  std::vector<Group> groups_;
  std::vector<int> inst_group_;  // per instance: its group, -1 if not an emitter
};

}  // namespace gt::render
