// Path tracing kernel (pbrt-v4 section 13.4 PathIntegrator::Li), single precision, no allocation.
#include "render/integrator.h"

#include "common/math.h"

#include "render/bsdf.h"
#include "render/material.h"
#include "render/subsurface.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>

namespace gt::render {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

inline float power_heuristic(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return (a2 + b2) > 0 ? a2 / (a2 + b2) : 0.0f;
}

inline float max_component(const Imath::V3f& v) { return std::max(v.x, std::max(v.y, v.z)); }

inline Imath::V3f clamped(const Imath::V3f& c, float limit) {
  if (limit <= 0) return c;
  const float m = max_component(c);
  return m > limit ? c * (limit / m) : c;
}

// Offset along the geometric normal toward the side of `dir`, scaled with the coordinate magnitude.
inline Imath::V3f offset_origin(const Imath::V3f& p, const Imath::V3f& ng, const Imath::V3f& dir) {
  const float mag = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0f});
  const float eps = 2e-5f * mag;
  return ng.dot(dir) >= 0 ? p + ng * eps : p - ng * eps;
}

const Material& material_of(const SceneGeometry& g, int inst) {
  static const Material kDefault{};
  const int m = g.meshes[g.instances[inst].mesh].material;
  return (m >= 0 && m < static_cast<int>(g.materials.size())) ? g.materials[m] : kDefault;
}

// Sampler pairs of the walk that starts at path depth `depth`: past every vertex's pairs and the split
// light groups' (integrator.h), one block of WalkLimits::kMaxSteps steps per depth.
// The exit vertices' pairs (NEE, BSDF, roulette and split light groups, laid out as the surface
// vertices' from 3), below the walks'.
constexpr uint32_t kExitDimension = 1u << 19;

inline uint32_t walk_dimension(int depth) {
  constexpr uint32_t kBlock = WalkLimits::kPairsPerStep * WalkLimits::kMaxSteps;
  return (1u << 20) + static_cast<uint32_t>(depth) * kBlock;
}

// Split walks (WalkLimits::kCameraWalks): the extra walks' pairs from kSplitWalkDimension, one block of
// WalkLimits::kMaxSteps steps each (above every depth's walk block for max_depth < 341), and their exits'
// pairs (light, BSDF, split light groups: kSplitExitPairs per extra walk) from kSplitExitDimension.
constexpr uint32_t kSplitWalkDimension = 1u << 21;
constexpr uint32_t kSplitExitDimension = 1u << 18;
constexpr uint32_t kSplitExitPairs = 2 + LightSet::kMaxSplitGroups;

float mis_bsdf_hit(SamplingStrategy strategy, float bsdf_pdf, float light_pdf) {
  switch (strategy) {
    case SamplingStrategy::LightsOnly:
      return light_pdf > 0 ? 0.0f : 1.0f;
    case SamplingStrategy::BsdfOnly:
      return 1.0f;
    default:
      return power_heuristic(bsdf_pdf, light_pdf);
  }
}

}  // namespace

