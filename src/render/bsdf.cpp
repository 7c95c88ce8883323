// glTF metallic-roughness BSDF (glTF 2.0 spec appendix B): GGX specular with Smith height-correlated G2
// and Schlick Fresnel, Kulla-Conty (2017) multiple-scattering compensation, and a Lambertian base layered
// under the dielectric specular with albedo scaling (1 - E(mu_o)) (1 - E(mu_i)) / (1 - E_avg), which is
// reciprocal and sums with the specular to exactly the base colour's energy. Sampling: GGX visible normals
// (Heitz 2018) or cosine-weighted, picked with the least-variance probability (render/lobe_selection.h, from
// the lobes' estimated albedos); pdf() is the exact mixture density.
#include "render/bsdf.h"
#include "common/math.h"

#include "render/albedo_tables.h"
#include "render/environment.h"  // luminance
#include "render/lobe_selection.h"
#include "render/microfacet.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace gt::render {

namespace {

using Imath::V3f;

const AlbedoTables& tables() { return albedo_tables(); }

float lookup2(const std::array<float, kMuRes * kRRes>& a, float mu, float r) {
  const float x = std::sqrt(std::clamp(mu, 0.0f, 1.0f)) * (kMuRes - 1);
  const float y = std::clamp(r, 0.0f, 1.0f) * (kRRes - 1);
  const int x0 = std::min(static_cast<int>(x), kMuRes - 2), y0 = std::min(static_cast<int>(y), kRRes - 2);
  const float fx = x - x0, fy = y - y0;
  const float v00 = a[x0 * kRRes + y0], v01 = a[x0 * kRRes + y0 + 1];
  const float v10 = a[(x0 + 1) * kRRes + y0], v11 = a[(x0 + 1) * kRRes + y0 + 1];
  return (1 - fx) * ((1 - fy) * v00 + fy * v01) + fx * ((1 - fy) * v10 + fy * v11);
}

// lookup2 of both tables at one (mu, r): the same arithmetic, the weights computed once.
void lookup2_pair(const AlbedoTables& t, float mu, float r, float& ea, float& eb) {
  const float x = std::sqrt(std::clamp(mu, 0.0f, 1.0f)) * (kMuRes - 1);
  const float y = std::clamp(r, 0.0f, 1.0f) * (kRRes - 1);
  const int x0 = std::min(static_cast<int>(x), kMuRes - 2), y0 = std::min(static_cast<int>(y), kRRes - 2);
  const float fx = x - x0, fy = y - y0;
  const int i00 = x0 * kRRes + y0, i10 = (x0 + 1) * kRRes + y0;
  ea = (1 - fx) * ((1 - fy) * t.ea[i00] + fy * t.ea[i00 + 1]) + fx * ((1 - fy) * t.ea[i10] + fy * t.ea[i10 + 1]);
  eb = (1 - fx) * ((1 - fy) * t.eb[i00] + fy * t.eb[i00 + 1]) + fx * ((1 - fy) * t.eb[i10] + fy * t.eb[i10 + 1]);
}

float lookup1(const std::array<float, kRRes>& a, float r) {
  const float y = std::clamp(r, 0.0f, 1.0f) * (kRRes - 1);
  const int y0 = std::min(static_cast<int>(y), kRRes - 2);
  const float fy = y - y0;
  return (1 - fy) * a[y0] + fy * a[y0 + 1];
}

V3f schlick(const V3f& f0, const V3f& f90w, float c) {
  const float q = std::clamp(1.0f - c, 0.0f, 1.0f), q2 = q * q;
  const float s = q2 * q2 * q;
  return f0 + f90w * s;
}

constexpr float kDielectricF0 = 0.04f;  // ior 1.5, glTF

}  // namespace

float ggx_directional_albedo(float mu, float alpha) {
  return lookup2(tables().ea, mu, std::sqrt(std::max(alpha, ggx::kMinAlpha)));
}

float ggx_average_albedo(float alpha) { return lookup1(tables().ea_avg, std::sqrt(std::max(alpha, ggx::kMinAlpha))); }

