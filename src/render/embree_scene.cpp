// Embree scene: per-mesh BVHs built once for moving instances (quaternion motion blur, Embree 3
// rtcSetGeometryTransformQuaternion, as Cycles uses for moving instances); still instances flattened
// into the top scene per frame.
#include "render/embree_scene.h"

#include <Imath/ImathMatrixAlgo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gt::render {

Affine3f Affine3f::from_row_vector(const Imath::M44d& M) {
  Affine3f a;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 3; ++c) a.m[3 * r + c] = static_cast<float>(M[r][c]);
  return a;
}

Imath::V3f Affine3f::normal(const Imath::V3f& n) const {
  const Imath::V3f c0(m[0], m[1], m[2]), c1(m[3], m[4], m[5]), c2(m[6], m[7], m[8]);
  // Cofactor matrix columns: (c1 x c2), (c2 x c0), (c0 x c1) map the object normal components.
  return c1.cross(c2) * n.x + c2.cross(c0) * n.y + c0.cross(c1) * n.z;
}

RTCQuaternionDecomposition decompose_transform(const Imath::M44d& M) {
  RTCQuaternionDecomposition q;
  rtcInitQuaternionDecomposition(&q);
  Imath::V3d c0(M[0][0], M[0][1], M[0][2]), c1(M[1][0], M[1][1], M[1][2]), c2(M[2][0], M[2][1], M[2][2]);
  const double r00 = c0.length();
  if (!(r00 > 0)) throw std::invalid_argument("instance transform has a zero axis");
  const Imath::V3d q0 = c0 / r00;
  const double r01 = q0.dot(c1);
  Imath::V3d u1 = c1 - q0 * r01;
  const double r11 = u1.length();
  if (!(r11 > 0)) throw std::invalid_argument("instance transform is singular");
  const Imath::V3d q1 = u1 / r11;
  const double r02 = q0.dot(c2), r12 = q1.dot(c2);
  Imath::V3d u2 = c2 - q0 * r02 - q1 * r12;
  double r22 = u2.length();
  if (!(r22 > 0)) throw std::invalid_argument("instance transform is singular");
  Imath::V3d q2 = u2 / r22;
  if (q2.dot(q0.cross(q1)) < 0) {
    q2 = -q2;
    r22 = -r22;
  }
  // The rotation's rows are q0, q1, q2 (row vectors, as M): Imath's extraction (Shoemake).
  const Imath::M44d rotation(q0.x, q0.y, q0.z, 0, q1.x, q1.y, q1.z, 0, q2.x, q2.y, q2.z, 0, 0, 0, 0, 1);
  const Imath::Quatd r = Imath::extractQuat(rotation);
  const double w = r.r, x = r.v.x, y = r.v.y, z = r.v.z;
  const double len = std::sqrt(w * w + x * x + y * y + z * z);
  q.quaternion_r = static_cast<float>(w / len);
  q.quaternion_i = static_cast<float>(x / len);
  q.quaternion_j = static_cast<float>(y / len);
  q.quaternion_k = static_cast<float>(z / len);
  q.scale_x = static_cast<float>(r00);
  q.scale_y = static_cast<float>(r11);
  q.scale_z = static_cast<float>(r22);
  q.skew_xy = static_cast<float>(r01);
  q.skew_xz = static_cast<float>(r02);
  q.skew_yz = static_cast<float>(r12);
  q.translation_x = static_cast<float>(M[3][0]);
  q.translation_y = static_cast<float>(M[3][1]);
  q.translation_z = static_cast<float>(M[3][2]);
  return q;
}