void PathIntegrator::next_event(const Bsdf& bsdf, const SurfacePoint& sp, const Imath::V3f& weight, float scale,
                                bool clamp, const Imath::V2f& u_light, uint32_t group_base, int split_groups, float time,
                                PixelSampler& sampler, Imath::V3f& L, uint32_t& rays) const {
  // The receiver's normal steers rectangle lights' samples (RectangleLight::sample); emitter_emission passes the
  // same normal (prev_ng) for the MIS weight of a BSDF ray that hits the light.
  const Imath::V3f& wn = bsdf.geometric_normal();
  auto add = [&](const LightSample& ls) {
    if (!ls.delta && settings_.strategy == SamplingStrategy::BsdfOnly) return;
    float bsdf_pdf;
    const Imath::V3f f = bsdf.eval(ls.wi, bsdf_pdf);
    if (!(f.x > 0 || f.y > 0 || f.z > 0)) return;
    const float tfar = std::isinf(ls.distance) ? kInf : ls.distance * (1.0f - 1e-4f);
    const bool blocked = scene_.occluded(Ray{offset_origin(sp.p, sp.ng, ls.wi), ls.wi, 0.0f, tfar, time});
    ++rays;
    if (blocked) return;
    const float w =
        (ls.delta || settings_.strategy == SamplingStrategy::LightsOnly) ? 1.0f : power_heuristic(ls.pdf, bsdf_pdf);
    const Imath::V3f c = weight * f * ls.radiance * (w * scale / ls.pdf);
    L += clamp ? clamped(c, settings_.clamp) : c;
  };
  if (split_groups > 0) {
    for (int gi = 0; gi < split_groups; ++gi) {
      Imath::V2f u = u_light;
      if (gi > 0) {
        sampler.set_dimension(group_base + static_cast<uint32_t>(gi));
        u = sampler.next_2d();
      }
      if (const std::optional<LightSample> ls = lights_.sample_group(gi, sp.p, u, time, wn))
        add(*ls);
    }
  } else if (const std::optional<LightSample> ls = lights_.sample(sp.p, u_light, time, wn)) {
    add(*ls);
  }
}

float PathIntegrator::environment_nee_pdf(const Imath::V3f& ng, const Imath::V3f& wi, float count) {
  return count > 0.0f ? count * std::max(0.0f, wi.dot(ng)) / kPiF : 0.0f;
}

void PathIntegrator::environment_nee(const Bsdf& bsdf, const SurfacePoint& sp, const Imath::V3f& ng,
                                     const Imath::V3f& weight, float scale, bool clamp, const Imath::V2f* u, int n,
                                     float time, float count, float share, Imath::V3f& L, uint32_t& rays) const {
  assert(n >= 1 && n <= 16);
  // Cosine-weighted about ng.
  Imath::V3f t, bt;
  orthonormal_basis(ng, t, bt);
  Ray shadow[16];
  float cos_i[16];
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const Imath::V3f l = cosine_local(u[k]);
    const Imath::V3f wi = (l.x * t + l.y * bt + l.z * ng).normalized();
    const float c = wi.dot(ng);
    if (!(c > 0.0f)) continue;
    shadow[m] = Ray{offset_origin(sp.p, sp.ng, wi), wi, 0.0f, kInf, time};
    cos_i[m++] = c;
  }
  if (m == 0) return;
  // Visibility first: a third to a half of the sky samples are hidden on the presets, and the ray costs less
  // than the layered BSDF's evaluation it saves (f is 0 only below the shading normal, rare for a cosine sample).
  bool blocked[16];
  scene_.occluded_many(shadow, m, blocked);  // one ray alone as occluded()
  rays += static_cast<uint32_t>(m);
  for (int k = 0; k < m; ++k) {
    if (blocked[k]) continue;
    const Imath::V3f& wi = shadow[k].dir;
    float bsdf_pdf;
    const Imath::V3f f = bsdf.eval(wi, bsdf_pdf);
    if (!(f.x > 0 || f.y > 0 || f.z > 0)) continue;
    const float pdf = cos_i[k] / kPiF, light_pdf = count * pdf;
    const float w = light_pdf / (light_pdf + bsdf_pdf);  // balance heuristic, counts a : 1
    const Imath::V3f c = weight * f * environment_.eval(wi) * (w * scale / pdf);
    L += share * (clamp ? clamped(c, settings_.clamp) : c);
  }
}

Imath::V3f PathIntegrator::escaped_emission(const Imath::V3f& dir, const Imath::V3f& beta, float bsdf_pdf, float scale,
                                            bool split, float env_nee_pdf) const {
  float env_pdf;
  const Imath::V3f Le = environment_.eval(dir, env_pdf);
  if (!(Le.x > 0 || Le.y > 0 || Le.z > 0)) return Imath::V3f(0, 0, 0);
  if (env_nee_pdf > 0.0f) return clamped(beta * Le * (bsdf_pdf / (bsdf_pdf + env_nee_pdf) * scale), settings_.clamp);
  const float light_pdf = lights_.environment_split() ? lights_.pdf_environment(dir, split)
                                                      : lights_.environment_pdf_scale(split) * env_pdf;
  const float w = mis_bsdf_hit(settings_.strategy, bsdf_pdf, light_pdf);
  return clamped(beta * Le * (w * scale), settings_.clamp);
}

