// Pinhole intrinsics and extrinsics of a render camera (render/camera_projection.h).
#include "render/camera_projection.h"

namespace gt::render {

Intrinsics intrinsics(const Camera& camera, int width, int height) {
  Intrinsics k;
  k.fx = k.fy = 0.5 * height / camera.tan_half_fov();
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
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