TracingScene::TracingScene(const EmbreeDevice& device, const SceneGeometry& geometry,
                           const std::vector<Imath::M44d>& initial)
    : device_(device), geometry_(geometry) {
  if (!initial.empty() && initial.size() != geometry.instances.size())
    throw std::invalid_argument("TracingScene: " + std::to_string(initial.size()) + " initial transforms given, " +
                                std::to_string(geometry.instances.size()) + " instances");
  RTCDevice dev = device.get();
  if (rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED))
    native_packet_width_ = 16;
  else if (rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED))
    native_packet_width_ = 8;
  packet_width_ = native_packet_width_;
  mesh_scenes_.reserve(geometry.meshes.size());
  for (size_t mi = 0; mi < geometry.meshes.size(); ++mi) {
    const Mesh& mesh = geometry.meshes[mi];
    if (mesh.indices.size() % 3 != 0)
      throw std::invalid_argument("mesh '" + mesh.name + "': index count is not a multiple of 3");
    for (uint32_t idx : mesh.indices)
      if (idx >= mesh.positions.size()) throw std::invalid_argument("mesh '" + mesh.name + "': index out of range");
    EmbreeScene scene(rtcNewScene(dev));
    rtcSetSceneFlags(scene.get(), RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);  // intersect_instance, instanced too
    rtcSetSceneBuildQuality(scene.get(), RTC_BUILD_QUALITY_HIGH);
    EmbreeGeometry tri(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE));
    rtcSetGeometryBuildQuality(tri.get(), RTC_BUILD_QUALITY_HIGH);
    // Copies (not shared buffers): Embree may read 16 bytes past the last vertex.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(tri.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      v[3 * i + 0] = mesh.positions[i].x;
      v[3 * i + 1] = mesh.positions[i].y;
      v[3 * i + 2] = mesh.positions[i].z;
    }
    auto* ix = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(tri.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(uint32_t), mesh.indices.size() / 3));
    std::copy(mesh.indices.begin(), mesh.indices.end(), ix);
    rtcCommitGeometry(tri.get());
    rtcAttachGeometryByID(scene.get(), tri.get(), 0);
    device.check(("uploading mesh '" + mesh.name + "'").c_str());
    mesh_scenes_.push_back(std::move(scene));  // committed by build_mesh_scene when an instance needs it

    ShadingMesh sm;
    sm.normals = mesh.normals.size() == mesh.positions.size();
    const bool has_material = mesh.material >= 0 && mesh.material < static_cast<int>(geometry.materials.size());
    const Material* mat = has_material ? &geometry.materials[mesh.material] : nullptr;
    const bool textured = mat && (mat->base_color_texture >= 0 || mat->metallic_roughness_texture >= 0 ||
                                  mat->normal_texture >= 0 || mat->emissive_texture >= 0);
    sm.uvs = textured && mesh.uvs.size() == mesh.positions.size();
    sm.tangents = mat && mat->normal_texture >= 0 && mesh.tangents.size() == mesh.positions.size();
    sm.tri.resize(mesh.indices.size() * 6);
    for (size_t k = 0; k < mesh.indices.size(); ++k) {
      const uint32_t idx = mesh.indices[k];
      float* d = &sm.tri[6 * k];
      const Imath::V3f& p = mesh.positions[idx];
      const Imath::V3f n = sm.normals ? mesh.normals[idx] : Imath::V3f(0, 0, 0);
      d[0] = p.x, d[1] = p.y, d[2] = p.z, d[3] = n.x, d[4] = n.y, d[5] = n.z;
    }
    shading_.push_back(std::move(sm));
  }

  top_ = EmbreeScene(rtcNewScene(dev));
  rtcSetSceneFlags(top_.get(), RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);  // intersect_instance
  // Rebuilt every frame; medium quality: a HIGH build of the flattened hand costs more than it saves.
  rtcSetSceneBuildQuality(top_.get(), RTC_BUILD_QUALITY_MEDIUM);
  const size_t n = geometry.instances.size();
  instances_.reserve(n);
  flat_.resize(n);
  attached_flat_.assign(n, 0);
  steps_.assign(n, 1);
  deformed_.resize(n);
  static_xf_.assign(n, Affine3f{});
  static_cof_.assign(n, Affine3f{});
  for (size_t i = 0; i < n; ++i) {
    const MeshInstance& mi = geometry.instances[i];
    if (mi.mesh < 0 || mi.mesh >= static_cast<int>(mesh_scenes_.size()))
      throw std::invalid_argument("instance '" + mi.node_name + "' names a missing mesh");
    EmbreeGeometry g(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE));
    rtcSetGeometryInstancedScene(g.get(), mesh_scenes_[mi.mesh].get());
    rtcSetGeometryTimeStepCount(g.get(), 1);
    RTCQuaternionDecomposition q = decompose_transform(Imath::M44d());
    rtcSetGeometryTransformQuaternion(g.get(), 0, &q);
    rtcCommitGeometry(g.get());
    rtcAttachGeometryByID(top_.get(), g.get(), static_cast<unsigned>(i));
    instances_.push_back(std::move(g));
  }
  mesh_built_.assign(mesh_scenes_.size(), 0);
  // Until the caller sets transforms, every instance holds still at `initial` (or the identity): flattened,
  // like any instance without motion blur, so no mesh BVH is needed yet.
  for (size_t i = 0; i < n; ++i) set_flat(i, initial.empty() ? Imath::M44d() : initial[i]);
  rtcCommitScene(top_.get());
  device.check("building the instance level");
}

void TracingScene::build_mesh_scene(int mesh) {
  if (mesh_built_[mesh]) return;
  rtcCommitScene(mesh_scenes_[mesh].get());
  device_.check(("building BVH of mesh '" + geometry_.meshes[mesh].name + "'").c_str());
  mesh_built_[mesh] = 1;
}

