// Renderer: scene setup (material override, studio rig, area-light quads), per-frame instance updates and
// the tiled, deterministic TBB render loop with FTZ/DAZ set on every worker.
#include "render/renderer.h"

#include <array>

#include "common/input_error.h"
#include "render/camera.h"
#include "render/embree_device.h"
#include "render/embree_scene.h"
#include "render/environment.h"
#include "render/film.h"
#include "render/integrator.h"
#include "render/lights.h"
#include "render/sampler.h"
#include "render/studio_rig.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace gt::render {

struct Renderer::Impl {
  RenderSettings settings;
  SceneGeometry geometry;  // caller's instances first, then internal ones (rig lights, backdrop)
  int caller_instances = 0;
  std::vector<InstanceFlags> flags;
  EmbreeDevice device;
  Environment environment;
  Camera camera;
  std::unique_ptr<TracingScene> scene;
  std::unique_ptr<LightSet> lights;
  std::unique_ptr<FilterSampler> filter;
  std::vector<std::vector<Imath::M44d>> transforms;
  std::atomic<uint64_t> rays{0};
  std::atomic<uint64_t> samples{0};
  const std::atomic<bool>* cancel = nullptr;  // set_cancel_flag
  std::vector<Imath::M44d> neighbour[3];      // set_neighbour_transforms: previous, current, next
  // set_neighbour_vertices: per caller instance, world vertices at previous, current, next (empty: none)
  std::vector<std::array<std::vector<Imath::V3f>, 3>> neighbour_vertices;

  Impl(const SceneGeometry& g, const RenderParts& parts) : settings(parts.settings), geometry(g) {}
};

namespace {
Camera make_camera(const RenderParts& parts, const SceneGeometry& g) {
  const RenderSettings& s = parts.settings;
  if (parts.camera.gltf_camera.empty()) {
    try {
      return Camera(parts.camera, s.width, s.height);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "/camera", e.what());
    }
  }
  std::string names;
  for (const GltfCamera& c : g.cameras) {
    if (c.name == parts.camera.gltf_camera)
      return Camera::from_gltf(c, s.width, s.height, parts.camera.f_stop, parts.camera.focus_m);
    names += (names.empty() ? "" : ", ") + c.name;
  }
  throw InputError(
      "", "/camera/gltf_camera",
      "no glTF camera named '" + parts.camera.gltf_camera + "' (cameras: " + (names.empty() ? "none" : names) + ")");
}
}  // namespace

