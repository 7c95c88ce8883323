// Unidirectional path tracing with next-event estimation and multiple importance sampling (power
// heuristic, Veach 1997 chapter 9; pbrt-v4 PathIntegrator, section 13.4): one light sample (of every light group)
// and one BSDF sample per vertex, n BSDF samples at the camera vertex with RenderSettings::indirect_samples,
// Russian roulette on throughput after rr_start_depth, optional clamp of indirect light.
// A constant sky with no other light gets a second, cosine-distributed sample per vertex (environment_nee), and
// RenderSettings::sky_samples of them at the camera vertex (at most kSkySamplesAfterCamera at the next).
#pragma once

#include "render/bsdf.h"
#include "render/embree_scene.h"
#include "render/environment.h"
#include "render/lights.h"
#include "render/render_settings.h"
#include "render/sampler.h"

#include <Imath/ImathVec.h>

#include <cstdint>
#include <vector>

namespace gt::render {

struct PathResult {
  Imath::V3f radiance{0, 0, 0};
  bool hit = false;            // the camera ray hit (camera-visible) geometry
  Imath::V3f normal{0, 0, 0};  // first hit: world shading normal
  Imath::V3f albedo{0, 0, 0};  // first hit: Bsdf::albedo()
  float depth = 0.0f;          // first hit: distance along the camera forward axis
  uint32_t bone_id = 0;        // first hit: 1 + joint, 0 static
  uint32_t instance = 0;       // first hit: the instance (0 if no hit)
  uint32_t rays = 0;           // rays traced for this path (camera, extension, shadow)
};

struct InstanceFlags {
  bool camera_visible = true;     // false: camera rays pass through (studio lights)
  bool terminates_paths = false;  // pure emitters: paths end after taking their emission
};

class PathIntegrator {
 public:
  PathIntegrator(const TracingScene& scene, const LightSet& lights, const Environment& environment,
                 const std::vector<InstanceFlags>& flags, const RenderSettings& settings);

  // Traces one camera path. time in [0, 1] over the shutter; forward = camera view axis (for depth).
  PathResult trace(const Imath::V3f& origin, const Imath::V3f& dir, float time, PixelSampler& sampler,
                   const Imath::V3f& forward) const;

 private:
  // Next-event estimation at vertex sp: one light picked by power, or one sample of every light group
  // (split_groups > 0; group gi > 0 draws its pair at dimension group_base + gi). Adds
  // weight * f * Le * (mis * scale / pdf) to L, clamped (RenderSettings::clamp) if clamp.
  void next_event(const Bsdf& bsdf, const SurfacePoint& sp, const Imath::V3f& weight, float scale, bool clamp,
                  const Imath::V2f& u_light, uint32_t group_base, int split_groups, float time, PixelSampler& sampler,
                  Imath::V3f& L, uint32_t& rays) const;
  // The emission a BSDF sample (pdf bsdf_pdf) finds, MIS-weighted against light sampling, times
  // beta * scale, clamped: from the environment (the ray escaped along dir) or from emitter inst at p,
  // seen from `from`.
  // env_nee_pdf: the density (times the count environment_nee() used there: environment_nee_weight_, or sky_count_
  // at the first two vertices) with which environment_nee() at the vertex the ray left could have drawn dir; 0
  // where it ran not.
  Imath::V3f escaped_emission(const Imath::V3f& dir, const Imath::V3f& beta, float bsdf_pdf, float scale, bool split,
                              float env_nee_pdf = 0.0f) const;
  // A constant environment with no other light (environment_nee_weight_ > 0): one cosine-distributed sample of the
  // sky about the geometric normal ng per vertex, from the vertex's light pair (unused: there is no light to pick),
  // combined with the BSDF sample's escapes by the balance heuristic with counts `count` : 1 (count =
  // environment_nee_weight_; at the first two vertices sky_count_ over their RenderSettings::sky_samples samples).
  // Adds share * weight * f * Le * (mis * scale / pdf) to L, the part before `share` clamped (RenderSettings::clamp)
  // if clamp: each of K samples (share 1 / K) is bounded as the one sample of K = 1 is, so their sum per path sample
  // stays below the limit (clamping the 1 / K shares would let it reach K times the limit). A clamp's bias depends on
  // the estimator's weights, so K = 4 and K = 1 still converge to different clamped images (dark-sky test scene,
  // clamp 0.1: 0.313 and 0.290; unclamped both 0.314).
  // n (1..16) samples from the points u[0..n), their shadow rays traced together (TracingScene::occluded_many).
  void environment_nee(const Bsdf& bsdf, const SurfacePoint& sp, const Imath::V3f& ng, const Imath::V3f& weight,
                       float scale, bool clamp, const Imath::V2f* u, int n, float time, float count, float share,
                       Imath::V3f& L, uint32_t& rays) const;
  // The MIS partner's density count * cos / pi of wi for escaped_emission (0 below the surface).
  static float environment_nee_pdf(const Imath::V3f& ng, const Imath::V3f& wi, float count);
  Imath::V3f emitter_emission(int inst, unsigned prim, const SurfacePoint& p, const Imath::V3f& wo,
                              const Imath::V3f& from, const Imath::V3f& from_ng, const Imath::V3f& beta, float bsdf_pdf,
                              float scale, float time, bool split) const;
  // Direct light (NEE and BSDF-sampled emission, MIS-weighted) at an extra walk's exit, weight w.
  void exit_direct(int inst, const SurfacePoint& exit, const Imath::V3f& w, uint32_t dim, int split_groups, float time,
                   PixelSampler& sampler, Imath::V3f& L, uint32_t& rays) const;

  struct PathState;
  // Follows the path in st from its next ray (or walk exit) to its end, adding its light to st.L; a camera
  // vertex may split (RenderSettings::indirect_samples), the split-off paths followed by recursion.
  void extend(PathState& st, const Imath::V3f& origin, float time, PixelSampler& sampler, const Imath::V3f& forward,
              PathResult& result) const;
  // From vertex sp along BSDF sample bs (beta already multiplied by its weight): the MIS state for the emission
  // the next ray finds, the next depth, Russian roulette (false: the path ends) and the next ray.
  bool advance(PathState& st, const SurfacePoint& sp, const Bsdf& bsdf, const Imath::V3f& ng, const BsdfSample& bs,
               float nee_count, uint32_t rr_dimension, PixelSampler& sampler) const;

  const TracingScene& scene_;
  const LightSet& lights_;
  const Environment& environment_;
  const std::vector<InstanceFlags>& flags_;
  const RenderSettings& settings_;
  // The sample count a of environment_nee() against the BSDF sample's one (0: off); sky_count_: the total count
  // of the sky samples at each of the first two vertices, sky_samples_[0] at the camera vertex and
  // sky_samples_[1] at the next (RenderSettings::sky_samples). See the constructor.
  float environment_nee_weight_ = 0.0f;
  float sky_count_ = 0.0f;
  int sky_samples_[2] = {1, 1};
  int indirect_samples_ = 1;  // RenderSettings::indirect_samples, 1..kMaxIndirectSamples
};

// The area-weighted mean luminance of the base colour factors of the scene's non-emitting surfaces (textures not
// read), from every instance's triangles in its mesh-local frame times its offset: the estimate of how bright
// the surfaces that hide a constant sky are, relative to it, that sets PathIntegrator's environment NEE weight.
float scene_mean_albedo(const SceneGeometry& g);

}  // namespace gt::render
