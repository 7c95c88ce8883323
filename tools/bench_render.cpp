// bench_render: seconds per frame and rays per second of the path tracer on a posed hand (default
// models/hand-bones.glb in its rest pose, else a synthetic ellipsoid-bone hand, or a scene file's frame
// posed by the pipeline with --scene) at 1280x720, beside raw Embree rtcIntersect1 / rtcIntersect8
// throughput on the same scene (coherent camera rays and incoherent random rays). Optionally writes the
// frame as an sRGB PNG to look at.
#include "hand_model_layout.h"
#include "common/math.h"

#include "formats/gltf_scene.h"
#include "formats/gltf_skeleton.h"
#include "hand/skeleton.h"
#include "pipeline/frame_pose.h"
#include "pipeline/scene_file.h"
#include "render/camera.h"
#include "render/embree_device.h"
#include "render/embree_scene.h"
#include "render/renderer.h"
#include "render/sampler.h"

#include <CLI/CLI.hpp>
#include <OpenImageIO/imageio.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tiny_gltf.h>

#include <atomic>
#include <ctime>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

namespace {

using namespace gt;
using Clock = std::chrono::steady_clock;

// Process CPU seconds (all threads): the machine is shared, so wall time alone misleads.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Ellipsoid bone between a joint and its child, in the joint's local frame (-Z along the bone).
render::Mesh bone_mesh(double length, double radius) {
  render::Mesh m;
  m.name = "bone";
  const int rings = 24, seg = 32;
  const float a = static_cast<float>(0.5 * length + 0.6 * radius), r = static_cast<float>(radius);
  for (int i = 0; i <= rings; ++i) {
    const float th = kPiF * i / rings;
    for (int j = 0; j <= seg; ++j) {
      const float ph = 2 * kPiF * j / seg;
      const Imath::V3f n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      m.positions.push_back({n.x * r, n.y * r, n.z * a - static_cast<float>(0.5 * length)});
      m.normals.push_back(Imath::V3f(n.x / r, n.y / r, n.z / a).normalized());
    }
  }
  for (uint32_t i = 0; i < static_cast<uint32_t>(rings); ++i)
    for (uint32_t j = 0; j < static_cast<uint32_t>(seg); ++j) {
      const uint32_t p = i * (seg + 1) + j, q = p + 1, s = p + seg + 1, t = s + 1;
      m.indices.insert(m.indices.end(), {p, s, q, q, s, t});
    }
  return m;
}

struct PosedScene {
  render::SceneGeometry geometry;
  std::vector<Imath::M44d> world;  // per instance
  std::string source;
  std::optional<render::RenderParts> parts;  // a scene file's camera, lights and settings
};

// Frame `frame` of a scene file as the render command poses it (pipeline/frame_pose.h), shutter closed.
PosedScene scene_frame(const std::string& path, int frame) {
  PosedScene s;
  const auto scene = pipeline::load_scene(path);
  s.source = path + " frame " + std::to_string(frame);
  s.geometry = pipeline::scene_geometry(*scene);
  render::RenderSettings still = scene->render.settings;
  still.shutter = 0;
  for (const auto& steps : pipeline::instance_transforms(*scene, s.geometry, still, frame)) s.world.push_back(steps[0]);
  s.parts = scene->render;
  return s;
}

PosedScene synthetic_hand() {
  PosedScene s;
  s.source = "synthetic ellipsoid-bone hand";
  const handmodel::HandLayout layout{handmodel::HandModelParams{}};
  const auto frames = handmodel::solve_pose(layout, handmodel::PoseDeg{});
  render::Material bone;
  bone.name = "bone";
  bone.base_color_factor = {0.85f, 0.8f, 0.7f, 1};
  bone.metallic_factor = 0;
  bone.roughness_factor = 0.5f;
  s.geometry.materials.push_back(bone);
  for (int j = 0; j < kJointCount; ++j) {
    if (layout.length(j) <= 0) continue;
    render::Mesh m = bone_mesh(layout.length(j), j == 0 ? 0.012 : 0.0065);
    m.material = 0;
    render::MeshInstance inst;
    inst.mesh = static_cast<int>(s.geometry.meshes.size());
    inst.joint = j;
    s.geometry.meshes.push_back(std::move(m));
    s.geometry.instances.push_back(inst);
    const handmodel::Frame& f = frames[j];
    s.world.push_back(Imath::M44d(f.x.x, f.x.y, f.x.z, 0, f.y.x, f.y.y, f.y.z, 0, f.z.x, f.z.y, f.z.z, 0, f.origin.x,
                                  f.origin.y, f.origin.z, 1));
  }
  return s;
}

PosedScene gltf_hand(const std::string& path) {
  PosedScene s;
  s.source = path;
  const tinygltf::Model model = formats::load_gltf_model(path);
  s.geometry = formats::load_gltf_geometry(model, path);
  const formats::HandSkeletonGltf hs = formats::skeleton_from_gltf(model, path);
  const BonePose pose = hs.skeleton.rest_pose();
  for (const render::MeshInstance& inst : s.geometry.instances)
    s.world.push_back(inst.joint >= 0 ? inst.offset * pose.world[inst.joint] : inst.offset);
  return s;
}

void write_png(const render::FrameBuffers& fb, const std::string& path) {
  std::vector<unsigned char> px(static_cast<size_t>(fb.width) * fb.height * 3);
  for (size_t i = 0; i < static_cast<size_t>(fb.width) * fb.height; ++i)
    for (int c = 0; c < 3; ++c) {
      const float l = std::max(0.0f, fb.rgba[4 * i + c]);
      const float e = l <= 0.0031308f ? 12.92f * l : 1.055f * std::pow(l, 1 / 2.4f) - 0.055f;
      px[3 * i + c] = static_cast<unsigned char>(std::lround(std::clamp(e, 0.0f, 1.0f) * 255));
    }
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(fb.width, fb.height, 3, OIIO::TypeDesc::UINT8);
  if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, px.data()))
    throw std::runtime_error("cannot write " + path);
  out->close();
}

