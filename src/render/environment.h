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
};

inline float luminance(const Imath::V3f& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

}  // namespace gt::render