void TracingScene::set_instance_transforms(const std::vector<std::vector<Imath::M44d>>& per_instance_steps) {
  if (per_instance_steps.size() != instances_.size())
    throw std::invalid_argument("set_instance_transforms: " + std::to_string(per_instance_steps.size()) +
                                " instances given, scene has " + std::to_string(instances_.size()));
  for (size_t i = 0; i < instances_.size(); ++i) {
    const auto& steps = per_instance_steps[i];
    if (steps.empty() || steps.size() > 129)
      throw std::invalid_argument("set_instance_transforms: instance " + std::to_string(i) + " has " +
                                  std::to_string(steps.size()) + " time steps (1..129 allowed)");
    if (deformed_set(static_cast<int>(i))) continue;  // its vertices are already in world space
    steps_[i] = static_cast<int>(steps.size());
    if (steps.size() == 1) {
      set_flat(i, steps[0]);
      continue;
    }
    build_mesh_scene(geometry_.instances[i].mesh);  // motion-blurred: traced through the instance
    if (attached_flat_[i]) {
      rtcDetachGeometry(top_.get(), static_cast<unsigned>(i));
      rtcAttachGeometryByID(top_.get(), instances_[i].get(), static_cast<unsigned>(i));
      attached_flat_[i] = 0;
    }
    RTCGeometry g = instances_[i].get();
    rtcSetGeometryTimeStepCount(g, static_cast<unsigned>(steps.size()));
    float prev[4] = {1, 0, 0, 0};
    for (size_t s = 0; s < steps.size(); ++s) {
      RTCQuaternionDecomposition q = decompose_transform(steps[s]);
      // Keep consecutive quaternions in one hemisphere so interpolation takes the short way.
      if (s > 0 &&
          q.quaternion_r * prev[0] + q.quaternion_i * prev[1] + q.quaternion_j * prev[2] + q.quaternion_k * prev[3] <
              0) {
        q.quaternion_r = -q.quaternion_r;
        q.quaternion_i = -q.quaternion_i;
        q.quaternion_j = -q.quaternion_j;
        q.quaternion_k = -q.quaternion_k;
      }
      prev[0] = q.quaternion_r;
      prev[1] = q.quaternion_i;
      prev[2] = q.quaternion_j;
      prev[3] = q.quaternion_k;
      rtcSetGeometryTransformQuaternion(g, static_cast<unsigned>(s), &q);
    }
    rtcCommitGeometry(g);
  }
  rtcCommitScene(top_.get());
  device_.check("committing instance transforms");
}

void TracingScene::set_flat(size_t i, const Imath::M44d& world) {
  // The same float matrix Embree would use for an instance, so both kinds place vertices alike.
  const RTCQuaternionDecomposition q = decompose_transform(world);
  RTCGeometry inst = instances_[i].get();
  rtcSetGeometryTimeStepCount(inst, 1);
  rtcSetGeometryTransformQuaternion(inst, 0, &q);
  rtcCommitGeometry(inst);
  rtcGetGeometryTransform(inst, 0.0f, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, static_xf_[i].m);
  const Affine3f& xf = static_xf_[i];
  for (int k = 0; k < 3; ++k) {
    Imath::V3f e(0, 0, 0);
    e[k] = 1;
    const Imath::V3f col = xf.normal(e);
    static_cof_[i].m[3 * k] = col.x, static_cof_[i].m[3 * k + 1] = col.y, static_cof_[i].m[3 * k + 2] = col.z;
  }
  const Mesh& mesh = geometry_.meshes[geometry_.instances[i].mesh];
  if (!flat_[i].get()) {
    RTCDevice dev = device_.get();
    EmbreeGeometry tri(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE));
    rtcSetNewGeometryBuffer(tri.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                            mesh.positions.size());
    auto* ix = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(tri.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(uint32_t), mesh.indices.size() / 3));
    std::copy(mesh.indices.begin(), mesh.indices.end(), ix);
    flat_[i] = std::move(tri);
  }
  RTCGeometry tri = flat_[i].get();
  auto* v = static_cast<float*>(rtcGetGeometryBufferData(tri, RTC_BUFFER_TYPE_VERTEX, 0));
  for (size_t k = 0; k < mesh.positions.size(); ++k) {
    const Imath::V3f w = xf.point(mesh.positions[k]);
    v[3 * k + 0] = w.x;
    v[3 * k + 1] = w.y;
    v[3 * k + 2] = w.z;
  }
  rtcUpdateGeometryBuffer(tri, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(tri);
  if (!attached_flat_[i]) {
    rtcDetachGeometry(top_.get(), static_cast<unsigned>(i));
    rtcAttachGeometryByID(top_.get(), tri, static_cast<unsigned>(i));
    attached_flat_[i] = 1;
  }
}

namespace {
void init_ray(RTCRay& r, const Ray& ray) {
  r.org_x = ray.org.x;
  r.org_y = ray.org.y;
  r.org_z = ray.org.z;
  r.dir_x = ray.dir.x;
  r.dir_y = ray.dir.y;
  r.dir_z = ray.dir.z;
  r.tnear = ray.tnear;
  r.tfar = ray.tfar;
  r.time = ray.time;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}
}  // namespace

