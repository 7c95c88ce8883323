// Render-free visual check for make_hand_model: a tiny z-buffer rasteriser that draws posed bone
// meshes (and optionally the backdrop) through a pinhole camera with simple Lambert shading, written
// as PNG with OpenImageIO. Only for looking at the model; the renderer proper is src/render.
#pragma once

#include "common/math.h"

#include "hand_model_bone_mesh.h"
#include "hand_model_layout.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace gt::handmodel {

struct PreviewItem {
  const MeshData* mesh = nullptr;
  Frame frame;  // mesh-local -> world
  Imath::V3f color{0.8f, 0.74f, 0.62f};
};

struct PreviewCamera {
  Imath::V3d eye{0, 0.12, 0.45}, target{0, 0.09, 0};
  double vfov_deg = 35.0;
  int width = 960, height = 540;
};

inline void write_preview_png(const std::string& path, const std::vector<PreviewItem>& items,
                              const PreviewCamera& cam) {
  using V = Imath::V3d;
  const V fwd = (cam.target - cam.eye).normalized();
  const V right = fwd.cross(V(0, 1, 0)).normalized();
  const V up = right.cross(fwd);
  const double f = 0.5 * cam.height / std::tan(0.5 * cam.vfov_deg * kPi / 180.0);
  const int W = cam.width, H = cam.height;
  std::vector<float> depth(size_t(W) * H, std::numeric_limits<float>::infinity());
  std::vector<float> rgb(size_t(W) * H * 3, 0.0f);
  for (size_t i = 0; i < depth.size(); ++i) {  // dark gradient background
    const float t = float(i / W) / H;
    rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = 0.08f + 0.06f * t;
  }
  const V light = V(-0.4, 0.6, 0.7).normalized();
  for (const auto& it : items) {
    const MeshData& m = *it.mesh;
    std::vector<V> sp(m.positions.size()), wn(m.positions.size());
    for (size_t v = 0; v < m.positions.size(); ++v) {
      const V p = it.frame.to_world(V(m.positions[v].x, m.positions[v].y, m.positions[v].z));
      wn[v] = it.frame.dir_to_world(V(m.normals[v].x, m.normals[v].y, m.normals[v].z));
      const V d = p - cam.eye;
      const double z = d.dot(fwd);
      sp[v] = V(0.5 * W + f * d.dot(right) / z, 0.5 * H - f * d.dot(up) / z, z);
    }
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const V &a = sp[m.indices[t]], &b = sp[m.indices[t + 1]], &c = sp[m.indices[t + 2]];
      if (a.z <= 0.01 || b.z <= 0.01 || c.z <= 0.01) continue;
      const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      if (std::abs(area) < 1e-12) continue;
      const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))));
      const int x1 = std::min(W - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
      const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}))));
      const int y1 = std::min(H - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5, py = y + 0.5;
          const double w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
          const double w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
          const double w2 = 1.0 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const float z = float(w0 * a.z + w1 * b.z + w2 * c.z);
          const size_t pix = size_t(y) * W + x;
          if (z >= depth[pix]) continue;
          depth[pix] = z;
          V n = (wn[m.indices[t]] * w0 + wn[m.indices[t + 1]] * w1 + wn[m.indices[t + 2]] * w2).normalized();
          const V to_eye = (cam.eye - (cam.eye + fwd * z)).normalized();
          if (n.dot(to_eye) < 0) n = -n;  // back faces shade like front faces
          const double diff = std::max(0.0, n.dot(light));
          const double rim = std::pow(1.0 - std::max(0.0, n.dot(-fwd)), 3.0);
          const double s = 0.18 + 0.72 * diff + 0.25 * rim;
          for (int k = 0; k < 3; ++k) rgb[3 * pix + k] = std::min(1.0f, float(it.color[k] * s));
        }
    }
  }
  std::vector<unsigned char> px(rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i)  // display encode (gamma 2.2 is plenty for a preview)
    px[i] = static_cast<unsigned char>(std::lround(255.0 * std::pow(std::clamp(rgb[i], 0.0f, 1.0f), 1.0 / 2.2)));
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error("cannot create PNG writer for " + path);
  OIIO::ImageSpec spec(W, H, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, px.data()) || !out->close())
    throw std::runtime_error("cannot write " + path + ": " + out->geterror());
}

}  // namespace gt::handmodel
