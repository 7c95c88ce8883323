// Perspective camera with thin-lens depth of field (pbrt-v4 PerspectiveCamera, section 5.2.3).
// Vertical field of view; lens model assumes a 36 x 24 mm ("full frame") film back, so the focal length
// is f = 12 mm / tan(fov_y / 2) and the aperture radius of f-number N is f / (2 N).
#pragma once

#include "render/scene_geometry.h"

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <string>

namespace gt::render {

inline constexpr double kFilmBackHeightM = 0.024;  // 36 x 24 mm film back

// A crop of a larger film (training crops around the hand, pipeline/render_job): the field of view and
// principal point are those of a full_width x full_height frame, and the film rendered is its square window
// [x0, x0 + size) x [y0, y0 + size) (pixels, may reach outside the frame) resampled to the render
// resolution. full_width 0: no window (the film is the whole frame).
struct FilmWindow {
  int full_width = 0, full_height = 0;
  double x0 = 0, y0 = 0, size = 0;
};

struct CameraDesc {
  Imath::V3d position{0, 0.12, 0.45};
  Imath::V3d look_at{0, 0.09, 0};
  Imath::V3d up{0, 1, 0};
  double fov_deg = 35.0;    // vertical
  double f_stop = 0.0;      // 0 = pinhole
  double focus_m = 0.0;     // focus distance; 0 = distance from position to look_at
  std::string gltf_camera;  // non-empty: use the glTF camera of that name (position/look_at/up/fov ignored)
  FilmWindow window;        // a crop of a larger frame (scene camera only)
};

class Camera {
 public:
  Camera() = default;
  // Throws std::invalid_argument for a degenerate view (look_at == position, up parallel to the view).
  Camera(const CameraDesc& desc, int width, int height);
  // From a glTF camera (looks down its local -Z, +Y up); f_stop/focus_m as in CameraDesc.
  static Camera from_gltf(const GltfCamera& cam, int width, int height, double f_stop, double focus_m);

  // Ray through film position (px, py) in pixels (origin top-left, y down), lens sample in [0,1)^2.
  // dir is unit.
  void generate_ray(float px, float py, const Imath::V2f& lens, Imath::V3f& origin, Imath::V3f& dir) const;

  const Imath::V3f& position() const { return position_; }
  const Imath::V3f& forward() const { return forward_; }
  float focal_length_m() const { return focal_length_; }
  float aperture_radius_m() const { return aperture_radius_; }
  float focus_distance_m() const { return focus_distance_; }
  // tan of half the vertical field of view (render/camera_projection.h derives K from it).
  double tan_half_fov() const { return tan_half_fov_; }

  // The camera as OpenEXR's standard attributes describe it (Imath row vectors, p_cam = p_world * M):
  // world to camera space (looking down -Z, +Y up), and world to NDC [-1, 1]^2 by an OpenGL-style
  // perspective with near 0.01 m, far 100 m. The same basis generate_ray uses, in double precision.
  const Imath::M44d& world_to_camera() const { return world_to_camera_; }
  // (With a film window: NDC of the rendered crop.)
  Imath::M44d world_to_ndc() const;
  // The crop window of CameraDesc::window (full_width 0: none) and the film's own size in pixels.
  const FilmWindow& window() const { return window_; }

 private:
  void init(const Imath::V3d& pos, const Imath::V3d& fwd, const Imath::V3d& up, double fov_rad, int width, int height,
            double f_stop, double focus_m);
  Imath::V3f position_{0, 0, 0}, forward_{0, 0, -1}, right_{1, 0, 0}, up_{0, 1, 0};
  float tan_half_y_ = 0.3f, aspect_ = 1.0f;
  float inv_width_ = 1.0f, inv_height_ = 1.0f;
  float focal_length_ = 0.05f, aperture_radius_ = 0.0f, focus_distance_ = 1.0f;
  Imath::M44d world_to_camera_;
  double tan_half_fov_ = 0.3, aspect_ratio_ = 1.0;  // double-precision copies for world_to_ndc()
  FilmWindow window_;
  int film_width_ = 1, film_height_ = 1;
  float win_x0_ = 0, win_y0_ = 0, win_sx_ = 1, win_sy_ = 1;  // full-frame pixel = win_x0_ + px * win_sx_
};

}  // namespace gt::render
