// Thin-lens perspective camera (pbrt-v4 section 5.2.3); concentric disc mapping (Shirley-Chiu 1997).
#include "render/camera.h"

#include "common/math.h"

#include <cmath>
#include <stdexcept>

namespace gt::render {

namespace {
Imath::V2f concentric_disc(const Imath::V2f& u) {
  const float x = 2.0f * u.x - 1.0f, y = 2.0f * u.y - 1.0f;
  if (x == 0 && y == 0) return {0, 0};
  constexpr float kPiOver4 = kPiF / 4;
  float r, theta;
  if (std::abs(x) > std::abs(y)) {
    r = x;
    theta = kPiOver4 * (y / x);
  } else {
    r = y;
    theta = 2 * kPiOver4 - kPiOver4 * (x / y);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}
}  // namespace

Camera::Camera(const CameraDesc& d, int width, int height) {
  const Imath::V3d fwd = d.look_at - d.position;
  const double dist = fwd.length();
  if (!(dist > 0)) throw std::invalid_argument("camera look_at equals position");
  const FilmWindow& w = d.window;
  if (w.full_width > 0) {
    if (!(w.full_height > 0 && w.size > 0)) throw std::invalid_argument("camera film window is empty");
    init(d.position, fwd / dist, d.up, d.fov_deg * kPi / 180.0, w.full_width, w.full_height, d.f_stop,
         d.focus_m > 0 ? d.focus_m : dist);
    window_ = w;
    win_x0_ = static_cast<float>(w.x0);
    win_y0_ = static_cast<float>(w.y0);
    win_sx_ = static_cast<float>(w.size / width);
    win_sy_ = static_cast<float>(w.size / height);
    film_width_ = width;
    film_height_ = height;
    return;
  }
  init(d.position, fwd / dist, d.up, d.fov_deg * kPi / 180.0, width, height, d.f_stop,
       d.focus_m > 0 ? d.focus_m : dist);
}

Camera Camera::from_gltf(const GltfCamera& cam, int width, int height, double f_stop, double focus_m) {
  Camera c;
  const Imath::V3d pos = Imath::V3d(0, 0, 0) * cam.world;
  Imath::V3d fwd, up;
  cam.world.multDirMatrix(Imath::V3d(0, 0, -1), fwd);
  cam.world.multDirMatrix(Imath::V3d(0, 1, 0), up);
  if (!(fwd.length() > 0)) throw std::invalid_argument("glTF camera '" + cam.name + "' has a singular transform");
  c.init(pos, fwd.normalized(), up, cam.yfov_rad, width, height, f_stop, focus_m > 0 ? focus_m : 1.0);
  return c;
}

void Camera::init(const Imath::V3d& pos, const Imath::V3d& fwd, const Imath::V3d& up, double fov_rad, int width,
                  int height, double f_stop, double focus_m) {
  Imath::V3d right = fwd.cross(up);
  if (!(right.length() > 1e-9)) throw std::invalid_argument("camera up is parallel to the view direction");
  right.normalize();
  const Imath::V3d true_up = right.cross(fwd);
  const Imath::M44d cam_to_world(right.x, right.y, right.z, 0, true_up.x, true_up.y, true_up.z, 0, -fwd.x, -fwd.y,
                                 -fwd.z, 0, pos.x, pos.y, pos.z, 1);
  world_to_camera_ = cam_to_world.inverse();
  tan_half_fov_ = std::tan(0.5 * fov_rad);
  aspect_ratio_ = static_cast<double>(width) / height;
  position_ = Imath::V3f(pos);
  forward_ = Imath::V3f(fwd);
  right_ = Imath::V3f(right);
  up_ = Imath::V3f(true_up);
  tan_half_y_ = static_cast<float>(std::tan(0.5 * fov_rad));
  aspect_ = static_cast<float>(width) / static_cast<float>(height);
  inv_width_ = 1.0f / static_cast<float>(width);
  inv_height_ = 1.0f / static_cast<float>(height);
  focal_length_ = static_cast<float>(0.5 * kFilmBackHeightM / std::tan(0.5 * fov_rad));
  aperture_radius_ = f_stop > 0 ? static_cast<float>(focal_length_ / (2.0 * f_stop)) : 0.0f;
  focus_distance_ = static_cast<float>(focus_m);
}

Imath::M44d Camera::world_to_ndc() const {
  const double t = tan_half_fov_, aspect = aspect_ratio_;
  const double n = 0.01, f = 100.0;
  const Imath::M44d proj(1.0 / (aspect * t), 0, 0, 0, 0, 1.0 / t, 0, 0, 0, 0, -(f + n) / (f - n), -1, 0, 0,
                         -2.0 * f * n / (f - n), 0);
  if (window_.full_width <= 0) return world_to_camera_ * proj;
  // NDC of the crop, an affine map of the full frame's NDC (applied to clip coordinates, before the divide):
  // u = (x + 1) W / 2, u' = (u - x0) s, x' = 2 u' / w_film - 1 (y likewise, pixel rows downward).
  const double W = window_.full_width, H = window_.full_height;
  const double sx = film_width_ / window_.size, sy = film_height_ / window_.size;
  Imath::M44d crop;  // row vectors: x' = a x + b w
  crop[0][0] = sx * W / film_width_;
  crop[3][0] = sx * W / film_width_ - 2.0 * sx * window_.x0 / film_width_ - 1.0;
  crop[1][1] = sy * H / film_height_;
  crop[3][1] = 1.0 - sy * H / film_height_ + 2.0 * sy * window_.y0 / film_height_;
  // The clip w of this projection is -z (column 3), so b multiplies column 3: move the offsets there.
  Imath::M44d m = world_to_camera_ * proj;
  Imath::M44d out = m;
  for (int r = 0; r < 4; ++r) {
    out[r][0] = crop[0][0] * m[r][0] + crop[3][0] * m[r][3];
    out[r][1] = crop[1][1] * m[r][1] + crop[3][1] * m[r][3];
  }
  return out;
}

void Camera::generate_ray(float px, float py, const Imath::V2f& lens, Imath::V3f& origin, Imath::V3f& dir) const {
  px = win_x0_ + px * win_sx_;
  py = win_y0_ + py * win_sy_;
  const float sx = (2.0f * px * inv_width_ - 1.0f) * tan_half_y_ * aspect_;
  const float sy = (1.0f - 2.0f * py * inv_height_) * tan_half_y_;
  Imath::V3f d = forward_ + right_ * sx + up_ * sy;  // reaches the plane at distance 1 along forward
  if (aperture_radius_ > 0) {
    const Imath::V3f focus_point = position_ + d * focus_distance_;
    const Imath::V2f l = concentric_disc(lens) * aperture_radius_;
    origin = position_ + right_ * l.x + up_ * l.y;
    dir = (focus_point - origin).normalized();
  } else {
    origin = position_;
    dir = d.normalized();
  }
}

}  // namespace gt::render
