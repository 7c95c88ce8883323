// Distant environment light: a constant colour or a lat-long (equirectangular) HDR map, scaled by
// strength and rotated about +Y, importance-sampled by a 2-D piecewise-constant distribution over
// luminance * sin(theta) (pbrt-v4 section 12.5.2, ImageInfiniteLight with equal-area replaced by lat-long).
// Mapping: u = 0.5 + atan2(d.x, -d.z) / 2pi, v = acos(d.y) / pi, so the map's centre lies along -Z
// (in front of the default camera) and its top row is straight up; rotation_deg turns the map about +Y
// (right-handed: positive turns the map's -Z centre toward -X).
#pragma once

#include "render/distribution.h"
#include "render/texture.h"

#include <Imath/ImathVec.h>

#include <string>
#include <vector>

namespace gt::render {

struct EnvironmentDesc {
  enum class Type { Constant, Map } type = Type::Constant;
  Imath::V3f color{0, 0, 0};  // Constant: radiance W / (sr m^2) before strength
  float strength = 1.0f;
  std::string map_path;  // Map: absolute or working-directory-relative path of an HDR image (EXR...)
  float rotation_deg = 0.0f;
};

struct EnvironmentSample {
  Imath::V3f radiance{0, 0, 0};
  Imath::V3f dir{0, 0, 1};  // unit, toward the environment
  float pdf = 0;            // solid angle; 0 = no sample
};

class Environment {
 public:
  Environment() = default;  // black
  // Reads the map with OpenImageIO; throws gt::InputError(map_path, "", ...) if it cannot.
  explicit Environment(const EnvironmentDesc& desc);
  // From texels already in memory (tests, generated maps).
  Environment(Texture map, float strength, float rotation_deg);

  bool is_black() const { return black_; }
  bool is_constant() const { return map_.width == 0; }
  Imath::V3f eval(const Imath::V3f& dir) const;  // radiance arriving from direction dir (unit)
  // Importance-samples a direction toward the environment.
  EnvironmentSample sample(const Imath::V2f& u) const;
  float pdf(const Imath::V3f& dir) const;
  // eval(dir) and pdf(dir) together, from one direction-to-texel mapping (a BSDF ray that escapes).
  Imath::V3f eval(const Imath::V3f& dir, float& pdf_out) const;
  // Mean radiance luminance over the sphere (for light selection by power).
  float mean_luminance() const { return mean_luminance_; }

  // A map with a small, very bright part (a sun: texels above kBrightFactor times the mean luminance, holding
  // between 10% and 90% of the sampling weight) is also split into two disjoint parts, 0 = bright, 1 = the rest,
  // each with a distribution of its own, so that next-event estimation can sample both at every vertex
  // (LightSet makes them two lights) instead of choosing between them. parts() is 1 otherwise.
  static constexpr float kBrightFactor = 32.0f;
  int parts() const { return parts_; }
  // Share of the luminance * sin(theta) weight in part k (1 for the whole map).
  float part_share(int part) const { return part < 0 || parts_ == 1 ? 1.0f : part_share_[part]; }
  EnvironmentSample sample_part(const Imath::V2f& u, int part) const;
  // Density of dir under the distribution of the part its texel belongs to (written to part_out).
  float pdf_part(const Imath::V3f& dir, int& part_out) const;

 private:
  void build_distribution();
  Imath::V2f dir_to_uv(const Imath::V3f& d) const;
  Imath::V3f uv_to_dir(const Imath::V2f& uv) const;
  Imath::V3f texel(int x, int y) const;

  Imath::V3f color_{0, 0, 0};
  Texture map_;
  float strength_ = 1.0f;
  float rot_cos_ = 1.0f, rot_sin_ = 0.0f;
  bool black_ = true;
  float mean_luminance_ = 0.0f;
  Distribution2D dist_;
  int parts_ = 1;
  float part_share_[2] = {1.0f, 0.0f};
  Distribution2D part_dist_[2];
  std::vector<unsigned char> bright_;  // per texel (parts_ == 2): 1 if in part 0
  float texel_pdf(const Distribution2D& d, const Imath::V2f& uv) const;
  EnvironmentSample sample_from(const Distribution2D& d, const Imath::V2f& u) const;
};

inline float luminance(const Imath::V3f& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

}  // namespace gt::render
