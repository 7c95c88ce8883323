// The pinhole model of a render camera for ground truth (docs/training-data.md): intrinsics K in pixels and
// world-to-camera extrinsics in the computer-vision convention (x right, y down, z forward, column vectors:
// [u v 1]^T ~ K (R X + t)), matching Camera::generate_ray exactly. Pixel coordinates are continuous with
// the top-left pixel's centre at (0.5, 0.5) (COCO); with depth of field this is the thin lens's centre ray.
// A crop (square window of the frame scaled to an output size) moves the principal point and scales K.
#pragma once

#include "render/camera.h"

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

namespace gt::render {

struct Intrinsics {
  double fx = 1, fy = 1, cx = 0, cy = 0;  // pixels
};

// Square pixels: fx = fy = height / (2 tan(fov_y / 2)); principal point at the image centre. With a film
// window (a crop, CameraDesc::window) K of the full frame is cropped() to it (width = the crop's out size).
Intrinsics intrinsics(const Camera& camera, int width, int height);

// World to computer-vision camera space as a row-vector Imath matrix (p_cam = p_world * M): the camera's
// OpenGL-style world_to_camera() with y and z negated.
Imath::M44d world_to_cv_camera(const Camera& camera);

struct Projection {
  Imath::V3d camera{0, 0, 0};  // computer-vision camera space, metres (z > 0 in front)
  double u = 0, v = 0;         // pixels (meaningless when !in_front)
  bool in_front = false;
};

Projection project(const Intrinsics& k, const Imath::M44d& world_to_cv, const Imath::V3d& world);

// A square crop: the window [x0, x0 + size) x [y0, y0 + size) of the frame (pixels, may reach outside),
// resampled to out_size x out_size. Pixel (u, v) of the frame maps to ((u - x0) s, (v - y0) s), s =
// out_size / size, and K to fx s, fy s, (cx - x0) s, (cy - y0) s.
struct Crop {
  double x0 = 0, y0 = 0, size = 1;
  int out_size = 1;
  double scale() const { return out_size / size; }
};
Intrinsics cropped(const Intrinsics& k, const Crop& crop);

}  // namespace gt::render
