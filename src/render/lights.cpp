// Choosing lights for next-event estimation (pbrt-v4 section 12.6, power light sampler; light splitting
// into groups as Arnold samples every light). The lights themselves are render/light_types.
#include "render/lights.h"

#include "render/material.h"

#include <algorithm>
#include <type_traits>

namespace gt::render {

LightSet::LightSet(const TracingScene& scene, const std::vector<PunctualLight>& punctual,
                   const Environment& environment)
    : scene_(scene), environment_(environment) {
  const SceneGeometry& g = scene.geometry();
  for (const PunctualLight& l : punctual) {
    groups_.push_back(Group{static_cast<int>(lights_.size()), static_cast<int>(lights_.size()) + 1, {}});
    lights_.push_back(make_punctual_light(l));
  }
  tri_base_.assign(g.instances.size(), -1);
  rect_.assign(g.instances.size(), 0);
  inst_group_.assign(g.instances.size(), -1);
  for (size_t i = 0; i < g.instances.size(); ++i) {
    const Mesh& mesh = g.meshes[g.instances[i].mesh];
    const int m = mesh.material;
    const bool emissive =
        m >= 0 && m < static_cast<int>(g.materials.size()) ? g.materials[m].is_emissive() : Material{}.is_emissive();
    if (!emissive) continue;
    const unsigned tris = static_cast<unsigned>(mesh.indices.size() / 3);
    if (tris == 0) continue;
    const int first = static_cast<int>(lights_.size());
    tri_base_[i] = first;
    inst_group_[i] = static_cast<int>(groups_.size());
    // A still quad of constant emission is one rectangle light; anything else one light per triangle.
    const bool textured = m >= 0 && m < static_cast<int>(g.materials.size()) && g.materials[m].emissive_texture >= 0;
    if (g.instances[i].joint < 0 && !textured && RectangleLight::is_rectangle(mesh)) {
      rect_[i] = 1;
      groups_.push_back(Group{first, first + 1, {}});
      lights_.emplace_back(RectangleLight(static_cast<int>(i)));
      continue;
    }
    groups_.push_back(Group{first, first + static_cast<int>(tris), {}});
    for (unsigned t = 0; t < tris; ++t) lights_.emplace_back(TriangleLight(static_cast<int>(i), t));
  }
  // A constant environment is no light here: BSDF sampling alone finds it. Measured on the environment
  // preset (a bright sky over the hand and backdrop, Lambertian, 4 spp, 320x240): rel. RMSE 0.067 with BSDF
  // sampling alone, 0.126 with one cosine-distributed NEE sample per vertex added under MIS (Cycles: 0.094).
  // The light sample sees sky or nothing, while the BSDF's ray sees sky or the lit surface that hides it,
  // about as bright; uniform sphere samples would get MIS weights near zero against any lobe anyway.
  // Where the surfaces are darker than the sky, the integrator adds a cosine-distributed sky sample of its own,
  // weighted by the scene's mean albedo (PathIntegrator::environment_nee, only when there is no light here).
  if (!environment_.is_black() && !environment_.is_constant()) {
    env_index_ = static_cast<int>(lights_.size());
    if (environment_.parts() == 2) {
      // A sun and the rest of the map: two lights, two groups, each sampled at every vertex when light
      // sampling splits (environment.h). hdri preset, 4 spp: rel. RMSE 0.254 -> 0.086 (docs/cycles-benchmark.md).
      lights_.emplace_back(EnvironmentLight(environment_, 0));
      lights_.emplace_back(EnvironmentLight(environment_, 1));
      groups_.push_back(Group{env_index_, env_index_ + 1, {}});
      groups_.push_back(Group{env_index_ + 1, env_index_ + 2, {}});
      env_parts_ = 2;
    } else {
      lights_.emplace_back(EnvironmentLight(environment_));
      groups_.push_back(Group{env_index_, env_index_ + 1, {}});
    }
  }
  update();
}

float LightSet::power(const Light& light) const {
  return std::visit(
      [&](const auto& l) -> float {
        using T = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<T, PointLight> || std::is_same_v<T, SpotLight>)
          return l.power();
        else if constexpr (std::is_same_v<T, TriangleLight> || std::is_same_v<T, RectangleLight>)
          return l.power(scene_);
        else
          return l.power(scene_radius_);
      },
      light);
}

