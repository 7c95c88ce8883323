// The surface scattering model: glTF metallic-roughness as an energy-conserving mix of a Lambertian
// diffuse base and a GGX (Trowbridge-Reitz) microfacet specular lobe with Schlick Fresnel, sampled by
// visible normals (Heitz 2018). All directions are world space, unit, pointing away from the surface.
#pragma once

#include "common/math.h"
#include "render/material.h"

#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>

namespace gt::render {

// Orthonormal basis t, b about the unit vector n (Duff et al. 2017, "Building an orthonormal basis,
// revisited"): branch-free and exact at n = (0, 0, -1).
inline void orthonormal_basis(const Imath::V3f& n, Imath::V3f& t, Imath::V3f& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = Imath::V3f(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = Imath::V3f(c, sign + n.y * n.y * a, -n.y);
}

// A cosine-distributed direction in the local frame (z up) from u in [0, 1)^2 (Malley's method: a
// uniform point on the unit disk by polar mapping, lifted to the hemisphere); density z / pi.
inline Imath::V3f cosine_local(const Imath::V2f& u) {
  const float r = std::sqrt(u.x), phi = 2.0f * kPiF * u.y;
  return Imath::V3f(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u.x)));
}

struct BsdfSample {
  Imath::V3f wi{0, 0, 1};
  Imath::V3f weight{0, 0, 0};  // f(wo, wi) |cos theta_i| / pdf
  float pdf = 0.0f;            // solid-angle pdf of wi
  bool subsurface = false;     // the diffuse base of a subsurface material: wi points into the object
                               // (cosine-weighted about the inward normal) and starts a random walk
};

class Bsdf {
 public:
  // multiple_scattering: add Kulla-Conty (2017) energy compensation so rough metals do not lose
  // energy to multiple bounces between microfacets (off only for measurements).
  Bsdf(const SurfaceSample& s, const Imath::V3f& wo, bool multiple_scattering = true);

  // f(wo, wi) * |cos theta_i| (zero below the geometric horizon).
  Imath::V3f eval(const Imath::V3f& wi) const;
  // eval(wi) and pdf(wi) together (the same values, one projection into the shading frame).
  Imath::V3f eval(const Imath::V3f& wi, float& pdf_out) const;
  // Solid-angle density with which sample() returns wi.
  float pdf(const Imath::V3f& wi) const;
  // u_lobe picks the lobe, u the direction; false if no valid direction (weight zero).
  bool sample(float u_lobe, const Imath::V2f& u, BsdfSample& out) const;
  // The same distribution from one 2-D point: u.x picks the lobe and, rescaled within the lobe's share,
  // becomes the first coordinate of the direction sample (Cycles and pbrt-v4 reuse the lobe choice the
  // same way), so a stratified point set stays stratified within each lobe.
  bool sample(const Imath::V2f& u, BsdfSample& out) const;

  // The albedo rule's weights of the specular and the cosine lobe at wo (estimated lobe albedos), from
  // which the specular selection probability is looked up (render/lobe_selection.h; its generator reads
  // them).
  void lobe_weights(float& spec, float& cosine) const {
    spec = w_spec_;
    cosine = w_cos_;
  }
  // The probability with which sample() picks the specular lobe (the reflection lobes' share of it).
  float specular_probability() const { return spec_weight_; }

  // Hemispherical albedo estimate used for the albedo AOV (base colour for dielectrics).
  Imath::V3f albedo() const;
  // The geometric normal: eval() and pdf() are 0 for directions below its plane.
  const Imath::V3f& geometric_normal() const { return ng_; }

  // Layers (SurfaceSample::layer): Surface is the glTF BSDF above. SubsurfaceEntry: the same coat, but
  // the energy its diffuse base would reflect, (1 - E_coat(wo)) per unit white base, is sampled as a
  // walk into the object (BsdfSample::subsurface) instead of being reflected; eval() and pdf() cover the
  // coat's reflection only. SubsurfaceExit: the coat's transmission out of the object alone, f =
  // (1 - E_coat(wi)) / (1 - E_coat_avg) cos / pi, which integrates to exactly 1 (the walk's throughput
  // carries the colour), sampled cosine-weighted.
  float subsurface_probability() const { return sss_prob_; }

 private:
  SurfaceSample s_;
  Imath::V3f wo_;
  Imath::V3f t_, b_, n_;  // shading frame
  float alpha_;           // GGX roughness alpha = roughness^2 (clamped)
  float spec_weight_;     // lobe selection probability for the specular lobe
  float w_spec_ = 0.0f, w_cos_ = 0.0f;  // the albedo rule's lobe weights (lobe_weights)
  // Cached at construction (see bsdf.cpp): geometric normal, wo in the local frame, Fresnel F0,
  // multiple-scattering colour factor, GGX albedo (F = 1) at wo and the diffuse layer's terms.
  Imath::V3f ng_{0, 0, 1};
  Imath::V3f wo_local_{0, 0, 1};
  Imath::V3f f0_{0.04f, 0.04f, 0.04f};
  Imath::V3f f90w_{0.96f, 0.96f, 0.96f};  // Fresnel F = f0 + f90w (1 - cos)^5 (Schlick; f90w = 1 - f0 unless
                                          // KHR_materials_specular scales the dielectric part)
  float dielectric_f0_ = 0.04f, dielectric_f90w_ = 0.96f;  // the dielectric layer's terms (specular-scaled)
  Imath::V3f ms_color_{0, 0, 0};
  Imath::V3f diffuse_color_{0, 0, 0};
  float e_o_ = 1.0f, e_avg_ = 1.0f;    // single-scatter GGX albedo (F = 1) at wo, cosine average
  float ed_o_ = 0.0f, ed_avg_ = 0.0f;  // dielectric specular albedo seen by the diffuse layer
  float table_r_ = 0.0f;               // sqrt(alpha): the tables' roughness coordinate
  float lambda_o_ = 0.0f;              // Smith Lambda(wo), shared by G2 and the VNDF pdf
  bool ms_ = true;
  float sss_prob_ = 0.0f;           // SubsurfaceEntry: probability of starting a walk
  Imath::V3f sss_weight_{0, 0, 0};  // its weight before the selection probability

  bool sample(const Imath::V2f& u, BsdfSample& out, bool reflection_only) const;  // the reflection lobes
  float spec_albedo_dielectric(float ea, float eb) const;                         // from Ea, Eb looked up at one mu
  // l: wi in the shading frame, l.z > 0, above ng. With pdf_out, also the sampling density (the half
  // vector and D are shared; the same values as pdf_local).
  Imath::V3f eval_local(const Imath::V3f& l, float* pdf_out = nullptr) const;
  float pdf_local(const Imath::V3f& l) const;
};

// Single-scattering GGX directional albedo for Fresnel = 1 (the Kulla-Conty E(mu)), from the table
// computed once at first use; exposed for tests and documentation.
float ggx_directional_albedo(float mu, float alpha);
float ggx_average_albedo(float alpha);

}  // namespace gt::render