Imath::V3f PathIntegrator::emitter_emission(int inst, unsigned prim, const SurfacePoint& p, const Imath::V3f& wo,
                                            const Imath::V3f& from, const Imath::V3f& from_ng, const Imath::V3f& beta,
                                            float bsdf_pdf, float scale, float time, bool split) const {
  const Imath::V3f Le = lights_.emitted(inst, p, wo);
  if (!(Le.x > 0 || Le.y > 0 || Le.z > 0)) return Imath::V3f(0, 0, 0);
  const float w =
      mis_bsdf_hit(settings_.strategy, bsdf_pdf, lights_.pdf_emitter(inst, prim, from, p, time, split, from_ng));
  return clamped(beta * Le * (w * scale), settings_.clamp);
}

void PathIntegrator::exit_direct(int inst, const SurfacePoint& xp, const Imath::V3f& w, uint32_t dim, int split_groups,
                                 float time, PixelSampler& sampler, Imath::V3f& L, uint32_t& rays) const {
  const SceneGeometry& g = scene_.geometry();
  SurfaceSample xs = evaluate_material(material_of(g, inst), g.textures, xp.uv, xp.n, xp.tangent, xp.ng, xp.ng);
  xs.layer = SurfaceSample::Layer::SubsurfaceExit;
  const Bsdf xb(xs, xp.ng);
  sampler.set_dimension(dim);
  const Imath::V2f u_light = sampler.next_2d();
  const Imath::V2f u_bsdf = sampler.next_2d();
  // Exits of camera-visible entries only (depth 0): not clamped, as the loop's depth-0 light samples.
  next_event(xb, xp, w, 1.0f, false, u_light, dim + 1, split_groups, time, sampler, L, rays);
  // The emission a BSDF sample finds (the path does not continue from here), clamped as at depth 1.
  BsdfSample bs;
  if (!xb.sample(u_bsdf, bs) || !(bs.pdf > 0)) return;
  const Imath::V3f wb = w * bs.weight;
  if (!(max_component(wb) > 0)) return;
  const std::optional<Hit> hit = scene_.intersect(Ray{offset_origin(xp.p, xp.ng, bs.wi), bs.wi, 0.0f, kInf, time}, false);
  ++rays;
  const bool split = split_groups > 0;
  if (!hit) {
    L += escaped_emission(bs.wi, wb, bs.pdf, 1.0f, split);
    return;
  }
  if (!lights_.is_emitter(hit->instance)) return;
  const SurfacePoint hp = scene_.surface_point(hit->instance, hit->prim, hit->u, hit->v, time);
  L += emitter_emission(hit->instance, hit->prim, hp, -bs.wi, xp.p, xb.geometric_normal(), wb, bs.pdf, 1.0f, time,
                        split);
}