float Bsdf::spec_albedo_dielectric(float ea, float eb) const {
  float e = dielectric_f0_ * ea + dielectric_f90w_ * eb;
  if (ms_) {
    const float f_avg = dielectric_f0_ + dielectric_f90w_ / 21.0f;
    const float f_ms = f_avg * f_avg * e_avg_ / (1.0f - f_avg * (1.0f - e_avg_));
    e += f_ms * (1.0f - ea);
  }
  return std::clamp(e, 0.0f, 1.0f);
}

Bsdf::Bsdf(const SurfaceSample& s, const V3f& wo, bool multiple_scattering) : s_(s), wo_(wo), ms_(multiple_scattering) {
  ng_ = s.geometric_normal;
  n_ = s.shading_normal;
  // An interpolated or normal-mapped normal can face away from the viewer although the geometric
  // normal does not; bend it just enough that wo is above the shading horizon.
  const float d = wo.dot(n_);
  if (d < 1.0e-2f) n_ = (n_ + (1.0e-2f - d) * wo).normalized();
  orthonormal_basis(n_, t_, b_);
  wo_local_ = V3f(wo.dot(t_), wo.dot(b_), std::max(1.0e-4f, wo.dot(n_)));

  const float metallic = std::clamp(s.metallic, 0.0f, 1.0f);
  const float roughness = std::clamp(s.roughness, 0.0f, 1.0f);
  alpha_ = std::max(ggx::kMinAlpha, roughness * roughness);
  table_r_ = std::sqrt(alpha_);
  lambda_o_ = ggx::lambda(wo_local_, alpha_);
  V3f base(std::clamp(s.base_color.x, 0.0f, 1.0f), std::clamp(s.base_color.y, 0.0f, 1.0f),
           std::clamp(s.base_color.z, 0.0f, 1.0f));
  const float specular = std::clamp(s.specular, 0.0f, 1.0f);
  const bool sss = s.layer != SurfaceSample::Layer::Surface;
  const float coat_f0 = sss ? std::clamp(s.coat_f0, 0.0f, 1.0f) : kDielectricF0;
  if (sss) base = V3f(1.0f);  // the walk's albedo carries the colour
  dielectric_f0_ = coat_f0 * specular;
  dielectric_f90w_ = (1.0f - coat_f0) * specular;
  f0_ = V3f(dielectric_f0_) * (1.0f - metallic) + base * metallic;
  f90w_ = V3f(dielectric_f90w_) * (1.0f - metallic) + (V3f(1.0f) - base) * metallic;

  const AlbedoTables& t = tables();
  const float mu_o = wo_local_.z;
  float eb_o;
  lookup2_pair(t, mu_o, table_r_, e_o_, eb_o);
  e_avg_ = lookup1(t.ea_avg, table_r_);
  if (ms_ && 1.0f - e_avg_ > 1.0e-4f) {
    // Kulla-Conty Fresnel factor per channel; F_avg of Schlick is F0 + (1 - F0) / 21.
    for (int c = 0; c < 3; ++c) {
      const float f_avg = f0_[c] + f90w_[c] / 21.0f;
      ms_color_[c] = f_avg * f_avg * e_avg_ / (1.0f - f_avg * (1.0f - e_avg_));
    }
  } else {
    ms_color_ = V3f(0.0f);
  }
  ed_o_ = spec_albedo_dielectric(e_o_, eb_o);
  {
    const float f_avg = dielectric_f0_ + dielectric_f90w_ / 21.0f;
    float e = dielectric_f0_ * e_avg_ + dielectric_f90w_ * lookup1(t.eb_avg, table_r_);
    if (ms_) e += f_avg * f_avg * e_avg_ / (1.0f - f_avg * (1.0f - e_avg_)) * (1.0f - e_avg_);
    ed_avg_ = std::clamp(e, 0.0f, 1.0f - 1.0e-4f);
  }
  diffuse_color_ = base * (1.0f - metallic);
  if (s.layer == SurfaceSample::Layer::SubsurfaceExit) {
    // Transmission out through the coat only: no reflection lobes, white, and wo plays no part.
    f0_ = f90w_ = ms_color_ = V3f(0.0f);
    diffuse_color_ = V3f(1.0f);
    ed_o_ = 0.0f;
    spec_weight_ = 0.0f;
    return;
  }
  if (s.layer == SurfaceSample::Layer::SubsurfaceEntry) {
    // What the diffuse base would reflect goes into the walk instead (see bsdf.h).
    sss_weight_ = diffuse_color_ * (1.0f - ed_o_);
    diffuse_color_ = V3f(0.0f);
  }

  // Lobe selection: the albedo rule (each lobe in proportion to its albedo at wo) gives w, and the surface's
  // probability is the one that minimises the variance of f cos / pdf for lobes of those shares
  // (render/lobe_selection.h): rough specular lobes are sampled less, grazing and glossy ones more. The
  // subsurface entry keeps the albedo rule (its cosine lobe is the coat's multiple scattering alone).
  const V3f spec_ss = f0_ * e_o_ + f90w_ * eb_o;
  const float w_spec = luminance(spec_ss);
  const float w_cos = luminance(ms_color_) * (1.0f - e_o_) + luminance(diffuse_color_) * (1.0f - ed_o_);
  w_spec_ = w_spec;
  w_cos_ = w_cos;
  if (w_cos <= 0.0f) {
    spec_weight_ = 1.0f;
  } else if (w_spec <= 0.0f) {
    spec_weight_ = 0.0f;
  } else {
    spec_weight_ = w_spec / (w_spec + w_cos);
    // The table's lobes are a dielectric's (render/lobe_selection.h): a metal's cosine lobe is its multiple
    // scattering, of another shape, for which the table's grazing-angle answers raised the variance (rough
    // metal at 70 degrees: 0.214 against the rule's 0.136). Metals keep the rule; a partly metallic surface
    // moves between the two.
    if (s.layer == SurfaceSample::Layer::Surface && metallic < 1.0f) {
      const float least_variance = specular_selection(lobe_table(), mu_o, table_r_, spec_weight_);
      spec_weight_ += (1.0f - metallic) * (least_variance - spec_weight_);
    }
  }
  if (s.layer == SurfaceSample::Layer::SubsurfaceEntry) {
    const float w_sss = luminance(sss_weight_);
    sss_prob_ = w_sss > 0.0f ? w_sss / (w_sss + w_spec + w_cos) : 0.0f;
  }
}