std::optional<Hit> TracingScene::intersect(const Ray& ray, bool coherent) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  RTCRayHit rh;
  init_ray(rh.ray, ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(top_.get(), &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit h{hit_instance(rh.hit), rh.hit.primID, rh.hit.u, rh.hit.v, rh.ray.tfar};
  to_mesh_hit(h.instance, rh.hit.geomID, h);
  return h;
}

// rtcIntersect1 with a context filter that keeps hits on one instance (and never on one of its
// triangles, the walk's entry triangle): Embree goes on looking behind every rejected hit, so a surface
// of another object that coincides with the instance's own (touching objects) cannot hide it.
struct TracingScene::ConfinedContext {
  RTCIntersectContext ctx;  // first: Embree passes &ctx back to the filter
  unsigned instance;
  unsigned skip_prim;          // as Embree reports it (a deforming instance's: within its part skip_geom)
  unsigned skip_geom;          // RTC_INVALID_GEOMETRY_ID: any
  const SkinQuad* skip_quad;   // a skin quad (part 1) and the half of it to skip; nullptr: not a quad
  int skip_half;
  bool own_scene;  // traced in the instance's own scene: every hit is on it
};

void TracingScene::confine_to_instance(const RTCFilterFunctionNArguments* args) {
  const auto* c = reinterpret_cast<const ConfinedContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    if (!c->own_scene) {
      const unsigned iid = RTCHitN_instID(args->hit, args->N, i, 0);
      const unsigned id = iid != RTC_INVALID_GEOMETRY_ID ? iid : RTCHitN_geomID(args->hit, args->N, i);
      if (id != c->instance) {
        args->valid[i] = 0;
        continue;
      }
    }
    if (RTCHitN_primID(args->hit, args->N, i) != c->skip_prim) continue;
    if (c->skip_geom != RTC_INVALID_GEOMETRY_ID && RTCHitN_geomID(args->hit, args->N, i) != c->skip_geom) continue;
    if (c->skip_quad &&
        quad_half(*c->skip_quad, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i)) != c->skip_half)
      continue;
    args->valid[i] = 0;
  }
}

