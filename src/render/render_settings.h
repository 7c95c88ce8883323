// Render settings and the render-related parts of a scene (camera, lights, environment) as plain data:
// what pipeline/render_sections parses and the Renderer consumes. Defaults are the README's scene-file defaults.
#pragma once

#include "common/name_table.h"
#include "render/camera.h"
#include "render/environment.h"
#include "render/light_desc.h"

#include <cstdint>
#include <string>

namespace gt::render {

enum class PixelFilter { BlackmanHarris, Gaussian };
inline constexpr NameTable<PixelFilter, 2> kPixelFilterNames{
    {{"blackman-harris", PixelFilter::BlackmanHarris}, {"gaussian", PixelFilter::Gaussian}}};

// One material on every non-emissive mesh: white-clay (0.8 grey, roughness 0.6) or lambert (0.8 grey,
// no specular layer), for look development and the Lambertian comparison with Cycles; lambert-sss keeps
// subsurface (skin) materials as they are and makes every other surface lambert (the skin preset's
// comparison of the SSS level alone).
enum class MaterialOverride { kNone, kWhiteClay, kLambert, kLambertKeepSubsurface };
inline constexpr NameTable<MaterialOverride, 3> kMaterialOverrideNames{
    {{"white-clay", MaterialOverride::kWhiteClay},
     {"lambert", MaterialOverride::kLambert},
     {"lambert-sss", MaterialOverride::kLambertKeepSubsurface}}};

// render.light_sampling / --light-sampling: true = "all" (every light group at every vertex).
inline constexpr NameTable<bool, 2> kLightSamplingNames{{{"all", true}, {"one", false}}};

// Which estimators carry light from non-delta emitters: both with MIS (the default), or one alone
// (for consistency tests and debugging; delta lights always use light sampling).
enum class SamplingStrategy { Mis, LightsOnly, BsdfOnly };

// The deepest path the integrator's sampler layout has room for (PathIntegrator; the scene file's limit too).
inline constexpr int kMaxPathDepth = 1024;
// The most first-bounce directions per camera sample (RenderSettings::indirect_samples).
inline constexpr int kMaxIndirectSamples = 16;
// The most sky samples at a camera vertex (RenderSettings::sky_samples), and the most at the vertex after it.
inline constexpr int kMaxSkySamples = 64;
inline constexpr int kSkySamplesAfterCamera = 4;
// The widest hand_radius_px.
inline constexpr int kMaxHandRadius = 16;

struct RenderSettings {
  int width = 960, height = 540;
  int spp = 64;
  int max_depth = 8;  // path vertices after the camera (1 = direct light only), at most kMaxPathDepth
  uint32_t seed = 1;
  double shutter = 0.5;  // fraction of a frame, centred on the frame time; 0 = no motion blur
  int motion_steps = 2;  // transforms per instance over the shutter (>= 2 when shutter > 0)
  PixelFilter filter = PixelFilter::BlackmanHarris;
  float filter_radius_px = 1.5f;
  float clamp = 0.0f;        // max per-sample radiance component of indirect light; 0 = off
  bool transparent = false;  // background alpha 0 and rgb 0 (environment still lights the scene)
  MaterialOverride material_override = MaterialOverride::kNone;
  int rr_start_depth = 8;  // Russian roulette from this path depth on (= the default max_depth: off unless a scene asks
                           // for longer paths; on the environment preset roulette from depth 3 cost 0.0803 -> 0.0729
                           // rel. RMSE at 16 spp for no time saved)
  // Next-event estimation: true samples every light group at every vertex when there are at most 8
  // (LightSet::split_groups; Arnold's practice), false picks one light by power (pbrt-v4, Cycles).
  // On the Cycles benchmark "all" gives 16-spp error 0.045 instead of 0.074 for ~25% more time.
  bool sample_all_lights = true;
  // A constant sky with no other light: this many cosine-distributed sky samples at the camera vertex, at most
  // kSkySamplesAfterCamera of them at the vertex after it (one at every later vertex), each vertex's drawn as one
  // stratified set over the pixel (a (0, 2)-net when sky_samples x spp is a power of two), their MIS count set for
  // sky_samples and the scene's albedo (PathIntegrator's constructor), their shadow rays traced as packets. On the
  // environment preset 4 cuts the error squared at equal spp to 0.34x for ~1.7x the render's CPU; at 1 spp, 16
  // match 3 spp of 4 for ~20% less CPU (docs/cycles-benchmark.md). 1: one sample, as at every later vertex.
  // 1..kMaxSkySamples (scene render.sky_samples, --sky-samples).
  int sky_samples = 4;
  // Samples of the first bounce per camera sample, at its first surface (not a subsurface entry): n BSDF
  // directions there, each one's next vertex's emission and direct light averaged; the light from deeper on from
  // the first direction alone (PathIntegrator). Akin to Arnold's diffuse and specular samples or Cycles' (2.x)
  // branched path tracing, whose extra paths go on to the end; for scenes whose noise is the first bounce's.
  // 1 (default): one direction. 1..kMaxIndirectSamples (scene render.indirect_samples, --indirect-samples).
  int indirect_samples = 1;
  int threads = 0;  // 0 = all cores (TBB default)
  int tile_size = 16;
  SamplingStrategy strategy = SamplingStrategy::Mis;
  // Adaptive sampling (off when 0): a pixel stops taking samples once the standard error of its mean,
  // carried to display values by the sRGB-like slope d(Y^(1/2.2))/dY at its mean luminance Y, is below
  // this threshold (0..1 display scale; 0.004 is about 1/255). spp stays the maximum. Checked after
  // adaptive_min_spp samples (0 = automatic: max(16, 4 sqrt(spp)), at most spp) and every 8 after.
  float adaptive_threshold = 0.0f;
  int adaptive_min_spp = 0;
  // Also fill FrameBuffers' half buffers (colour, albedo, normal over even / odd sample indices) for
  // the denoiser. Off by default: the beauty and AOVs do not change either way.
  bool denoise_features = false;
  // With denoise_features: the half buffers' albedo and normal come from this many extra primary-only
  // samples per pixel (camera ray and first hit, no shading; their own sampler stream, the beauty's
  // filter and shutter sampling) instead of the beauty samples. 0 = from the beauty samples.
  int feature_spp = 0;
  // Object edges: a pixel whose first spp samples see more than one surface at their first hit (another
  // instance or bone id, or some camera rays miss) takes samples up to edge_spp in all (0 or <= spp: none
  // extra; adaptive sampling may still stop it early). The decision uses the pixel's own samples only, so
  // it is the same for any thread count or frame range. Such pixels mix two surfaces by their coverage,
  // resemble few neighbours and are where the denoiser removes least noise (docs/denoising.md).
  int edge_spp = 0;
  // With edge_spp: a pixel also counts as an edge pixel when the first surface seen edge_radius_px to its
  // left, right, top or bottom (four probe rays through the lens centre at mid-shutter, traced after its
  // spp samples) differs from its first sample's. Pixels a few pixels from an edge have few same-object
  // neighbours in the denoiser's window too. 0: the pixel's own samples only.
  float edge_radius_px = 0.0f;
  // The subject: a pixel any of whose first spp samples saw the hand (bone id > 0: a joint-attached or
  // skinned instance) takes samples up to hand_spp in all (0 or <= spp: none extra; an edge pixel the
  // larger of edge_spp and hand_spp). The hand is what a gesture frame is for and where the denoiser keeps
  // most of its error (the bone interiors: docs/denoising.md), while the backdrop denoises well from fewer
  // samples. Decided from the pixel's own samples, as edge_spp.
  int hand_spp = 0;
  // With hand_spp: a pixel also takes hand_spp when a pixel centre within hand_radius_px pixels of it (a square
  // window) sees the hand, one ray per pixel through its centre (the lens centre, mid-shutter) traced before the
  // samples. Silhouette pixels whose first samples missed the hand keep the base count otherwise, which shows as
  // stair-steps at 1 spp. 0: the pixel's own samples only. 0..kMaxHandRadius.
  int hand_radius_px = 0;
  // Also fill FrameBuffers::motion (needs Renderer::set_neighbour_transforms per frame).
  bool motion_vectors = false;
};

// The number of samples after which adaptive sampling starts testing a pixel (spp when it is off).
int adaptive_min_samples(const RenderSettings& s);

struct RenderParts {
  CameraDesc camera;
  LightRig lights;  // empty & use_studio_rig -> default studio rig
  EnvironmentDesc environment;
  bool environment_given = false;  // false: the studio rig's dim environment (or black with explicit lights)
  RenderSettings settings;
};

}  // namespace gt::render