V3f Bsdf::eval(const V3f& wi) const {
  if (wi.dot(ng_) <= 0.0f) return V3f(0.0f);
  const V3f l(wi.dot(t_), wi.dot(b_), wi.dot(n_));
  if (l.z <= 0.0f) return V3f(0.0f);
  return eval_local(l);
}

V3f Bsdf::eval(const V3f& wi, float& pdf_out) const {
  pdf_out = 0.0f;
  if (wi.dot(ng_) <= 0.0f) return V3f(0.0f);
  const V3f l(wi.dot(t_), wi.dot(b_), wi.dot(n_));
  if (l.z <= 0.0f) return V3f(0.0f);
  return eval_local(l, &pdf_out);
}

V3f Bsdf::eval_local(const V3f& l, float* pdf_out) const {
  const V3f& o = wo_local_;
  V3f result(0.0f);
  // Single-scattering specular: F D G2 / (4 cos_o cos_i), times cos_i.
  V3f h = o + l;
  const float hl = h.length();
  float d = 0.0f;
  if (hl > 0.0f) {
    h /= hl;
    d = ggx::D(h, alpha_);
    if (d > 0.0f)
      result +=
          schlick(f0_, f90w_, o.dot(h)) * (d * (1.0f / (1.0f + lambda_o_ + ggx::lambda(l, alpha_))) / (4.0f * o.z));
  }
  if (pdf_out) {
    // pdf_local() with the half vector's D reused: G1(wo) D(m) / (4 wo.z) for the specular lobe.
    float p = 0.0f;
    if (spec_weight_ > 0.0f) p += spec_weight_ * ((1.0f / (1.0f + lambda_o_)) * d / (4.0f * o.z));
    if (spec_weight_ < 1.0f) p += (1.0f - spec_weight_) * l.z / kPiF;
    *pdf_out = sss_prob_ > 0.0f ? p * (1.0f - sss_prob_) : p;
  }
  const float cos_pi = l.z / kPiF;
  const bool ms = ms_color_ != V3f(0.0f), diffuse = diffuse_color_ != V3f(0.0f);
  float e_i = 0.0f, eb_i = 0.0f;
  if (ms || diffuse) lookup2_pair(tables(), l.z, table_r_, e_i, eb_i);
  if (ms) result += ms_color_ * ((1.0f - e_o_) * (1.0f - e_i) / (1.0f - e_avg_) * cos_pi);
  if (diffuse) {
    const float ed_i = spec_albedo_dielectric(e_i, eb_i);
    result += diffuse_color_ * ((1.0f - ed_o_) * (1.0f - ed_i) / (1.0f - ed_avg_) * cos_pi);
  }
  return result;
}

