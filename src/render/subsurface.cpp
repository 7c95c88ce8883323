// Random-walk subsurface scattering (render/subsurface.h).
#include "render/subsurface.h"

#include "common/math.h"

#include <algorithm>
#include <cmath>

namespace gt::render {

using Imath::V3f;

float single_scattering_albedo(float a) {
  a = std::clamp(a, 0.0f, 1.0f);
  const double A = a;
  const double s = 4.09712 + 4.20863 * A - std::sqrt(9.59217 + 41.6808 * A + 17.7126 * A * A);
  return static_cast<float>(std::clamp(1.0 - s * s, 0.0, 1.0));
}

MediumCoefficients medium_coefficients(const V3f& albedo, const V3f& radius) {
  MediumCoefficients m;
  for (int c = 0; c < 3; ++c) {
    const float d = std::max(radius[c], 1.0e-7f);
    m.sigma_t[c] = 1.0f / d;
    m.sigma_s[c] = single_scattering_albedo(albedo[c]) * m.sigma_t[c];
  }
  return m;
}

namespace {

inline float max_component(const V3f& v) { return std::max(v.x, std::max(v.y, v.z)); }

V3f exp_neg(const V3f& sigma, float t) {
  return V3f(std::exp(-sigma.x * t), std::exp(-sigma.y * t), std::exp(-sigma.z * t));
}

}  // namespace

std::optional<WalkExit> random_walk(const TracingScene& scene, int inst, unsigned prim, const V3f& p, const V3f& dir0,
                                    float time, const MediumCoefficients& medium, PixelSampler& sampler,
                                    uint32_t dim_base, uint32_t& rays) {
  // No offset (it would be deeper than a short mean free path): the first flight ignores the entry
  // triangle instead, which a straight ray leaving it cannot meet again.
  V3f org = p;
  V3f dir = dir0;
  V3f beta(1, 1, 1);
  const V3f alpha(medium.sigma_s.x / medium.sigma_t.x, medium.sigma_s.y / medium.sigma_t.y,
                  medium.sigma_s.z / medium.sigma_t.z);
  for (int step = 0; step < WalkLimits::kMaxSteps; ++step) {
    const uint32_t step_pair = dim_base + WalkLimits::kPairsPerStep * static_cast<uint32_t>(step);
    sampler.set_dimension(step_pair);
    const Imath::V2f u_dist = sampler.next_2d();
    const Imath::V2f u_dir = sampler.next_2d();

    // Channel by throughput times single-scattering albedo (spectral MIS, as Cycles' volume_sample_channel:
    // 2-3% less noise on the skin benchmark than by throughput alone), by throughput alone where every
    // channel's albedo is 0; then a free flight in that channel.
    V3f cw(beta.x * alpha.x, beta.y * alpha.y, beta.z * alpha.z);
    float sum = cw.x + cw.y + cw.z;
    if (!(sum > 0.0f)) {
      cw = beta;
      sum = cw.x + cw.y + cw.z;
    }
    if (!(sum > 0.0f) || !std::isfinite(sum)) return std::nullopt;
    const V3f pc = cw / sum;
    const int c = u_dist.x < pc.x ? 0 : (u_dist.x < pc.x + pc.y ? 1 : 2);
    const float t = -std::log1p(-std::min(u_dist.y, 0.99999994f)) / medium.sigma_t[c];

    const std::optional<Hit> hit =
        scene.intersect_instance(Ray{org, dir, 0.0f, t, time}, inst, step == 0 ? static_cast<int>(prim) : -1);
    ++rays;
    if (hit) {
      // Left the object: the probability of flying at least hit->t, mixed over the channels.
      const V3f tr = exp_neg(medium.sigma_t, hit->t);
      const float pdf = pc.dot(tr);
      if (!(pdf > 0.0f)) return std::nullopt;
      beta = V3f(beta.x * tr.x, beta.y * tr.y, beta.z * tr.z) / pdf;
      WalkExit out;
      out.point = scene.surface_point(hit->instance, hit->prim, hit->u, hit->v, time);
      if (out.point.ng.dot(dir) < 0.0f) out.point.ng = -out.point.ng;
      if (out.point.n.dot(out.point.ng) < 0.0f) out.point.n = -out.point.n;
      out.weight = beta;
      out.steps = step;
      return out;
    }
    // A scattering event at distance t: density mixed over the channels.
    const V3f tr = exp_neg(medium.sigma_t, t);
    const float pdf = pc.x * medium.sigma_t.x * tr.x + pc.y * medium.sigma_t.y * tr.y + pc.z * medium.sigma_t.z * tr.z;
    if (!(pdf > 0.0f)) return std::nullopt;
    beta =
        V3f(beta.x * medium.sigma_s.x * tr.x, beta.y * medium.sigma_s.y * tr.y, beta.z * medium.sigma_s.z * tr.z) / pdf;
    org = org + dir * t;
    // Isotropic phase function.
    const float z = 1.0f - 2.0f * u_dir.x, r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * kPiF * u_dir.y;
    dir = V3f(r * std::cos(phi), r * std::sin(phi), z);
    if (step + 1 >= WalkLimits::kRouletteFrom) {
      // The step's third pair, drawn only here: most walks end before roulette starts (~10 events on the skin).
      const float q = std::min(1.0f, max_component(beta));
      sampler.set_dimension(step_pair + 2);
      if (!(sampler.next_1d() < q)) return std::nullopt;
      beta /= q;
    }
  }
  return std::nullopt;
}

}  // namespace gt::render