Renderer::Renderer(const SceneGeometry& geometry, const RenderParts& parts)
    : impl_(std::make_unique<Impl>(geometry, parts)) {
  Impl& m = *impl_;
  const RenderSettings& s = m.settings;
  if (s.width <= 0 || s.height <= 0 || s.spp <= 0 || s.max_depth < 0 || s.max_depth > kMaxPathDepth ||
      s.edge_spp < 0 || s.hand_spp < 0 || !(s.edge_radius_px >= 0 && s.edge_radius_px <= 64) ||
      s.indirect_samples < 1 || s.indirect_samples > kMaxIndirectSamples || s.sky_samples < 1 ||
      s.sky_samples > kMaxSkySamples || s.hand_radius_px < 0 || s.hand_radius_px > kMaxHandRadius)
    throw std::invalid_argument("Renderer: resolution, spp must be positive, max_depth in [0, " +
                                std::to_string(kMaxPathDepth) + "], edge_spp and hand_spp >= 0, edge_radius_px in "
                                "[0, 64], indirect_samples in [1, " + std::to_string(kMaxIndirectSamples) +
                                "], sky_samples in [1, " + std::to_string(kMaxSkySamples) +
                                "], hand_radius_px in [0, " + std::to_string(kMaxHandRadius) + "]");
  if (!(s.adaptive_threshold >= 0) || !std::isfinite(s.adaptive_threshold) || s.adaptive_min_spp < 0)
    throw std::invalid_argument("Renderer: adaptive_threshold must be finite and >= 0, adaptive_min_spp >= 0");
  m.caller_instances = static_cast<int>(m.geometry.instances.size());
  m.flags.assign(m.geometry.instances.size(), InstanceFlags{});

  EnvironmentDesc env_desc = parts.environment;
  bool have_env = parts.environment_given;
  std::vector<AreaLightDesc> areas = parts.lights.areas;
  if (parts.lights.use_studio_rig) {
    const StudioRig rig = default_studio_rig();
    areas.insert(areas.end(), rig.areas.begin(), rig.areas.end());
    if (!have_env) {
      env_desc = rig.environment;
      have_env = true;
    }
    if (rig.cyclorama && parts.lights.studio_backdrop) {
      append_cyclorama(m.geometry);
      m.flags.push_back(InstanceFlags{});
    }
  }
  if (s.material_override != MaterialOverride::kNone) {
    // Every surface but the emitters, the studio cyclorama included (as Cycles' override in
    // tools/cycles_render.py); emitters keep their material so glTF emissive props still light the scene.
    const Material clay = s.material_override == MaterialOverride::kWhiteClay ? Material::white_clay()
                                                                               : Material::lambert();
    const bool keep_subsurface = s.material_override == MaterialOverride::kLambertKeepSubsurface;
    for (Material& mat : m.geometry.materials)
      if (!mat.is_emissive() && !(keep_subsurface && mat.subsurface.enabled)) mat = clay;
    bool uses_default = false;
    for (const Mesh& mesh : m.geometry.meshes) uses_default |= mesh.material < 0;
    if (uses_default) {
      const int idx = static_cast<int>(m.geometry.materials.size());
      m.geometry.materials.push_back(clay);
      for (Mesh& mesh : m.geometry.meshes)
        if (mesh.material < 0) mesh.material = idx;
    }
  }
  for (const AreaLightDesc& a : areas) {
    append_area_light(m.geometry, a);
    m.flags.push_back(InstanceFlags{a.visible_to_camera, true});
  }
  if (have_env) {
    try {
      m.environment = Environment(env_desc);
    } catch (const InputError& e) {
      throw InputError(env_desc.map_path, "/environment/map", e.what());
    }
  }
  m.camera = make_camera(parts, m.geometry);

  std::vector<PunctualLight> punctual = m.geometry.lights;  // lights from glTF files
  punctual.insert(punctual.end(), parts.lights.punctual.begin(), parts.lights.punctual.end());

  m.transforms.resize(m.geometry.instances.size());
  std::vector<Imath::M44d> offsets(m.geometry.instances.size());
  for (size_t i = 0; i < m.geometry.instances.size(); ++i) {
    m.transforms[i] = {m.geometry.instances[i].offset};
    offsets[i] = m.geometry.instances[i].offset;
  }
  m.scene = std::make_unique<TracingScene>(m.device, m.geometry, offsets);  // one instance-level build, not two
  m.lights = std::make_unique<LightSet>(*m.scene, punctual, m.environment);
  m.filter = std::make_unique<FilterSampler>(s.filter, s.filter_radius_px);
}

Renderer::~Renderer() = default;

const RenderSettings& Renderer::settings() const { return impl_->settings; }
const Camera& Renderer::camera() const { return impl_->camera; }

void Renderer::set_camera(const CameraDesc& desc) {
  try {
    impl_->camera = Camera(desc, impl_->settings.width, impl_->settings.height);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "/camera", e.what());
  }
}

std::optional<Renderer::Probe> Renderer::first_hit(const Imath::V3f& origin, const Imath::V3f& dir, float tfar) const {
  const Impl& m = *impl_;
  Ray ray;
  ray.org = origin;
  ray.dir = dir;
  ray.tfar = tfar;
  ray.time = 0.5f;
  const std::optional<Hit> hit = m.scene->intersect(ray);
  if (!hit) return std::nullopt;
  Probe p;
  p.t = hit->t;
  if (hit->instance >= 0 && hit->instance < m.caller_instances)
    p.joint = m.scene->hit_joint(hit->instance, hit->prim, hit->u, hit->v);
  return p;
}
int Renderer::instance_count() const { return impl_->caller_instances; }
uint64_t Renderer::last_ray_count() const { return impl_->rays.load(); }
uint64_t Renderer::last_sample_count() const { return impl_->samples.load(); }

std::vector<double> Renderer::motion_step_frame_offsets(const RenderSettings& s) {
  if (s.shutter <= 0 || s.motion_steps <= 1) return {0.0};
  std::vector<double> t(s.motion_steps);
  for (int k = 0; k < s.motion_steps; ++k) t[k] = s.shutter * (static_cast<double>(k) / (s.motion_steps - 1) - 0.5);
  return t;
}