PathIntegrator::PathIntegrator(const TracingScene& scene, const LightSet& lights, const Environment& environment,
                               const std::vector<InstanceFlags>& flags, const RenderSettings& settings)
    : scene_(scene), lights_(lights), environment_(environment), flags_(flags), settings_(settings) {
  indirect_samples_ = std::clamp(settings_.indirect_samples, 1, kMaxIndirectSamples);  // the Renderer refuses others
  // A constant sky alone is left to BSDF sampling where what hides the sky is about as bright as the sky
  // (lights.cpp), but where it is dark a second, independent look at the sky halves the variance. With the
  // two strategies' densities alike (cosine), counts a : 1 give the sky sample the weight c = a / (1 + a);
  // if a hidden direction returns rho times the sky's radiance, the variance of the sum over visibility is
  // proportional to c^2 + (1 - c - rho)^2, least at c = (1 - rho) / 2. rho: the scene's mean albedo.
  // Environment preset, 320x240, 4 spp, frames 1 and 4: rel. RMSE as authored 0.245 -> 0.17, Lambertian
  // 0.066 -> 0.049 (docs/cycles-benchmark.md).
  // At the camera vertex and the next K = sky_samples sky samples share the weight c: the variance is c^2 / K +
  // (1 - c - rho)^2, least at c = K (1 - rho) / (K + 1), (1 - rho)^2 / (K + 1) instead of (1 - rho)^2 / 2. The K
  // directions are indices K i + k of the vertex's light pair, so a pixel's K spp directions are one stratified
  // set. Environment preset frame 4, 4 spp, K = 4 at the camera vertex: rel. RMSE 0.171 -> 0.108 (0.146 with K
  // independent samples at the weight of one, the variant tried before); at the next vertex too: 0.100 for ~5%
  // more CPU (fewer paths reach it; its light reaches the pixel through one bounce).
  // More at the camera vertex pay at fewer spp: environment preset frame 4 at 1 spp with 16 (the next vertex
  // keeps 4, at the camera vertex's count c; 8 there: 3% less error for 6% more CPU; its own optimal count: 0.5%
  // more error) and 3 spp on the hand, rel. RMSE / mean rel. diff 0.119 / 0.075 for 1.57 s CPU (4 frames), where
  // 3 spp of 4 give 0.119 / 0.077 for 1.99 s. 12 instead of 16: 0.087 mean rel. diff on the backdrop instead of
  // 0.073, as 16 x 1 points form a (0, 2)-net and 12 do not.
  // Computed once a frame (a skinned surface's area changes with the pose), and not for paths that end at
  // the first hit (max_depth 0: the denoiser's feature samples sample no light).
  if (settings_.max_depth > 0 && settings_.strategy == SamplingStrategy::Mis && lights_.empty() &&
      environment_.is_constant() && !environment_.is_black()) {
    const float rho = std::clamp(scene_mean_albedo(scene_.geometry()), 0.0f, 1.0f);
    const float c = 0.5f * (1.0f - rho);
    if (c > 0.0f) {
      environment_nee_weight_ = c / (1.0f - c);
      sky_samples_[0] = std::clamp(settings_.sky_samples, 1, kMaxSkySamples);
      sky_samples_[1] = std::min(sky_samples_[0], kSkySamplesAfterCamera);
      const float k = static_cast<float>(sky_samples_[0]);
      const float ck = k * (1.0f - rho) / (k + 1.0f);  // < 1
      sky_count_ = ck / (1.0f - ck);
    }
  }
}

float scene_mean_albedo(const SceneGeometry& g) {
  double area_sum = 0.0, weighted = 0.0;
  for (const MeshInstance& inst : g.instances) {
    if (inst.mesh < 0 || inst.mesh >= static_cast<int>(g.meshes.size())) continue;
    const Mesh& mesh = g.meshes[inst.mesh];
    static const Material kDefault{};
    const Material& m =
        mesh.material >= 0 && mesh.material < static_cast<int>(g.materials.size()) ? g.materials[mesh.material] : kDefault;
    if (m.is_emissive()) continue;
    double area = 0.0;
    for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
      const uint32_t i0 = mesh.indices[k], i1 = mesh.indices[k + 1], i2 = mesh.indices[k + 2];
      if (i0 >= mesh.positions.size() || i1 >= mesh.positions.size() || i2 >= mesh.positions.size()) continue;
      Imath::V3d p[3];
      const uint32_t idx[3] = {i0, i1, i2};
      for (int j = 0; j < 3; ++j) {
        const Imath::V3f& q = mesh.positions[idx[j]];
        inst.offset.multVecMatrix(Imath::V3d(q.x, q.y, q.z), p[j]);
      }
      area += 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
    }
    const Imath::V4f& c = m.base_color_factor;
    const double rho = std::clamp(0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z, 0.0, 1.0);
    area_sum += area;
    weighted += area * rho;
  }
  return area_sum > 0.0 ? static_cast<float>(weighted / area_sum) : 0.0f;
}

