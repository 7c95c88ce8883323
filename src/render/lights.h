// The scene's light sources and their sampling for next-event estimation: KHR_lights_punctual point,
// spot (glTF smooth cone falloff and range window) and directional lights, emissive triangles of any
// instance (area lights: by solid angle where a triangle subtends a usable one, else uniformly by area, at
// the ray time), and the environment. One light is
// picked per shading point by a power-proportional distribution (pbrt-v4 PowerLightSampler).
// Photometric glTF units are used as scene-linear radiometric values: 1 cd -> radiant intensity 1,
// 1 lux -> irradiance 1 (as glTF viewers do); emission is radiance.
#pragma once

#include "render/distribution.h"
#include "render/embree_scene.h"
#include "render/environment.h"
#include "render/light_desc.h"
#include "render/scene_geometry.h"

#include <Imath/ImathVec.h>

#include <string>
#include <vector>

namespace gt::render {

struct LightSample {
  Imath::V3f wi{0, 0, 1};   // unit, from the shading point toward the light
  float distance = 0.0f;    // to the light point (infinity for distant lights)
  Imath::V3f radiance{0, 0, 0};  // incident radiance (delta lights: intensity / d^2, irradiance)
  float pdf = 0.0f;         // solid-angle pdf including light selection; delta lights: selection pmf
  bool delta = false;
};

class LightSet {
 public:
  LightSet(const TracingScene& scene, const std::vector<PunctualLight>& punctual, const Environment& environment);
  // Recomputes emitter areas and the selection distribution; call after the scene's transforms change.
  void update();

  bool empty() const { return count_ == 0; }
  // One light picked by power from one 2-D point: u.x picks the light and, rescaled within the light's
  // share, becomes the first coordinate of the point on it (as Cycles does), keeping each light's samples
  // stratified.
  bool sample(const Imath::V3f& p, const Imath::V2f& u, float time, LightSample& out) const;

  // Light splitting (Arnold's "sample every light"; Cycles 2.x branched path tracing): with few lights,
  // next-event estimation can take one sample of every light group -- each punctual light, each emissive
  // instance (a triangle of it picked by power), an environment map -- instead of picking one light. That
  // removes the selection noise, which on a flat wall lit by two lights is most of the direct-light noise:
  // at 16 spp the stratified pick gives a light 7 or 8 samples, a 9% swing. 0 when there are more groups
  // than kMaxSplitGroups (then pick one light).
  static constexpr int kMaxSplitGroups = 8;
  int split_groups() const { return static_cast<int>(groups_.size()) <= kMaxSplitGroups ? static_cast<int>(groups_.size()) : 0; }
  // One sample of light group g (out.pdf without any selection between groups).
  bool sample_group(int g, const Imath::V3f& p, const Imath::V2f& u, float time, LightSample& out) const;

  // Is triangle prim of instance inst an emitter? (its mesh has an emissive material)
  bool is_emitter(int inst) const { return tri_base_[inst] >= 0; }
  // Radiance emitted toward wo (unit, away from the surface) from a surface point of an emitter instance.
  Imath::V3f emitted(int inst, const SurfacePoint& sp, const Imath::V3f& wo) const;
  // Solid-angle pdf with which sample() (split: sample_group()) from point `from` at ray time `time`
  // would have chosen this emitter point.
  float pdf_emitter(int inst, unsigned prim, const Imath::V3f& from, const SurfacePoint& sp, float time,
                    bool split = false) const;
  // Solid-angle pdf with which sample() (split: sample_group()) would have chosen direction dir toward
  // the environment.
  float pdf_environment(const Imath::V3f& dir, bool split = false) const;

 private:
  // Light k, chosen with probability pmf, sampled at u from point p.
  bool sample_chosen(int k, float pmf, const Imath::V3f& p, const Imath::V2f& u, float time, LightSample& out) const;
  const TracingScene& scene_;
  std::vector<PunctualLight> punctual_;
  const Environment& environment_;
  std::vector<int> tri_base_;              // per instance: first light index of its triangles, -1 none
  std::vector<int> tri_instance_;          // per triangle light
  std::vector<unsigned> tri_prim_;
  int tri_begin_ = 0, tri_end_ = 0, env_index_ = -1, count_ = 0;
  float scene_radius_ = 1.0f;
  Distribution1D select_;
  struct Group {
    int first = 0, end = 0;  // light indices [first, end)
    Distribution1D within;   // by power among them
  };
  std::vector<Group> groups_;
  std::vector<int> inst_group_;  // per instance: its group, -1 if not an emitter
  bool env_split_ = false;       // the environment is a split group (an environment map)
  // World-space triangle lights of still, untextured emitters, refreshed by update(): a light sample then
  // needs no transform and no surface_point() call.
  struct WorldTriangle {
    Imath::V3f v[3];
    Imath::V3f ng{0, 0, 1};  // unit, by winding
    float area = 0;
    bool valid = false;
  };
  std::vector<WorldTriangle> world_tri_;  // per triangle light
  // Vertices of triangle light k (cached or transformed at `time`).
  void light_vertices(int k, float time, Imath::V3f v[3]) const;
};

}  // namespace gt::render