std::optional<Hit> TracingScene::intersect_instance(const Ray& ray, int inst, int skip_prim) const {
  ConfinedContext c;
  rtcInitIntersectContext(&c.ctx);
  c.ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  c.ctx.filter = confine_to_instance;
  c.instance = static_cast<unsigned>(inst);
  c.skip_prim = skip_prim < 0 ? RTC_INVALID_GEOMETRY_ID : static_cast<unsigned>(skip_prim);
  c.skip_geom = RTC_INVALID_GEOMETRY_ID;
  c.skip_quad = nullptr;
  c.skip_half = 0;
  // A skinned instance's walk rays go to its own scene (instanced into the top one with the identity, so the
  // hits are the same): no top-level traversal, and no filter call per candidate hit unless a triangle is skipped.
  const bool own = deformed_set(inst);
  c.own_scene = own;
  if (own && skip_prim < 0) c.ctx.filter = nullptr;
  if (skip_prim >= 0 && own) {  // the skin's parts: Embree's IDs of mesh triangle skip_prim
    const Deformed& d = deformed_[inst];
    const size_t t = static_cast<size_t>(skip_prim);
    c.skip_geom = static_cast<unsigned>(d.part_of[t]);
    c.skip_prim = d.local_of[t];
    if (d.part_of[t] == 1) {
      c.skip_prim = d.local_of[t] / 2;
      c.skip_quad = &d.quads[c.skip_prim];
      c.skip_half = static_cast<int>(d.local_of[t] % 2);
    }
  }
  RTCRayHit rh;
  init_ray(rh.ray, ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(own ? deformed_[inst].scene.get() : top_.get(), &c.ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit h{inst, rh.hit.primID, rh.hit.u, rh.hit.v, rh.ray.tfar};
  to_mesh_hit(inst, rh.hit.geomID, h);
  return h;
}

bool TracingScene::occluded(const Ray& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  RTCRay r;
  init_ray(r, ray);
  rtcOccluded1(top_.get(), &ctx, &r);
  return !(r.tfar >= 0);
}

namespace {
// One packet of m <= W rays (W = 8 or 16) from rays[0..m): Embree's RTCRayW layout, the unused lanes invalid.
template <int W, typename Packet, typename Trace>
void occluded_packet(const Ray* rays, int m, bool* blocked, Trace trace) {
  alignas(64) int valid[W];
  alignas(64) Packet r;
  for (int i = 0; i < W; ++i) {
    const Ray& ray = rays[std::min(i, m - 1)];
    valid[i] = i < m ? -1 : 0;
    r.org_x[i] = ray.org.x;
    r.org_y[i] = ray.org.y;
    r.org_z[i] = ray.org.z;
    r.dir_x[i] = ray.dir.x;
    r.dir_y[i] = ray.dir.y;
    r.dir_z[i] = ray.dir.z;
    r.tnear[i] = ray.tnear;
    r.tfar[i] = ray.tfar;
    r.time[i] = ray.time;
    r.mask[i] = 0xFFFFFFFFu;
    r.id[i] = 0;
    r.flags[i] = 0;
  }
  trace(valid, &r);
  for (int i = 0; i < m; ++i) blocked[i] = !(r.tfar[i] >= 0);
}
}  // namespace

void TracingScene::set_packet_width(int width) {
  if (!(width == 1 || width == 8 || width == 16) || width > native_packet_width_)
    throw std::invalid_argument("set_packet_width: " + std::to_string(width) + " (the device traces up to " +
                                std::to_string(native_packet_width_) + " natively)");
  packet_width_ = width;
}

void TracingScene::occluded_many(const Ray* rays, int n, bool* blocked) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  RTCScene top = top_.get();
  for (int base = 0; base < n;) {
    const int m = n - base;
    if (packet_width_ == 16 && m > 1) {
      const int w = std::min(16, m);
      occluded_packet<16, RTCRay16>(rays + base, w, blocked + base,
                                    [&](int* v, RTCRay16* r) { rtcOccluded16(v, top, &ctx, r); });
      base += w;
    } else if (packet_width_ == 8 && m > 1) {
      const int w = std::min(8, m);
      occluded_packet<8, RTCRay8>(rays + base, w, blocked + base,
                                  [&](int* v, RTCRay8* r) { rtcOccluded8(v, top, &ctx, r); });
      base += w;
    } else {
      blocked[base] = occluded(rays[base]);
      ++base;
    }
  }
}

Imath::Box3f TracingScene::bounds() const {
  RTCBounds b;
  rtcGetSceneBounds(top_.get(), &b);
  Imath::Box3f box;
  if (b.lower_x <= b.upper_x) box = Imath::Box3f({b.lower_x, b.lower_y, b.lower_z}, {b.upper_x, b.upper_y, b.upper_z});
  return box;
}

Affine3f TracingScene::instance_transform(int inst, float time) const {
  if (steps_[inst] == 1) return static_xf_[inst];
  Affine3f a;
  rtcGetGeometryTransform(instances_[inst].get(), time, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, a.m);
  return a;
}

void TracingScene::set_deformed_vertices(int inst, const std::vector<std::vector<Imath::V3f>>& positions,
                                         const std::vector<std::vector<Imath::V3f>>& normals) {
  if (inst < 0 || inst >= instance_count() || !geometry_.instances[inst].deforms)
    throw std::invalid_argument("set_deformed_vertices: instance " + std::to_string(inst) + " does not deform");
  const Mesh& mesh = geometry_.meshes[geometry_.instances[inst].mesh];
  if (positions.empty() || positions.size() > 129 || normals.size() != positions.size())
    throw std::invalid_argument("set_deformed_vertices: 1..129 steps of positions and normals expected");
  for (size_t s = 0; s < positions.size(); ++s)
    if (positions[s].size() != mesh.positions.size() || normals[s].size() != mesh.positions.size())
      throw std::invalid_argument("set_deformed_vertices: vertex count differs from mesh '" + mesh.name + "'");
  Deformed& d = deformed_[inst];
  const size_t steps = positions.size(), tris = mesh.indices.size() / 3, verts = mesh.positions.size();
  d.p = positions;
  d.n = normals;
  RTCDevice dev = device_.get();
  if (!d.scene.get()) {
    // The skin's own scene, instanced into the top scene, so a frame rebuilds or refits only the skin.
    // DYNAMIC + LOW: Embree builds each one-step geometry on its own (two-level) and refits a
    // REFIT-quality one whose triangles stayed the same. Motion-blurred geometry is always rebuilt
    // (Embree 3.13's motion-blur BVH has no refit, whatever the scene or geometry quality).
    d.scene = EmbreeScene(rtcNewScene(dev));
    rtcSetSceneFlags(d.scene.get(), RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    rtcSetSceneBuildQuality(d.scene.get(), RTC_BUILD_QUALITY_LOW);
    d.instance = EmbreeGeometry(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE));
    rtcSetGeometryInstancedScene(d.instance.get(), d.scene.get());
    rtcSetGeometryTimeStepCount(d.instance.get(), 1);
    RTCQuaternionDecomposition q = decompose_transform(Imath::M44d());
    rtcSetGeometryTransformQuaternion(d.instance.get(), 0, &q);
    rtcCommitGeometry(d.instance.get());
    rtcDetachGeometry(top_.get(), static_cast<unsigned>(inst));
    rtcAttachGeometryByID(top_.get(), d.instance.get(), static_cast<unsigned>(inst));
    attached_flat_[inst] = 0;
    d.part_of.assign(tris, 2);  // no part yet: the first call creates both
  }
  // Which triangles move over the shutter: a vertex moves when any step differs from the first. A
  // vertex that holds still is where it is at every step either way (Embree interpolates a + t (b - a)),
  // so the still part is hit exactly as the whole skin was.
  std::vector<char> moves(verts, 0);
  for (size_t s = 1; s < steps; ++s)
    for (size_t k = 0; k < verts; ++k) moves[k] |= !(positions[s][k] == positions[0][k]);
  std::vector<char> part_of(tris);
  for (size_t t = 0; t < tris; ++t)
    part_of[t] = moves[mesh.indices[3 * t]] | moves[mesh.indices[3 * t + 1]] | moves[mesh.indices[3 * t + 2]];
  const bool regroup = part_of != d.part_of;
  if (regroup) set_skin_parts(d, mesh, std::move(part_of));
  const auto fill = [&](RTCGeometry g, unsigned slot, const std::vector<Imath::V3f>& src) {
    auto* v = static_cast<float*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, slot));
    for (size_t k = 0; k < verts; ++k) {
      v[3 * k + 0] = src[k].x;
      v[3 * k + 1] = src[k].y;
      v[3 * k + 2] = src[k].z;
    }
    rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, slot);
  };
  for (unsigned part = 0; part < 2; ++part) {
    const size_t prims = part == 0 ? d.still_tris.size() : d.quads.size();
    const size_t part_steps = part == 0 ? 1 : steps;
    // A new geometry when the part's triangles or step count change (Embree fixes buffers per time step
    // at creation, and a REFIT geometry keeps its BVH's topology).
    if (regroup || (part == 1 && d.moving_steps != part_steps)) {
      if (d.part[part].get()) rtcDetachGeometry(d.scene.get(), part);
      d.part[part].reset();
      if (part == 1) d.moving_steps = 0;
      if (prims == 0) continue;
      EmbreeGeometry g(rtcNewGeometry(dev, part == 0 ? RTC_GEOMETRY_TYPE_TRIANGLE : RTC_GEOMETRY_TYPE_QUAD));
      rtcSetGeometryTimeStepCount(g.get(), static_cast<unsigned>(part_steps));
      for (size_t s = 0; s < part_steps; ++s)
        rtcSetNewGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, static_cast<unsigned>(s), RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), verts);
      if (part == 0) {
        auto* ix = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(uint32_t), prims));
        for (size_t j = 0; j < prims; ++j)
          for (int c = 0; c < 3; ++c) ix[3 * j + c] = mesh.indices[3 * static_cast<size_t>(d.still_tris[j]) + c];
        rtcSetGeometryBuildQuality(g.get(), RTC_BUILD_QUALITY_REFIT);
      } else {
        auto* ix = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                                                                  4 * sizeof(uint32_t), prims));
        for (size_t j = 0; j < prims; ++j) std::copy(d.quads[j].v, d.quads[j].v + 4, ix + 4 * j);
        rtcSetGeometryBuildQuality(g.get(), RTC_BUILD_QUALITY_LOW);
        d.moving_steps = part_steps;
      }
      rtcAttachGeometryByID(d.scene.get(), g.get(), part);
      d.part[part] = std::move(g);
    }
    RTCGeometry g = d.part[part].get();
    if (!g) continue;
    for (size_t s = 0; s < part_steps; ++s) fill(g, static_cast<unsigned>(s), positions[s]);
    rtcCommitGeometry(g);
  }
  rtcCommitScene(d.scene.get());
  device_.check("committing deformed vertices");
  steps_[inst] = static_cast<int>(positions.size());
  static_xf_[inst] = Affine3f{};
  static_cof_[inst] = Affine3f{};
}