// The state a path carries from vertex to vertex (PathIntegrator::extend).
struct PathIntegrator::PathState {
  Imath::V3f L{0, 0, 0}, beta{1, 1, 1};
  Imath::V3f org{0, 0, 0}, dir{0, 0, 1};
  float prev_bsdf_pdf = 0.0f, prev_env_nee_pdf = 0.0f;
  Imath::V3f prev_p{0, 0, 0}, prev_ng{0, 0, 0};  // the previous vertex and its BSDF's geometric normal
  float tnear = 0.0f;
  int passes = 0;
  int depth = 0;
  // A subsurface walk's exit: the next vertex, reached through the object instead of by a ray.
  std::optional<SurfacePoint> walk_exit;
  int walk_inst = -1;
  // Split walks (WalkLimits::kCameraWalks): the first exit's direct light (its NEE and the emission its BSDF sample
  // finds at the next vertex) counts 1 / n, the other exits' direct light the rest.
  float exit_direct_scale = 1.0f, emission_scale = 1.0f;
  // Added to every sampler dimension past the camera vertex: a split-off path's own stream (split_dimension).
  uint32_t dim_offset = 0;
  // A split camera vertex (RenderSettings::indirect_samples = n > 1): L_vertex is what the path gathered up to and
  // at that vertex; L_first its light from there to the next vertex's direct light (marked: the path got that far),
  // L_split the n - 1 split-off paths' light, which ends there (one_bounce). The path's radiance is
  // L_vertex + (L_first + L_split) / n + L (L: the main path's light after that point), or L_vertex + (L + L_split)
  // / n if it ended before.
  Imath::V3f L_vertex{0, 0, 0}, L_split{0, 0, 0}, L_first{0, 0, 0};
  int split_n = 1;
  bool one_bounce = false;
  bool marked = false;
};

namespace {
// The sampler dimensions of split-off path k >= 1 (RenderSettings::indirect_samples): every dimension of a path
// (all below 1 << 22 for max_depth <= kMaxPathDepth) moved past all of them, one block of 1 << 22 per path.
inline uint32_t split_dimension(int k) { return static_cast<uint32_t>(k) << 22; }
// Walks start at depths below max_depth (walk_dimension).
static_assert(static_cast<uint64_t>(1u << 20) +
                      static_cast<uint64_t>(kMaxPathDepth) * WalkLimits::kPairsPerStep * WalkLimits::kMaxSteps <=
                  (1u << 22),
              "the deepest walk's pairs stay below the first split-off path's");
}  // namespace

PathResult PathIntegrator::trace(const Imath::V3f& origin, const Imath::V3f& dir0, float time, PixelSampler& sampler,
                                 const Imath::V3f& forward) const {
  PathResult result;
  PathState st;
  st.org = origin;
  st.dir = dir0;
  st.prev_p = origin;
  extend(st, origin, time, sampler, forward, result);
  result.radiance = st.L;
  return result;
}

bool PathIntegrator::advance(PathState& st, const SurfacePoint& sp, const Bsdf& bsdf, const Imath::V3f& ng,
                             const BsdfSample& bs, float nee_count, uint32_t rr_dimension,
                             PixelSampler& sampler) const {
  st.prev_bsdf_pdf = bs.pdf;
  st.prev_env_nee_pdf = environment_nee_pdf(ng, bs.wi, nee_count);  // 0 when the sky sample is off
  st.prev_p = sp.p;
  st.prev_ng = bsdf.geometric_normal();
  ++st.depth;
  if (st.depth >= settings_.rr_start_depth) {
    const float q = std::min(1.0f, max_component(st.beta));
    sampler.set_dimension(rr_dimension);
    if (sampler.next_1d() >= q) return false;
    st.beta /= q;
  }
  st.org = offset_origin(sp.p, sp.ng, bs.wi);
  st.dir = bs.wi;
  return true;
}

