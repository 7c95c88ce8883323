// Pinhole intrinsics and extrinsics of a render camera (render/camera_projection.h).
#include "render/camera_projection.h"

namespace gt::render {

namespace {
Intrinsics intrinsics_of_frame(const Camera& camera, int width, int height) {
  Intrinsics k;
  k.fx = k.fy = 0.5 * height / camera.tan_half_fov();
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}
}  // namespace

Intrinsics intrinsics(const Camera& camera, int width, int height) {
  const FilmWindow& w = camera.window();
  if (w.full_width > 0) {  // a crop: K of the full frame, moved and scaled to the window
    Crop c;
    c.x0 = w.x0;
    c.y0 = w.y0;
    c.size = w.size;
    c.out_size = width;
    (void)height;  // square window, square film
    return cropped(intrinsics_of_frame(camera, w.full_width, w.full_height), c);
  }
  return intrinsics_of_frame(camera, width, height);
}

Imath::M44d world_to_cv_camera(const Camera& camera) {
  Imath::M44d flip;
  flip.makeIdentity();
  flip[1][1] = -1;
  flip[2][2] = -1;
  return camera.world_to_camera() * flip;
}

Projection project(const Intrinsics& k, const Imath::M44d& world_to_cv, const Imath::V3d& world) {
  Projection p;
  p.camera = world * world_to_cv;
  p.in_front = p.camera.z > 1e-9;
  if (p.in_front) {
    p.u = k.fx * p.camera.x / p.camera.z + k.cx;
    p.v = k.fy * p.camera.y / p.camera.z + k.cy;
  }
  return p;
}

Intrinsics cropped(const Intrinsics& k, const Crop& crop) {
  const double s = crop.scale();
  return {k.fx * s, k.fy * s, (k.cx - crop.x0) * s, (k.cy - crop.y0) * s};
}

}  // namespace gt::render
