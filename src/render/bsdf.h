// The surface scattering model: glTF metallic-roughness as an energy-conserving mix of a Lambertian
// diffuse base and a GGX (Trowbridge-Reitz) microfacet specular lobe with Schlick Fresnel, sampled by
// visible normals (Heitz 2018). All directions are world space, unit, pointing away from the surface.
#pragma once

#include "render/material.h"

#include <Imath/ImathVec.h>

namespace gt::render {

struct BsdfSample {
  Imath::V3f wi{0, 0, 1};
  Imath::V3f weight{0, 0, 0};  // f(wo, wi) |cos theta_i| / pdf
  float pdf = 0.0f;            // solid-angle pdf of wi
};

class Bsdf {
 public:
  Bsdf(const SurfaceSample& s, const Imath::V3f& wo);

  // f(wo, wi) * |cos theta_i| (zero below the geometric horizon).
  Imath::V3f eval(const Imath::V3f& wi) const;
  // Solid-angle density with which sample() returns wi.
  float pdf(const Imath::V3f& wi) const;
  // u_lobe picks the lobe, u the direction; false if no valid direction (weight zero).
  bool sample(float u_lobe, const Imath::V2f& u, BsdfSample& out) const;

  // Hemispherical albedo estimate used for the albedo AOV (base colour for dielectrics).
  Imath::V3f albedo() const;

 private:
  SurfaceSample s_;
  Imath::V3f wo_;
  Imath::V3f t_, b_, n_;  // shading frame
  float alpha_;           // GGX roughness alpha = roughness^2 (clamped)
  float spec_weight_;     // lobe selection probability for the specular lobe
};

}  // namespace gt::render