void TracingScene::set_skin_parts(Deformed& d, const Mesh& mesh, std::vector<char> part_of) {
  const size_t tris = part_of.size();
  d.part_of = std::move(part_of);
  d.still_tris.clear();
  d.quads.clear();
  d.local_of.assign(tris, 0);
  const uint32_t* ix = mesh.indices.data();
  // The quad (opposite of a, shared edge, opposite of b) when triangles a and b share an edge (in
  // opposite directions, as consistently wound neighbours do); a's vertex order is kept where it can be
  // (its first vertex opposite the shared edge: then the quad's first triangle is a as it was).
  const auto pair = [&](uint32_t a, uint32_t b, SkinQuad& q) {
    const uint32_t* A = ix + 3 * static_cast<size_t>(a);
    const uint32_t* B = ix + 3 * static_cast<size_t>(b);
    for (int e0 = 0; e0 < 3; ++e0) {
      const int e = (e0 + 1) % 3;  // try the edge opposite A[0] first
      const uint32_t p = A[e], r = A[(e + 1) % 3], opp_a = A[(e + 2) % 3];
      for (int f = 0; f < 3; ++f)
        if (B[f] == r && B[(f + 1) % 3] == p) {
          const uint32_t opp_b = B[(f + 2) % 3];
          if (opp_b == opp_a || opp_b == p || opp_b == r || p == r) return false;  // degenerate
          // (v0 v1 v3) = (opp_a, p, r) is a rotated; (v2 v3 v1) = (opp_b, r, p) is b rotated.
          q = SkinQuad{{opp_a, p, opp_b, r}, {a, b}};
          return true;
        }
    }
    return false;
  };
  uint32_t pending = kNoTriangle;  // a moving triangle waiting for its neighbour in mesh order
  const auto lone = [&](uint32_t t) {
    const uint32_t* T = ix + 3 * static_cast<size_t>(t);
    d.local_of[t] = static_cast<uint32_t>(2 * d.quads.size());
    d.quads.push_back(SkinQuad{{T[0], T[1], T[2], T[2]}, {t, kNoTriangle}});
  };
  for (size_t i = 0; i < tris; ++i) {
    const auto t = static_cast<uint32_t>(i);
    if (d.part_of[i] == 0) {
      d.local_of[i] = static_cast<uint32_t>(d.still_tris.size());
      d.still_tris.push_back(t);
      continue;
    }
    if (pending == kNoTriangle) {
      pending = t;
      continue;
    }
    SkinQuad q;
    if (pair(pending, t, q)) {
      d.local_of[pending] = static_cast<uint32_t>(2 * d.quads.size());
      d.local_of[t] = static_cast<uint32_t>(2 * d.quads.size() + 1);
      d.quads.push_back(q);
      pending = kNoTriangle;
    } else {
      lone(pending);
      pending = t;
    }
  }
  if (pending != kNoTriangle) lone(pending);
}