void Renderer::set_instance_transforms(const std::vector<std::vector<Imath::M44d>>& per_instance_steps) {
  Impl& m = *impl_;
  if (static_cast<int>(per_instance_steps.size()) != m.caller_instances)
    throw std::invalid_argument("Renderer::set_instance_transforms: " + std::to_string(per_instance_steps.size()) +
                                " instances given, the scene has " + std::to_string(m.caller_instances));
  for (int i = 0; i < m.caller_instances; ++i) m.transforms[i] = per_instance_steps[i];
  m.scene->set_instance_transforms(m.transforms);
  m.lights->update();
}

void Renderer::set_deformed_vertices(int instance, const std::vector<std::vector<Imath::V3f>>& positions,
                                     const std::vector<std::vector<Imath::V3f>>& normals) {
  if (instance < 0 || instance >= impl_->caller_instances)
    throw std::invalid_argument("Renderer::set_deformed_vertices: no caller instance " + std::to_string(instance));
  impl_->scene->set_deformed_vertices(instance, positions, normals);
}

void Renderer::set_neighbour_transforms(const std::vector<Imath::M44d>& previous,
                                        const std::vector<Imath::M44d>& current, const std::vector<Imath::M44d>& next) {
  Impl& m = *impl_;
  for (const auto* v : {&previous, &current, &next})
    if (static_cast<int>(v->size()) != m.caller_instances)
      throw std::invalid_argument("Renderer::set_neighbour_transforms: " + std::to_string(v->size()) +
                                  " instances given, the scene has " + std::to_string(m.caller_instances));
  m.neighbour[0] = previous;
  m.neighbour[1] = current;
  m.neighbour[2] = next;
}

void Renderer::set_neighbour_vertices(int instance, std::vector<Imath::V3f> previous, std::vector<Imath::V3f> current,
                                      std::vector<Imath::V3f> next) {
  Impl& m = *impl_;
  if (instance < 0 || instance >= m.caller_instances || !m.geometry.instances[instance].deforms)
    throw std::invalid_argument("Renderer::set_neighbour_vertices: instance " + std::to_string(instance) +
                                " does not deform");
  const size_t n = m.geometry.meshes[m.geometry.instances[instance].mesh].positions.size();
  for (const auto* v : {&previous, &current, &next})
    if (v->size() != n)
      throw std::invalid_argument("Renderer::set_neighbour_vertices: " + std::to_string(v->size()) +
                                  " vertices given, the mesh has " + std::to_string(n));
  m.neighbour_vertices.resize(m.caller_instances);
  m.neighbour_vertices[instance] = {std::move(previous), std::move(current), std::move(next)};
}

namespace {
// Pixel position (x right, y down, pixel centres at +0.5) of world point p; false behind the camera.
bool project(const Imath::M44d& world_to_ndc, const Imath::V3d& p, int w, int h, double& px, double& py) {
  const double x = p.x * world_to_ndc[0][0] + p.y * world_to_ndc[1][0] + p.z * world_to_ndc[2][0] + world_to_ndc[3][0];
  const double y = p.x * world_to_ndc[0][1] + p.y * world_to_ndc[1][1] + p.z * world_to_ndc[2][1] + world_to_ndc[3][1];
  const double ww = p.x * world_to_ndc[0][3] + p.y * world_to_ndc[1][3] + p.z * world_to_ndc[2][3] + world_to_ndc[3][3];
  if (!(ww > 1e-9)) return false;
  px = (x / ww + 1.0) * 0.5 * w;
  py = (1.0 - y / ww) * 0.5 * h;
  return true;
}
}  // namespace

void Renderer::set_cancel_flag(const std::atomic<bool>* flag) { impl_->cancel = flag; }

