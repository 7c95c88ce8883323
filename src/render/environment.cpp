// Lat-long environment light with luminance * sin(theta) importance sampling (pbrt-v4 section 12.5.2).
// Lookups are nearest-texel so the sampled density matches the radiance exactly (piecewise constant).
#include "render/environment.h"
#include "common/math.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/printable.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

namespace gt::render {

namespace {}

Environment::Environment(const EnvironmentDesc& desc) {
  strength_ = desc.strength;
  const float rot = desc.rotation_deg * kPiF / 180.0f;
  rot_cos_ = std::cos(rot);
  rot_sin_ = std::sin(rot);
  if (desc.type == EnvironmentDesc::Type::Constant) {
    color_ = desc.color;
    black_ = !(luminance(color_) * strength_ > 0) && !(std::max({color_.x, color_.y, color_.z}) * strength_ > 0);
    mean_luminance_ = luminance(color_) * strength_;
    return;
  }
  // Opened once and checked as opened (issue 18: a symlink swapped after the scene's check is refused);
  // OpenImageIO reads that very file through /proc/self/fd/N, its reader chosen by the map's extension.
  // OpenImageIO's messages name the file they opened: the error's file part names it already.
  const OpenedFile file = open_confined(desc.map_path, "", desc.map_path);
  const std::string proc = file.proc_path();
  const auto oiio_error = [&](std::string text) {
    text = without_name(without_name(std::move(text), proc), desc.map_path);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    return text.empty() ? std::string("unknown error") : text;
  };
  auto in = OIIO::ImageInput::create(desc.map_path);
  if (!in) throw InputError(desc.map_path, "", "cannot read environment map: " + oiio_error(OIIO::geterror()));
  OIIO::ImageSpec opened;
  if (!in->open(proc, opened))
    throw InputError(desc.map_path, "", "cannot read environment map: " + oiio_error(in->geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 2 || spec.height < 1 || spec.nchannels < 1)
    throw InputError(desc.map_path, "", "environment map has no pixels");
  // The header's size against the limit before the pixels are allocated (issue 18).
  check_limit(desc.map_path, "", "environment_mpixels", int64_t{spec.width} * spec.height,
              "environment map of " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " pixels");
  Texture t;
  t.width = spec.width;
  t.height = spec.height;
  t.channels = std::min(spec.nchannels, 3);
  t.texels.resize(static_cast<size_t>(t.width) * t.height * t.channels);
  if (!in->read_image(0, 0, 0, t.channels, OIIO::TypeDesc::FLOAT, t.texels.data()))
    throw InputError(desc.map_path, "", "cannot decode environment map: " + oiio_error(in->geterror()));
  for (float& f : t.texels)
    if (!std::isfinite(f) || f < 0) f = 0.0f;  // negative or NaN texels would break sampling
  map_ = std::move(t);
  build_distribution();
}

Environment::Environment(Texture map, float strength, float rotation_deg) : map_(std::move(map)), strength_(strength) {
  const float rot = rotation_deg * kPiF / 180.0f;
  rot_cos_ = std::cos(rot);
  rot_sin_ = std::sin(rot);
  build_distribution();
}

Imath::V3f Environment::texel(int x, int y) const {
  const float* t = &map_.texels[(static_cast<size_t>(y) * map_.width + x) * map_.channels];
  if (map_.channels >= 3) return {t[0], t[1], t[2]};
  if (map_.channels == 2) return {t[0], t[0], t[0]};
  return {t[0], t[0], t[0]};
}

void Environment::build_distribution() {
  const int w = map_.width, h = map_.height;
  std::vector<float> weights(static_cast<size_t>(w) * h);
  double lum_sum = 0, weight_sum = 0;
  for (int y = 0; y < h; ++y) {
    const float sin_theta = std::sin(kPiF * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
    for (int x = 0; x < w; ++x) {
      const float l = luminance(texel(x, y));
      weights[static_cast<size_t>(y) * w + x] = l * sin_theta;
      lum_sum += static_cast<double>(l) * sin_theta;
      weight_sum += sin_theta;
    }
  }
  mean_luminance_ = static_cast<float>(lum_sum / std::max(weight_sum, 1e-30)) * strength_;
  black_ = !(lum_sum > 0) || !(strength_ > 0);
  dist_ = Distribution2D(weights, w, h);

  // The bright part (environment.h): disjoint texel sets, each its own distribution.
  parts_ = 1;
  bright_.clear();
  if (black_) return;
  const double threshold = kBrightFactor * lum_sum / std::max(weight_sum, 1e-30);
  std::vector<float> bright(weights.size(), 0.0f), rest(weights.size(), 0.0f);
  std::vector<unsigned char> is_bright(weights.size(), 0);
  double bright_sum = 0, rest_sum = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (luminance(texel(x, y)) > threshold) {
        bright[i] = weights[i];
        is_bright[i] = 1;
        bright_sum += weights[i];
      } else {
        rest[i] = weights[i];
        rest_sum += weights[i];
      }
    }
  const double share = bright_sum / std::max(bright_sum + rest_sum, 1e-30);
  if (!(share >= 0.1 && share <= 0.9)) return;
  parts_ = 2;
  part_share_[0] = static_cast<float>(share);
  part_share_[1] = static_cast<float>(1.0 - share);
  part_dist_[0] = Distribution2D(bright, w, h);
  part_dist_[1] = Distribution2D(rest, w, h);
  bright_ = std::move(is_bright);
}

float Environment::texel_pdf(const Distribution2D& d, const Imath::V2f& uv) const {
  const float sin_theta = std::sin(uv.y * kPiF);
  if (!(sin_theta > 0)) return 0.0f;
  return d.pdf(uv) / (2 * kPiF * kPiF * sin_theta);
}

EnvironmentSample Environment::sample_part(const Imath::V2f& u, int part) const {
  if (parts_ == 1 || part < 0) return sample(u);
  return sample_from(part_dist_[part], u);
}

float Environment::pdf_part(const Imath::V3f& dir, int& part_out) const {
  part_out = 0;
  if (parts_ == 1) return pdf(dir);
  const Imath::V2f uv = dir_to_uv(dir);
  const int x = std::min(static_cast<int>(uv.x * map_.width), map_.width - 1);
  const int y = std::min(static_cast<int>(uv.y * map_.height), map_.height - 1);
  part_out = bright_[static_cast<size_t>(y) * map_.width + x] ? 0 : 1;
  return texel_pdf(part_dist_[part_out], uv);
}

Imath::V2f Environment::dir_to_uv(const Imath::V3f& d) const {
  // Undo the map rotation about +Y.
  const float x = rot_cos_ * d.x - rot_sin_ * d.z;
  const float z = rot_sin_ * d.x + rot_cos_ * d.z;
  float u = 0.5f + std::atan2(x, -z) / (2 * kPiF);
  float v = std::atan2(std::sqrt(x * x + z * z), d.y) / kPiF;  // precise near the poles, unlike acos
  u = u - std::floor(u);
  return {std::min(u, 0.99999994f), std::min(v, 0.99999994f)};
}

Imath::V3f Environment::uv_to_dir(const Imath::V2f& uv) const {
  const float phi = (uv.x - 0.5f) * 2 * kPiF, theta = uv.y * kPiF;
  const float st = std::sin(theta);
  const float x = st * std::sin(phi), z = -st * std::cos(phi), y = std::cos(theta);
  // Apply the rotation (inverse of dir_to_uv's).
  return {rot_cos_ * x + rot_sin_ * z, y, -rot_sin_ * x + rot_cos_ * z};
}

Imath::V3f Environment::eval(const Imath::V3f& dir) const {
  if (black_) return {0, 0, 0};
  if (is_constant()) return color_ * strength_;
  const Imath::V2f uv = dir_to_uv(dir);
  const int x = std::min(static_cast<int>(uv.x * map_.width), map_.width - 1);
  const int y = std::min(static_cast<int>(uv.y * map_.height), map_.height - 1);
  return texel(x, y) * strength_;
}

Imath::V3f Environment::eval(const Imath::V3f& dir, float& pdf_out) const {
  pdf_out = 0.0f;
  if (black_) return {0, 0, 0};
  if (is_constant()) {
    pdf_out = 1.0f / (4 * kPiF);
    return color_ * strength_;
  }
  const Imath::V2f uv = dir_to_uv(dir);
  const int x = std::min(static_cast<int>(uv.x * map_.width), map_.width - 1);
  const int y = std::min(static_cast<int>(uv.y * map_.height), map_.height - 1);
  const float sin_theta = std::sin(uv.y * kPiF);
  if (sin_theta > 0) pdf_out = dist_.pdf(uv) / (2 * kPiF * kPiF * sin_theta);
  return texel(x, y) * strength_;
}

EnvironmentSample Environment::sample(const Imath::V2f& u) const {
  EnvironmentSample s;
  if (black_) return s;
  if (is_constant()) {
    const float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPiF * u.y;
    s.dir = Imath::V3f(r * std::cos(phi), r * std::sin(phi), z);
    s.pdf = 1.0f / (4 * kPiF);
    s.radiance = color_ * strength_;
    return s;
  }
  return sample_from(dist_, u);
}

EnvironmentSample Environment::sample_from(const Distribution2D& dist, const Imath::V2f& u) const {
  EnvironmentSample s;
  const Distribution2D::Sample m = dist.sample(u);
  const Imath::V2f uv = m.uv;
  const float sin_theta = std::sin(uv.y * kPiF);
  if (!(m.pdf > 0) || !(sin_theta > 0)) return s;
  s.dir = uv_to_dir(uv);
  s.pdf = m.pdf / (2 * kPiF * kPiF * sin_theta);
  // The sampled texel's radiance: the one whose density m.pdf is (eval(s.dir) would map the direction back
  // through two atan2, to the same texel except within rounding of its edges).
  const int x = std::min(static_cast<int>(uv.x * map_.width), map_.width - 1);
  const int y = std::min(static_cast<int>(uv.y * map_.height), map_.height - 1);
  s.radiance = texel(x, y) * strength_;
  return s;
}

float Environment::pdf(const Imath::V3f& dir) const {
  if (black_) return 0.0f;
  if (is_constant()) return 1.0f / (4 * kPiF);
  const Imath::V2f uv = dir_to_uv(dir);
  const float sin_theta = std::sin(uv.y * kPiF);
  if (!(sin_theta > 0)) return 0.0f;
  return dist_.pdf(uv) / (2 * kPiF * kPiF * sin_theta);
}

}  // namespace gt::render