void TracingScene::to_mesh_hit(int inst, unsigned geom, Hit& h) const {
  if (!deformed_set(inst)) return;
  const Deformed& d = deformed_[inst];
  if (geom == 0) {
    h.prim = d.still_tris[h.prim];
    return;
  }
  // Embree's quad (u, v) -> weights of the quad's vertices -> barycentrics of the mesh triangle.
  const SkinQuad& q = d.quads[h.prim];
  const int half = quad_half(q, h.u, h.v);
  const float w[4] = {half ? 0.0f : 1.0f - h.u - h.v, half ? 1.0f - h.v : h.u, half ? h.u + h.v - 1.0f : 0.0f,
                      half ? 1.0f - h.u : h.v};
  h.prim = q.tri[half];
  const uint32_t* T = &geometry_.meshes[geometry_.instances[inst].mesh].indices[3 * static_cast<size_t>(h.prim)];
  const auto weight = [&](uint32_t vertex) {
    float sum = 0;  // a lone triangle's v2 is also v3
    for (int k = 0; k < 4; ++k)
      if (q.v[k] == vertex) sum += w[k];
    return sum;
  };
  h.u = weight(T[1]);
  h.v = weight(T[2]);
}

int TracingScene::hit_joint(int inst, unsigned prim, float b1, float b2) const {
  const MeshInstance& mi = geometry_.instances[inst];
  if (!mi.deforms || mi.vertex_joint.empty()) return mi.joint;
  const Mesh& m = geometry_.meshes[mi.mesh];
  const float b0 = 1.0f - b1 - b2;
  const int k = b0 >= b1 && b0 >= b2 ? 0 : (b1 >= b2 ? 1 : 2);
  return mi.vertex_joint[m.indices[3 * static_cast<size_t>(prim) + k]];
}

SurfacePoint TracingScene::deformed_point(int inst, unsigned prim, float b1, float b2, float time) const {
  const Deformed& d = deformed_[inst];
  const Mesh& m = geometry_.meshes[geometry_.instances[inst].mesh];
  const uint32_t i[3] = {m.indices[3 * prim], m.indices[3 * prim + 1], m.indices[3 * prim + 2]};
  // Linear between the two steps around `time`, as Embree interpolates vertex time steps.
  const float x = std::clamp(time, 0.0f, 1.0f) * static_cast<float>(d.p.size() - 1);
  const size_t s0 = std::min(static_cast<size_t>(x), d.p.size() - 1), s1 = std::min(s0 + 1, d.p.size() - 1);
  const float f = x - static_cast<float>(s0);
  Imath::V3f p[3], n[3];
  for (int k = 0; k < 3; ++k) {
    p[k] = d.p[s0][i[k]] * (1.0f - f) + d.p[s1][i[k]] * f;
    n[k] = d.n[s0][i[k]] * (1.0f - f) + d.n[s1][i[k]] * f;
  }
  const float b0 = 1.0f - b1 - b2;
  SurfacePoint sp;
  sp.p = p[0] * b0 + p[1] * b1 + p[2] * b2;
  const Imath::V3f ng = (p[1] - p[0]).cross(p[2] - p[0]);
  const float len = ng.length(), obj = 2.0f * object_area(geometry_.instances[inst].mesh, prim);
  sp.area_scale = obj > 0 ? len / obj : 1.0f;
  sp.ng = len > 0 ? ng / len : Imath::V3f(0, 0, 1);
  const Imath::V3f nn = n[0] * b0 + n[1] * b1 + n[2] * b2;
  sp.n = nn.length() > 0 ? nn.normalized() : sp.ng;
  if (shading_[geometry_.instances[inst].mesh].uvs) sp.uv = m.uvs[i[0]] * b0 + m.uvs[i[1]] * b1 + m.uvs[i[2]] * b2;
  return sp;
}