// Raw Embree throughput on the same scene: camera rays (coherent) and random rays through the hand's
// bounds (incoherent), rtcIntersect1 and rtcIntersect8.
void raw_embree(const render::SceneGeometry& g, const std::vector<Imath::M44d>& world, const render::CameraDesc& cd,
                int w, int h) {
  render::EmbreeDevice device;
  render::TracingScene scene(device, g);
  std::vector<std::vector<Imath::M44d>> xf;
  for (const auto& m : world) xf.push_back({m});
  scene.set_instance_transforms(xf);
  const render::Camera cam(cd, w, h);
  const Imath::Box3f b = scene.bounds();
  const int reps = 4;
  const size_t n = static_cast<size_t>(w) * h;
  auto ray_at = [&](size_t i, bool coherent, Imath::V3f& o, Imath::V3f& d) {
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    if (coherent) {
      cam.generate_ray(x + 0.5f, y + 0.5f, {0.5f, 0.5f}, o, d);
      return;
    }
    render::PixelSampler s(1, 0, x, y, 0);
    const Imath::V2f a = s.next_2d(), c = s.next_2d(), e = s.next_2d();
    o = b.min + (b.max - b.min) * Imath::V3f(a.x, a.y, c.x);
    const float z = 1 - 2 * c.y, r = std::sqrt(std::max(0.0f, 1 - z * z)), ph = 6.2831853f * e.x;
    d = Imath::V3f(r * std::cos(ph), r * std::sin(ph), z);
  };
  for (bool coherent : {true, false}) {
    for (int width : {1, 8}) {
      std::atomic<uint64_t> hits{0};
      const auto t0 = Clock::now();
      const double c0 = cpu_seconds();
      for (int rep = 0; rep < reps; ++rep) {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n / 8), [&](const tbb::blocked_range<size_t>& r) {
          RTCIntersectContext ctx;
          rtcInitIntersectContext(&ctx);
          ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
          uint64_t local = 0;
          for (size_t blk = r.begin(); blk != r.end(); ++blk) {
            if (width == 1) {
              for (int k = 0; k < 8; ++k) {
                Imath::V3f o, d;
                ray_at(blk * 8 + k, coherent, o, d);
                RTCRayHit rh{};
                rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
                rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
                rh.ray.tfar = 1e30f, rh.ray.mask = ~0u, rh.ray.time = 0.5f;
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(scene.top(), &ctx, &rh);
                local += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
              }
            } else {
              alignas(32) RTCRayHit8 rh;
              alignas(32) int valid[8];
              for (int k = 0; k < 8; ++k) {
                Imath::V3f o, d;
                // Packets of 8 neighbouring pixels in a row (coherent case) or 8 random rays.
                ray_at(blk * 8 + k, coherent, o, d);
                valid[k] = -1;
                rh.ray.org_x[k] = o.x, rh.ray.org_y[k] = o.y, rh.ray.org_z[k] = o.z;
                rh.ray.dir_x[k] = d.x, rh.ray.dir_y[k] = d.y, rh.ray.dir_z[k] = d.z;
                rh.ray.tnear[k] = 0, rh.ray.tfar[k] = 1e30f, rh.ray.mask[k] = ~0u, rh.ray.time[k] = 0.5f;
                rh.ray.flags[k] = 0, rh.ray.id[k] = 0;
                rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
              }
              rtcIntersect8(valid, scene.top(), &ctx, &rh);
              for (int k = 0; k < 8; ++k) local += rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
            }
          }
          hits += local;
        });
      }
      const double sec = seconds_since(t0), cpu = cpu_seconds() - c0;
      std::printf("raw embree %-10s rtcIntersect%d: %7.1f Mrays/s wall, %7.1f Mrays per CPU-s (hit fraction %.2f)\n",
                  coherent ? "coherent" : "incoherent", width, reps * n / sec * 1e-6, reps * n / cpu * 1e-6,
                  double(hits) / (reps * n));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_render: path tracer and raw Embree throughput on a posed hand"};
  std::string model = "models/hand-bones.glb", scene, png;
  int width = 1280, height = 720, spp = 16, max_depth = 8, frames = 1, threads = 0, scene_frame_number = 1;
  double shutter = 0.0;
  bool no_raw = false;
  app.add_option("--model", model, "hand glTF (synthetic hand if missing)");
  app.add_option("--scene", scene,
                 "a scene file instead: its hand and props posed at --scene-frame, its camera and lights");
  app.add_option("--scene-frame", scene_frame_number, "frame of --scene to pose (default 1)");
  app.add_option("--width", width);
  app.add_option("--height", height);
  app.add_option("--spp", spp);
  app.add_option("--max-depth", max_depth);
  app.add_option("--frames", frames, "frames to render (timing per frame)");
  app.add_option("--threads", threads, "0 = all cores");
  app.add_option("--shutter", shutter, "motion blur shutter (frames); instances then get 2 identical steps");
  app.add_option("--png", png, "write the last frame as an sRGB PNG");
  app.add_flag("--no-raw", no_raw, "skip the raw Embree measurement");
  CLI11_PARSE(app, argc, argv);
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

  try {
    PosedScene s = !scene.empty()                   ? scene_frame(scene, scene_frame_number)
                   : std::filesystem::exists(model) ? gltf_hand(model)
                                                    : synthetic_hand();
    size_t tris = 0;
    for (const auto& inst : s.geometry.instances) tris += s.geometry.meshes[inst.mesh].indices.size() / 3;
    std::printf("scene: %s, %zu instances, %zu triangles (+ studio rig)\n", s.source.c_str(),
                s.geometry.instances.size(), tris);
    render::RenderParts parts = s.parts.value_or(render::RenderParts{});
    parts.settings.width = width;
    parts.settings.height = height;
    parts.settings.spp = spp;
    parts.settings.max_depth = max_depth;
    parts.settings.shutter = shutter;
    parts.settings.threads = threads;
    const auto t_build = Clock::now();
    render::Renderer renderer(s.geometry, parts);
    std::printf("scene build: %.3f s\n", seconds_since(t_build));
    std::vector<std::vector<Imath::M44d>> xf;
    for (const auto& m : s.world)
      xf.push_back(shutter > 0 ? std::vector<Imath::M44d>{m, m} : std::vector<Imath::M44d>{m});
    {
      // The per-frame scene update alone (transforms, flattened-bone vertex copies, top-level rebuild).
      constexpr int kUpdates = 20;
      const auto tu = Clock::now();
      for (int k = 0; k < kUpdates; ++k) renderer.set_instance_transforms(xf);
      std::printf("scene update per frame: %.1f ms (%s)\n", seconds_since(tu) / kUpdates * 1e3,
                  shutter > 0 ? "moving bones: instances" : "still bones: flattened, top level rebuilt");
    }
    render::FrameBuffers fb;
    double total = 0, cpu_total = 0;
    uint64_t rays = 0;
    for (int f = 0; f < frames; ++f) {
      const auto t0 = Clock::now();
      const double c0 = cpu_seconds();
      renderer.set_instance_transforms(xf);
      renderer.render(f, fb);
      const double sec = seconds_since(t0);
      total += sec;
      cpu_total += cpu_seconds() - c0;
      rays += renderer.last_ray_count();
      std::printf("frame %d: %.3f s, %.2f Mrays/s\n", f, sec, renderer.last_ray_count() / sec * 1e-6);
    }
    std::printf(
        "path tracer %dx%d %d spp max_depth %d: %.3f s/frame wall, %.3f CPU-s/frame, %.2f Mrays/s wall, "
        "%.2f Mrays per CPU-s, %.1f rays/sample\n",
        width, height, spp, max_depth, total / frames, cpu_total / frames, rays / total * 1e-6, rays / cpu_total * 1e-6,
        double(rays) / (double(frames) * width * height * spp));
    if (!png.empty()) write_png(fb, png);
    if (!no_raw) raw_embree(s.geometry, s.world, parts.camera, width, height);
  } catch (const std::exception& e) {
    std::cerr << "bench_render: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
