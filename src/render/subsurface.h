// Random-walk subsurface scattering (Chiang, Kutz, Burley, "Practical and Controllable Subsurface
// Scattering for Production Path Tracing", SIGGRAPH 2016 talk; as Cycles' Principled "random walk").
// The artist sets the surface albedo A and the mean free path d per channel; the walk's single-scattering
// albedo comes from the paper's fit, alpha = 1 - s^2 with s = 4.09712 + 4.20863 A - sqrt(9.59217 +
// 41.6808 A + 17.7126 A^2), and sigma_t = 1 / d. A walk enters cosine-weighted, scatters isotropically
// with free flights sampled per channel (one-sample spectral MIS over the channels, each chosen in
// proportion to its throughput times its single-scattering albedo, as Cycles), sees only the object it entered (other objects' surfaces are passed through, so a walk
// never exits into another object), and leaves at its first surface hit (index-matched boundary; the
// coat's transmission is the exit vertex's Bsdf, render/bsdf.h SubsurfaceExit).
#pragma once

#include "render/embree_scene.h"
#include "render/sampler.h"

#include <Imath/ImathVec.h>

#include <cstdint>
#include <optional>

namespace gt::render {

// The fit above: single-scattering albedo for a requested multiple-scattering albedo A in [0, 1].
float single_scattering_albedo(float multiple_scattering_albedo);

struct MediumCoefficients {
  Imath::V3f sigma_t{1, 1, 1};  // extinction, 1/m
  Imath::V3f sigma_s{1, 1, 1};  // scattering, 1/m (sigma_s = alpha sigma_t)
};
// albedo: the surface colour (clamped to [0, 1]); radius: mean free path per channel in metres (a
// radius below 1e-7 m is clamped there: the walk is then a diffuse reflection at the entry point).
MediumCoefficients medium_coefficients(const Imath::V3f& albedo, const Imath::V3f& radius);

struct WalkExit {
  SurfacePoint point;          // where the walk left the object; ng and n point out of it (along the walk)
  Imath::V3f weight{0, 0, 0};  // throughput of the walk (per channel; its expectation is at most 1)
  int steps = 0;               // scattering events
};

struct WalkLimits {
  static constexpr int kMaxSteps = 1024;        // a walk still inside after this many events is absorbed
  static constexpr int kRouletteFrom = 16;      // Russian roulette on the throughput from this event on
  static constexpr uint32_t kPairsPerStep = 3;  // sampler pairs per event: (channel, distance), direction, roulette
  // Walks per camera-visible entry (render/integrator.cpp): the path continues from the first exit, the
  // others add their exits' direct light (each exit's 1 / kCameraWalks).
  static constexpr int kCameraWalks = 3;
};

// One walk from entry point p (on triangle prim of instance inst) in direction dir (pointing into the
// object); the first flight starts exactly at p and cannot hit the entry triangle again. Sampler pairs dim_base +
// kPairsPerStep * step + {0, 1, 2}. Nothing if the walk is absorbed, terminated, or never finds the surface again (an
// open mesh). rays counts the rays.
std::optional<WalkExit> random_walk(const TracingScene& scene, int inst, unsigned prim, const Imath::V3f& p,
                                    const Imath::V3f& dir, float time, const MediumCoefficients& medium,
                                    PixelSampler& sampler, uint32_t dim_base, uint32_t& rays);

}  // namespace gt::render