void PathIntegrator::extend(PathState& st, const Imath::V3f& origin, float time, PixelSampler& sampler,
                            const Imath::V3f& forward, PathResult& result) const {
  const SceneGeometry& g = scene_.geometry();
  Imath::V3f& L = st.L;
  Imath::V3f& beta = st.beta;
  const int split_groups = settings_.sample_all_lights ? lights_.split_groups() : 0;
  // Every vertex samples every light group (or every vertex picks one): this sets the light pdf that
  // MIS weighs emission found by BSDF sampling against.
  const bool split = split_groups > 0;
  const uint32_t off = st.dim_offset;

  for (int& depth = st.depth;;) {
    int inst;
    unsigned prim = 0;
    SurfacePoint sp;
    SurfaceSample s;
    Imath::V3f wo;
    const bool at_exit = st.walk_exit.has_value();
    if (at_exit) {
      // The walk's exit vertex: the coat's transmission out of the object (white: the walk's weight
      // carries the colour); it sees no emission (the walk is inside) and is never a camera hit.
      inst = st.walk_inst;
      sp = *st.walk_exit;
      st.walk_exit.reset();
      wo = sp.ng;
      s = evaluate_material(material_of(g, inst), g.textures, sp.uv, sp.n, sp.tangent, sp.ng, wo);
      s.layer = SurfaceSample::Layer::SubsurfaceExit;
    } else {
      // Camera rays (depth 0, also past camera-invisible lights) are coherent, the rest are not.
      const std::optional<Hit> hit = scene_.intersect(Ray{st.org, st.dir, st.tnear, kInf, time}, depth == 0);
      ++result.rays;

      if (!hit) {
        if (depth == 0) {
          if (!settings_.transparent) L += environment_.eval(st.dir);
        } else {
          L += escaped_emission(st.dir, beta, st.prev_bsdf_pdf, st.emission_scale, split, st.prev_env_nee_pdf);
        }
        break;
      }
      inst = hit->instance;
      if (depth == 0 && !flags_[inst].camera_visible && st.passes < 8) {
        // Camera rays pass through studio lights: continue from the same origin past this hit.
        st.tnear = std::nextafter(hit->t, kInf) * 1.0001f;
        ++st.passes;
        continue;
      }
      st.tnear = 0.0f;
      prim = hit->prim;
      sp = scene_.surface_point(inst, prim, hit->u, hit->v, time);
      wo = -st.dir;

      if (lights_.is_emitter(inst)) {
        if (depth == 0) {
          const Imath::V3f Le = lights_.emitted(inst, sp, wo);
          if (Le.x > 0 || Le.y > 0 || Le.z > 0) L += Le;
        } else {
          L += emitter_emission(inst, prim, sp, wo, st.prev_p, st.prev_ng, beta, st.prev_bsdf_pdf, st.emission_scale,
                                time, split);
        }
      }
      st.emission_scale = 1.0f;
      s = evaluate_material(material_of(g, inst), g.textures, sp.uv, sp.n, sp.tangent, sp.ng, wo);
      if (depth == 0) {
        result.hit = true;
        result.normal = s.shading_normal;
        result.depth = (sp.p - origin).dot(forward);
        const int joint = scene_.hit_joint(inst, prim, hit->u, hit->v);  // skinned: the vertex's dominant joint
        result.bone_id = joint >= 0 ? static_cast<uint32_t>(joint + 1) : 0u;
        result.instance = static_cast<uint32_t>(inst);
      }
    }
    const InstanceFlags& fl = flags_[inst];
    const Material& mat = material_of(g, inst);
    const Bsdf bsdf(s, wo);
    if (depth == 0) result.albedo = bsdf.albedo();
    if (fl.terminates_paths || depth + 1 > settings_.max_depth) break;

    // Three pairs per vertex. The light and the BSDF lobe are each picked by the first coordinate of
    // their pair, which is then rescaled and reused (LightSet::sample, Bsdf::sample with one 2-D point).
    // A walk's exit vertex takes the pairs of its depth from a range of its own (exit_dimension).
    const uint32_t dim0 = (at_exit ? kExitDimension : 3u) + off;
    const uint32_t light_pair = dim0 + 3 * static_cast<uint32_t>(depth);
    sampler.set_dimension(light_pair);
    const Imath::V2f u_light = sampler.next_2d();
    Imath::V2f u_bsdf = sampler.next_2d();
    // The third pair (Russian roulette) only where roulette can run: the same value, drawn later.
    const uint32_t rr_dimension = light_pair + 2;

    // Next-event estimation: one light picked by power, or one sample of every light group (split):
    // group 0 uses this vertex's light pair, the others pairs of their own past every vertex's three.
    const uint32_t group_base = dim0 + 3 * static_cast<uint32_t>(settings_.max_depth + 1) +
                                static_cast<uint32_t>(depth) * (LightSet::kMaxSplitGroups - 1) - 1;
    next_event(bsdf, sp, beta, st.exit_direct_scale, depth > 0, u_light, group_base, split_groups, time, sampler, L,
               result.rays);
    // The sky samples: sky_samples_ of them with the count sky_count_ at the first two vertices (not a walk's
    // exit), indices K i + k of the vertex's light pair; elsewhere one, the light pair itself.
    const bool near_camera = depth <= 1 && !at_exit;
    const float nee_count = near_camera ? sky_count_ : environment_nee_weight_;
    if (environment_nee_weight_ > 0.0f) {
      const uint32_t k_n = near_camera ? static_cast<uint32_t>(sky_samples_[depth]) : 1u,
                     first = k_n * sampler.sample_index();
      const float share = 1.0f / static_cast<float>(k_n);
      Imath::V2f u_sky[16];
      if (k_n == 1) u_sky[0] = u_light;
      for (uint32_t k0 = 0; k0 < k_n; k0 += 16) {
        const uint32_t m = std::min(16u, k_n - k0);
        if (k_n > 1)
          for (uint32_t k = 0; k < m; ++k) u_sky[k] = sampler.pair_at(light_pair, first + k0 + k);
        environment_nee(bsdf, sp, s.geometric_normal, beta, st.exit_direct_scale, depth > 0, u_sky,
                        static_cast<int>(m), time, nee_count, share, L, result.rays);
      }
    }

    // After the direct light of the vertex after a split camera vertex: a split-off path ends here, and the main
    // path's light so far (that vertex's emission and direct light) is the part the paths average.
    if (depth == 1 && !at_exit) {
      if (st.one_bounce) break;
      if (st.split_n > 1 && !st.marked) {
        st.marked = true;
        st.L_first = L;
        L = Imath::V3f(0, 0, 0);
      }
    }
    // BSDF sampling for the next vertex.
    st.emission_scale = st.exit_direct_scale;
    st.exit_direct_scale = 1.0f;
    // A camera vertex on a surface (not a subsurface entry) splits (RenderSettings::indirect_samples = n): n BSDF
    // samples at indices n i + k of the vertex's BSDF pair (the first n spp points of its sequence, a (0, 2)-net
    // when n spp is a power of two). Each finds the next vertex, its emission and its direct light (NEE, sky
    // samples), as a path of full weight would (so clamps see each as one path), and the n results are averaged;
    // the light from further on comes from the main path (k = 0) alone, at full weight. Each part is estimated
    // without bias, so the sum is. Under lamps the next vertex's direct light is the noise of the first bounce,
    // while the deeper light is ~15% of the indirect (docs/cycles-benchmark.md): the split-off paths cost about a
    // third of a sample each.
    if (depth == 0 && !at_exit && indirect_samples_ > 1 && s.layer == SurfaceSample::Layer::Surface) {
      const int n = indirect_samples_;
      const uint32_t first = static_cast<uint32_t>(n) * sampler.sample_index();
      for (int k = 1; k < n; ++k) {
        BsdfSample bk;
        if (!bsdf.sample(sampler.pair_at(light_pair + 1, first + static_cast<uint32_t>(k)), bk) || !(bk.pdf > 0))
          continue;
        PathState child;
        child.beta = beta * bk.weight;
        if (!(max_component(child.beta) > 0) || !std::isfinite(child.beta.x + child.beta.y + child.beta.z)) continue;
        child.emission_scale = st.emission_scale;
        child.dim_offset = off + split_dimension(k);
        child.one_bounce = true;
        if (!advance(child, sp, bsdf, s.geometric_normal, bk, nee_count, rr_dimension + split_dimension(k), sampler))
          continue;
        extend(child, origin, time, sampler, forward, result);
        st.L_split += child.L;
      }
      u_bsdf = sampler.pair_at(light_pair + 1, first);
      st.L_vertex = L;
      L = Imath::V3f(0, 0, 0);
      st.split_n = n;
    }
    BsdfSample bs;
    if (!bsdf.sample(u_bsdf, bs) || !(bs.pdf > 0)) break;
    beta *= bs.weight;
    if (!(max_component(beta) > 0) || !std::isfinite(beta.x + beta.y + beta.z)) break;
    if (bs.subsurface) {
      // The diffuse base of a subsurface material: a random walk through this object. Its exit is a
      // vertex of the same path depth (the walk is part of this bounce, as in Cycles), with sampler pairs
      // of its own, where the coat's transmission lobe continues the path.
      const MediumCoefficients medium = medium_coefficients(s.base_color, mat.subsurface.radius);
      // A camera-visible entry (depth 0) splits: kCameraWalks walks from the same entry point and direction.
      // The path continues from the first exit; every exit's direct light (NEE and the emission its BSDF
      // sample finds, MIS-weighted) counts 1 / n. The walks' colour noise dominates the skin's error:
      // on the skin benchmark 3 walks cut the rel. RMSE at 6 spp from 0.398 to 0.284 for 1.25x the CPU.
      const int n_walks = depth == 0 ? WalkLimits::kCameraWalks : 1;
      for (int j = 1; j < n_walks; ++j) {
        const uint32_t wd =
            kSplitWalkDimension + static_cast<uint32_t>(j - 1) * WalkLimits::kPairsPerStep * WalkLimits::kMaxSteps;
        const std::optional<WalkExit> x =
            random_walk(scene_, inst, prim, sp.p, bs.wi, time, medium, sampler, wd + off, result.rays);
        if (!x) continue;
        const Imath::V3f wx = beta * x->weight * (1.0f / static_cast<float>(n_walks));
        if (!(max_component(wx) > 0) || !std::isfinite(wx.x + wx.y + wx.z)) continue;
        exit_direct(inst, x->point, wx, kSplitExitDimension + static_cast<uint32_t>(j - 1) * kSplitExitPairs + off,
                    split_groups, time, sampler, L, result.rays);
      }
      const std::optional<WalkExit> exit =
          random_walk(scene_, inst, prim, sp.p, bs.wi, time, medium, sampler, walk_dimension(depth) + off,
                      result.rays);
      if (!exit) break;
      st.exit_direct_scale = 1.0f / static_cast<float>(n_walks);
      beta *= exit->weight;
      if (!(max_component(beta) > 0) || !std::isfinite(beta.x + beta.y + beta.z)) break;
      st.walk_exit = exit->point;
      st.walk_inst = inst;
      continue;
    }
    if (!advance(st, sp, bsdf, s.geometric_normal, bs, nee_count, rr_dimension, sampler)) break;
  }
  if (st.split_n > 1) {
    const float inv = 1.0f / static_cast<float>(st.split_n);
    L = st.marked ? st.L_vertex + (st.L_first + st.L_split) * inv + L : st.L_vertex + (L + st.L_split) * inv;
  }
}

}  // namespace gt::render