float Bsdf::pdf(const V3f& wi) const {
  if (wi.dot(ng_) <= 0.0f) return 0.0f;
  const V3f l(wi.dot(t_), wi.dot(b_), wi.dot(n_));
  if (l.z <= 0.0f) return 0.0f;
  return pdf_local(l);
}

float Bsdf::pdf_local(const V3f& l) const {
  float p = 0.0f;
  if (spec_weight_ > 0.0f) p += spec_weight_ * ggx::reflected_pdf(wo_local_, l, alpha_);
  if (spec_weight_ < 1.0f) p += (1.0f - spec_weight_) * l.z / kPiF;
  return sss_prob_ > 0.0f ? p * (1.0f - sss_prob_) : p;
}

bool Bsdf::sample(float u_lobe, const Imath::V2f& u, BsdfSample& out) const {
  V3f l;
  if (u_lobe < spec_weight_) {
    const V3f m = ggx::sample_visible_normal(wo_local_, alpha_, u.x, u.y);
    l = 2.0f * wo_local_.dot(m) * m - wo_local_;
  } else {
    l = cosine_local(u);
  }
  if (l.z <= 0.0f) return false;
  const V3f wi = (l.x * t_ + l.y * b_ + l.z * n_).normalized();
  float p;
  const V3f f = eval(wi, p);  // one local-frame projection for both
  if (!(p > 0.0f)) return false;
  out.wi = wi;
  out.pdf = p;
  out.weight = f / p;
  return true;
}

bool Bsdf::sample(const Imath::V2f& u, BsdfSample& out) const {
  constexpr float kBelowOne = 0.99999994f;
  if (sss_prob_ > 0.0f) {
    if (u.x < sss_prob_) {
      // Into the object: cosine-weighted about the inward shading normal, below the geometric surface.
      const float x = std::min(u.x / sss_prob_, kBelowOne);
      const V3f l = cosine_local(Imath::V2f(x, u.y));
      const float cz = l.z;
      V3f wi = (l.x * t_ + l.y * b_ - cz * n_).normalized();
      if (wi.dot(ng_) >= 0.0f) wi = wi - 2.0f * wi.dot(ng_) * ng_;  // keep it inside the geometric surface
      out.wi = wi;
      out.pdf = sss_prob_ * cz / kPiF;
      out.weight = sss_weight_ / sss_prob_;
      out.subsurface = true;
      return cz > 0.0f;
    }
    const float x = std::clamp((u.x - sss_prob_) / (1.0f - sss_prob_), 0.0f, kBelowOne);
    return sample(Imath::V2f(x, u.y), out, true);
  }
  return sample(u, out, true);
}

bool Bsdf::sample(const Imath::V2f& u, BsdfSample& out, bool) const {
  constexpr float kBelowOne = 0.99999994f;
  float x;
  if (u.x < spec_weight_)
    x = u.x / spec_weight_;
  else
    x = spec_weight_ < 1.0f ? (u.x - spec_weight_) / (1.0f - spec_weight_) : 0.0f;
  return sample(u.x, Imath::V2f(std::clamp(x, 0.0f, kBelowOne), u.y), out);
}

V3f Bsdf::albedo() const {
  const float m = std::clamp(s_.metallic, 0.0f, 1.0f);
  const float eb_o = lookup2(tables().eb, wo_local_.z, table_r_);
  const V3f metal = f0_ * e_o_ + f90w_ * eb_o + ms_color_ * (1.0f - e_o_);
  if (s_.layer != SurfaceSample::Layer::Surface) {  // the surface colour the walk reproduces
    const V3f base(std::clamp(s_.base_color.x, 0.0f, 1.0f), std::clamp(s_.base_color.y, 0.0f, 1.0f),
                   std::clamp(s_.base_color.z, 0.0f, 1.0f));
    return base * (1.0f - m) + metal * m;
  }
  return diffuse_color_ + metal * m;
}

}  // namespace gt::render