SurfacePoint TracingScene::surface_point(int inst, unsigned prim, float b1, float b2, float time) const {
  if (deformed_set(inst)) return deformed_point(inst, prim, b1, b2, time);
  const MeshInstance& mi = geometry_.instances[inst];
  const ShadingMesh& sm = shading_[mi.mesh];
  const bool still = steps_[inst] == 1;
  const Affine3f xf = instance_transform(inst, time);
  // Normals: the cofactor matrix, cached for still instances (cof.vector(n) equals xf.normal(n)).
  const auto normal = [&](const Imath::V3f& n) { return still ? static_cof_[inst].vector(n) : xf.normal(n); };
  const float* t = &sm.tri[18 * static_cast<size_t>(prim)];
  const float b0 = 1.0f - b1 - b2;
  const Imath::V3f p0(t[0], t[1], t[2]), p1(t[6], t[7], t[8]), p2(t[12], t[13], t[14]);
  SurfacePoint sp;
  sp.p = xf.point(p0 * b0 + p1 * b1 + p2 * b2);
  const Imath::V3f ng_obj = (p1 - p0).cross(p2 - p0);
  const float obj_len = ng_obj.length();
  Imath::V3f ng = normal(ng_obj);
  const float world_len = ng.length();
  sp.area_scale = obj_len > 0 ? world_len / obj_len : 1.0f;
  sp.ng = world_len > 0 ? ng / world_len : Imath::V3f(0, 0, 1);
  if (sm.normals) {
    const Imath::V3f n0(t[3], t[4], t[5]), n1(t[9], t[10], t[11]), n2(t[15], t[16], t[17]);
    Imath::V3f n = normal(n0 * b0 + n1 * b1 + n2 * b2);
    const float len = n.length();
    sp.n = len > 0 ? n / len : sp.ng;
  } else {
    sp.n = sp.ng;
  }
  if (!sm.uvs && !sm.tangents) return sp;  // the material reads neither (no textures)
  const Mesh& m = geometry_.meshes[mi.mesh];
  const uint32_t i0 = m.indices[3 * prim], i1 = m.indices[3 * prim + 1], i2 = m.indices[3 * prim + 2];
  if (sm.uvs) sp.uv = m.uvs[i0] * b0 + m.uvs[i1] * b1 + m.uvs[i2] * b2;
  if (sm.tangents) {
    const Imath::V4f tg = m.tangents[i0] * b0 + m.tangents[i1] * b1 + m.tangents[i2] * b2;
    Imath::V3f tw = xf.vector(Imath::V3f(tg.x, tg.y, tg.z));
    const float len = tw.length();
    if (len > 0) {
      tw /= len;
      sp.tangent = Imath::V4f(tw.x, tw.y, tw.z, m.tangents[i0].w < 0 ? -1.0f : 1.0f);
    }
  }
  return sp;
}

void TracingScene::triangle_vertices(int inst, unsigned prim, float time, Imath::V3f out[3]) const {
  if (deformed_set(inst)) {
    const SurfacePoint a = deformed_point(inst, prim, 0, 0, time), b = deformed_point(inst, prim, 1, 0, time),
                       c = deformed_point(inst, prim, 0, 1, time);
    out[0] = a.p, out[1] = b.p, out[2] = c.p;
    return;
  }
  const Affine3f xf = instance_transform(inst, time);
  const float* t = &shading_[geometry_.instances[inst].mesh].tri[18 * static_cast<size_t>(prim)];
  for (int k = 0; k < 3; ++k) out[k] = xf.point(Imath::V3f(t[6 * k], t[6 * k + 1], t[6 * k + 2]));
}

float TracingScene::object_area(int mesh, unsigned prim) const {
  const float* t = &shading_[mesh].tri[18 * static_cast<size_t>(prim)];
  const Imath::V3f a(t[0], t[1], t[2]), b(t[6], t[7], t[8]), c(t[12], t[13], t[14]);
  return 0.5f * (b - a).cross(c - a).length();
}

}  // namespace gt::render