void LightSet::update() {
  const Imath::Box3f b = scene_.bounds();
  scene_radius_ = b.isEmpty() ? 1.0f : std::max(0.5f * (b.max - b.min).length(), 1e-3f);
  std::vector<float> powers(lights_.size(), 0.0f);
  for (size_t k = 0; k < lights_.size(); ++k) {
    if (auto* t = std::get_if<TriangleLight>(&lights_[k])) t->update(scene_);
    if (auto* r = std::get_if<RectangleLight>(&lights_[k])) r->update(scene_);
    powers[k] = power(lights_[k]);
  }
  select_ = Distribution1D(powers);
  for (Group& gr : groups_)
    gr.within = Distribution1D(std::vector<float>(powers.begin() + gr.first, powers.begin() + gr.end));
}

std::optional<LightSample> LightSet::sample_group(int gi, const Imath::V3f& p, const Imath::V2f& u, float time,
                                                  const Imath::V3f& n) const {
  const Group& gr = groups_[gi];
  if (gr.end - gr.first == 1) return sample_chosen(gr.first, 1.0f, p, u, time, n);
  const Distribution1D::Discrete d = gr.within.sample_discrete(u.x);
  return sample_chosen(gr.first + d.index, d.pmf, p, Imath::V2f(d.remapped, u.y), time, n);
}

std::optional<LightSample> LightSet::sample(const Imath::V3f& p, const Imath::V2f& u, float time,
                                            const Imath::V3f& n) const {
  if (lights_.empty()) return std::nullopt;
  const Distribution1D::Discrete d = select_.sample_discrete(u.x);
  return sample_chosen(d.index, d.pmf, p, Imath::V2f(d.remapped, u.y), time, n);
}

std::optional<LightSample> LightSet::sample_chosen(int k, float pmf, const Imath::V3f& p, const Imath::V2f& u,
                                                   float time, const Imath::V3f& n) const {
  if (!(pmf > 0)) return std::nullopt;
  return std::visit(
      [&](const auto& l) -> std::optional<LightSample> {
        using T = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<T, PointLight> || std::is_same_v<T, SpotLight>)
          return l.sample(p, pmf);
        else if constexpr (std::is_same_v<T, DirectionalLight>)
          return l.sample(pmf);
        else if constexpr (std::is_same_v<T, TriangleLight>)
          return l.sample(scene_, p, u, time, pmf);
        else if constexpr (std::is_same_v<T, RectangleLight>)
          return l.sample(scene_, p, n, u, pmf);
        else
          return l.sample(u, pmf);
      },
      lights_[k]);
}

Imath::V3f LightSet::emitted(int inst, const SurfacePoint& sp, const Imath::V3f& wo) const {
  return TriangleLight::emitted(scene_, inst, sp, wo);
}

float LightSet::pdf_emitter(int inst, unsigned prim, const Imath::V3f& from, const SurfacePoint& sp, float time,
                            bool split, const Imath::V3f& n) const {
  const int base = tri_base_[inst];
  if (base < 0) return 0.0f;
  if (rect_[inst]) {
    const float pmf = split ? 1.0f : select_.pmf(base);
    return std::get<RectangleLight>(lights_[base]).pdf(from, n, sp, pmf);
  }
  const float pmf = split ? groups_[inst_group_[inst]].within.pmf(static_cast<int>(prim))
                          : select_.pmf(base + static_cast<int>(prim));
  return std::get<TriangleLight>(lights_[base + static_cast<int>(prim)]).pdf(scene_, from, sp, time, pmf);
}

float LightSet::environment_pdf_scale(bool split) const {
  if (env_index_ < 0) return 0.0f;
  return split ? 1.0f : select_.pmf(env_index_);
}

float LightSet::pdf_environment(const Imath::V3f& dir, bool split) const {
  if (env_index_ < 0) return 0.0f;
  if (env_parts_ == 2) {
    // The part dir's texel belongs to (the other part's density there is zero).
    int part;
    const float p = environment_.pdf_part(dir, part);
    return split ? p : select_.pmf(env_index_ + part) * p;
  }
  const auto& env = std::get<EnvironmentLight>(lights_[env_index_]);
  if (split) return env.pdf(dir);
  return select_.pmf(env_index_) * env.pdf(dir);
}

}  // namespace gt::render