void Renderer::render(int frame, FrameBuffers& fb) {
  Impl& m = *impl_;
  const RenderSettings& s = m.settings;
  fb.resize(s.width, s.height);
  const bool halves = s.denoise_features;
  if (halves) fb.resize_halves();
  const bool motion_vectors = s.motion_vectors && !m.neighbour[1].empty();
  if (motion_vectors) fb.motion.assign(4 * static_cast<size_t>(s.width) * s.height, 0.0f);
  const Imath::M44d w2ndc = m.camera.world_to_ndc();
  // The surface point seen through the pixel centre at the frame time, exactly: the object-space point
  // of the hit triangle at Embree's barycentrics, carried by each frame's exact instance transform.
  auto motion_of = [&](int x, int y, float* out) {
    Imath::V3f o, d;
    m.camera.generate_ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f, Imath::V2f(0.5f, 0.5f), o, d);
    Ray ray;
    ray.org = o;
    ray.dir = d;
    ray.time = 0.5f;
    const std::optional<Hit> hit = m.scene->intersect(ray);
    if (!hit || hit->instance < 0 || hit->instance >= m.caller_instances) return;  // background, rig, backdrop
    const MeshInstance& inst = m.geometry.instances[hit->instance];
    const Mesh& mesh = m.geometry.meshes[inst.mesh];
    const uint32_t* tri = &mesh.indices[3 * hit->prim];
    double px[3], py[3];
    if (inst.deforms && static_cast<size_t>(hit->instance) < m.neighbour_vertices.size() &&
        !m.neighbour_vertices[hit->instance][1].empty()) {
      // A skin: the same barycentric point of the triangle in each frame's skinned vertices (world).
      for (int k = 0; k < 3; ++k) {
        const std::vector<Imath::V3f>& v = m.neighbour_vertices[hit->instance][k];
        const Imath::V3f W = v[tri[0]] * (1.0f - hit->u - hit->v) + v[tri[1]] * hit->u + v[tri[2]] * hit->v;
        if (!project(w2ndc, Imath::V3d(W.x, W.y, W.z), s.width, s.height, px[k], py[k])) return;
      }
      out[0] = static_cast<float>(px[0] - px[1]);
      out[1] = static_cast<float>(py[0] - py[1]);
      out[2] = static_cast<float>(px[2] - px[1]);
      out[3] = static_cast<float>(py[2] - py[1]);
      return;
    }
    const Imath::V3f X = mesh.positions[tri[0]] * (1.0f - hit->u - hit->v) + mesh.positions[tri[1]] * hit->u +
                         mesh.positions[tri[2]] * hit->v;
    const Imath::V3d Xd(X.x, X.y, X.z);
    for (int k = 0; k < 3; ++k)
      if (!project(w2ndc, Xd * m.neighbour[k][hit->instance], s.width, s.height, px[k], py[k])) return;
    out[0] = static_cast<float>(px[0] - px[1]);
    out[1] = static_cast<float>(py[0] - py[1]);
    out[2] = static_cast<float>(px[2] - px[1]);
    out[3] = static_cast<float>(py[2] - py[1]);
  };
  const int tile = std::max(4, s.tile_size);
  const int tiles_x = (s.width + tile - 1) / tile, tiles_y = (s.height + tile - 1) / tile;
  const PathIntegrator integrator(*m.scene, *m.lights, m.environment, m.flags, s);
  // The denoiser's feature samples: the same camera sampling, a path of no vertices after the camera
  // (max_depth 0: the first hit's albedo and normal, camera-invisible lights passed, no light sampled).
  const int feature_spp = halves ? std::max(0, s.feature_spp) : 0;
  RenderSettings primary_settings = s;
  primary_settings.max_depth = 0;
  const PathIntegrator primary(*m.scene, *m.lights, m.environment, m.flags, primary_settings);
  const uint32_t feature_seed[2] = {hash_u32(s.seed ^ 0x66656130u), hash_u32(s.seed ^ 0x66656131u)};  // "fea0", "fea1"
  const bool motion = s.shutter > 0;
  // A camera sample's first dimensions, the beauty's and the feature samples' alike: the pixel filter's
  // offset, the lens, the shutter time; then the ray through them.
  auto camera_sample = [&](PixelSampler& sampler, int x, int y, Imath::V2f& off, float& time, Imath::V3f& o,
                           Imath::V3f& d) {
    off = m.filter->sample(sampler.next_2d());
    const Imath::V2f lens = sampler.next_2d();
    time = motion ? sampler.next_1d() : 0.5f;
    m.camera.generate_ray(static_cast<float>(x) + 0.5f + off.x, static_cast<float>(y) + 0.5f + off.y, lens, o, d);
  };
  // The first surface through image point (px, py), the lens centre and mid-shutter (a primary-only path): the edge
  // probes' and the hand mask's ray.
  auto first_surface = [&](const PixelSeeds& seeds, float px, float py) {
    PixelSampler ps(seeds, 0);
    Imath::V3f o, d;
    m.camera.generate_ray(px, py, Imath::V2f(0.5f, 0.5f), o, d);
    return primary.trace(o, d, 0.5f, ps, m.camera.forward());
  };
  const float probe_px = s.edge_radius_px;
  const bool adaptive = s.adaptive_threshold > 0;
  const int min_spp = adaptive_min_samples(s);
  constexpr int kAdaptiveStep = 8;
  m.rays.store(0);
  m.samples.store(0);
  // RenderSettings::hand_radius_px: whether a pixel lies within that many pixels of a pixel centre that sees the
  // hand (one ray per pixel through its centre and the lens centre at mid-shutter, all traced before any pixel's
  // samples, so the decision is the same for any thread count or tile order).
  const int hand_radius = s.hand_spp > s.spp ? s.hand_radius_px : 0;
  std::vector<uint8_t> near_hand;
  auto find_hand = [&] {
    const size_t w = static_cast<size_t>(s.width);
    std::vector<uint8_t> centre(w * s.height, 0);
    tbb::parallel_for(tbb::blocked_range<int>(0, s.height, 4), [&](const tbb::blocked_range<int>& r) {
      uint64_t rays = 0;
      for (int y = r.begin(); y != r.end(); ++y) {
        if (m.cancel && m.cancel->load(std::memory_order_relaxed)) break;  // checked per row, as the tiles
        for (int x = 0; x < s.width; ++x) {
          const PixelSeeds seeds(s.seed, static_cast<uint32_t>(frame), static_cast<uint32_t>(x),
                                 static_cast<uint32_t>(y), 3);
          const PathResult pr = first_surface(seeds, static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
          rays += pr.rays;
          centre[static_cast<size_t>(y) * w + x] = pr.bone_id > 0;
        }
      }
      m.rays.fetch_add(rays);
    });
    // Dilated by the radius (a square window): rows, then columns.
    std::vector<uint8_t> rows(centre.size(), 0);
    near_hand.assign(centre.size(), 0);
    const int R = hand_radius;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x)
        for (int k = std::max(0, x - R); k <= std::min(s.width - 1, x + R) && !rows[y * w + x]; ++k)
          rows[y * w + x] = centre[y * w + k];
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x)
        for (int k = std::max(0, y - R); k <= std::min(s.height - 1, y + R) && !near_hand[y * w + x]; ++k)
          near_hand[y * w + x] = rows[k * w + x];
  };

  auto render_tile = [&](int t) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    const int x0 = (t % tiles_x) * tile, y0 = (t / tiles_x) * tile;
    const int x1 = std::min(x0 + tile, s.width), y1 = std::min(y0 + tile, s.height);
    uint64_t rays = 0, samples = 0;
    for (int y = y0; y < y1; ++y) {
      if (m.cancel && m.cancel->load(std::memory_order_relaxed)) return;  // checked per tile row
      for (int x = x0; x < x1; ++x) {
        PixelAccumulator acc;
        // Pairs 0-2 camera, then 3 per vertex, then the split light samples (integrator.cpp).
        const uint32_t pairs = static_cast<uint32_t>(6 + 3 * std::max(0, s.max_depth)) +
                               (s.sample_all_lights ? 2u * (LightSet::kMaxSplitGroups - 1) : 0u);
        const PixelSeeds seeds(s.seed, static_cast<uint32_t>(frame), static_cast<uint32_t>(x), static_cast<uint32_t>(y),
                               pairs);
        // With half buffers, odd samples come from a second, independently scrambled sequence (seed
        // hashed): sample i is index i/2 of sequence i%2, so each half is a well-stratified prefix of its
        // own sequence and the halves are independent (their difference then estimates the variance of
        // the mean; even/odd indices of one Owen-scrambled Sobol sequence are complementary strata and
        // overestimated it 2.6x on counting).
        const std::optional<PixelSeeds> odd_seeds =
            halves
                ? std::optional<PixelSeeds>(std::in_place, hash_u32(s.seed ^ 0x68616c66u), static_cast<uint32_t>(frame),
                                            static_cast<uint32_t>(x), static_cast<uint32_t>(y), pairs)
                : std::nullopt;
        // Object edges (RenderSettings::edge_spp): the first sample's surface (hit, instance, bone: a skinned
        // mesh's vertex joints tell a finger from the palm behind it), and whether another was seen.
        int spp = s.spp;
        bool first_hit = false, mixed = false, saw_hand = false;
        uint32_t first_instance = 0, first_id = 0;
        for (int i = 0; i < spp; ++i) {
          // Adaptive sampling: the decision uses only this pixel's own samples, so it is the same for
          // any thread count, tile order or frame range.
          if (adaptive && i >= min_spp && (i - min_spp) % kAdaptiveStep == 0 &&
              acc.display_standard_error() < s.adaptive_threshold)
            break;
          PixelSampler sampler = halves ? PixelSampler((i & 1) ? *odd_seeds : seeds, static_cast<uint32_t>(i >> 1))
                                        : PixelSampler(seeds, static_cast<uint32_t>(i));
          Imath::V2f off;
          float time;
          Imath::V3f o, d;
          camera_sample(sampler, x, y, off, time, o, d);
          const PathResult r = integrator.trace(o, d, time, sampler, m.camera.forward());
          rays += r.rays;
          Imath::V3f L = r.radiance;
          if (!std::isfinite(L.x + L.y + L.z)) L = Imath::V3f(0, 0, 0);  // never let one NaN poison a pixel
          acc.add(L, r.hit ? 1.0f : 0.0f, r.hit, r.normal, r.albedo, r.depth, r.bone_id, off.length2());
          if (halves) acc.add_half(i & 1, L, r.hit, r.normal, r.albedo);
          saw_hand = saw_hand || r.bone_id > 0;
          if (i == 0) {
            first_hit = r.hit, first_instance = r.instance, first_id = r.bone_id;
          } else if (r.hit != first_hit || r.instance != first_instance || r.bone_id != first_id) {
            mixed = true;
          }
          // RenderSettings::edge_radius_px: four probes of the first surface, through the lens centre at
          // mid-shutter, edge_radius_px left, right, above and below the pixel centre.
          if (i + 1 == s.spp && !mixed && probe_px > 0 && s.edge_spp > s.spp) {
            const float dx[4] = {probe_px, -probe_px, 0, 0}, dy[4] = {0, 0, probe_px, -probe_px};
            for (int k = 0; k < 4 && !mixed; ++k) {
              const PathResult pr =
                  first_surface(seeds, static_cast<float>(x) + 0.5f + dx[k], static_cast<float>(y) + 0.5f + dy[k]);
              rays += pr.rays;
              if (pr.hit != first_hit || pr.instance != first_instance || pr.bone_id != first_id) mixed = true;
            }
          }
          // RenderSettings::hand_spp: any of the pixel's spp samples saw the hand, or (hand_radius_px) a pixel
          // centre near it did (an edge pixel takes the larger of the two counts).
          if (i + 1 == s.spp) {
            saw_hand = saw_hand || (!near_hand.empty() && near_hand[static_cast<size_t>(y) * s.width + x]);
            spp = std::max({s.spp, mixed ? s.edge_spp : 0, saw_hand ? s.hand_spp : 0});
          }
        }
        if (feature_spp > 0) {
          // Primary-only samples for the denoiser's albedo and normal (RenderSettings::feature_spp): two
          // sequences of their own (sample j is index j/2 of sequence j%2, as the beauty's halves), the
          // beauty's filter, lens and shutter sampling, so the features' expectation is the colour's
          // first-hit mixture, with far less noise and independent of the colour's samples.
          const PixelSeeds fseeds[2] = {
              PixelSeeds(feature_seed[0], static_cast<uint32_t>(frame), static_cast<uint32_t>(x),
                         static_cast<uint32_t>(y), 3),
              PixelSeeds(feature_seed[1], static_cast<uint32_t>(frame), static_cast<uint32_t>(x),
                         static_cast<uint32_t>(y), 3)};
          for (int j = 0; j < feature_spp; ++j) {
            PixelSampler sampler(fseeds[j & 1], static_cast<uint32_t>(j >> 1));
            Imath::V2f off;
            float time;
            Imath::V3f o, d;
            camera_sample(sampler, x, y, off, time, o, d);
            const PathResult r = primary.trace(o, d, time, sampler, m.camera.forward());
            rays += r.rays;
            acc.add_feature(j & 1, r.hit, r.normal, r.albedo);
          }
        }
        acc.write(fb, x, y, !s.transparent);
        if (halves) acc.write_halves(fb, x, y);
        if (motion_vectors) motion_of(x, y, &fb.motion[4 * (static_cast<size_t>(y) * s.width + x)]);
        samples += static_cast<uint64_t>(acc.samples);
      }
    }
    m.rays.fetch_add(rays);
    m.samples.fetch_add(samples);
  };

  auto run = [&] {
    if (hand_radius > 0) find_hand();
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tiles_x * tiles_y, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int t = r.begin(); t != r.end(); ++t) render_tile(t);
        },
        tbb::simple_partitioner());
  };
  if (s.threads > 0) {
    tbb::task_arena arena(s.threads);
    arena.execute(run);
  } else {
    run();
  }
  m.device.check("rendering");
}

}  // namespace gt::render
