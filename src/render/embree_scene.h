// The Embree scene for rigid bones (docs/reference/rendering-practice.md "Embree 3.13 for animated rigid bones"). An
// instance that moves during the shutter is an Embree instance of its mesh's BVH (built once, quality
// HIGH) with quaternion-decomposed motion steps. An instance that holds still for the frame is flattened:
// its triangles, transformed to world space, go straight into the top scene, which is rebuilt per frame
// (medium quality, ~20 ms for the 54k-triangle hand). Bone bounds overlap at every joint, so a two-level
// BVH visits several instances per ray; one level traces the benchmark's incoherent rays ~2x faster.
// A deforming (skinned) instance has a scene of its own, instanced into the top scene with the identity:
// its world vertices per motion step are Embree vertex time steps; its triangles that hold still over the
// shutter are one part, refitted, the moving ones another, rebuilt per frame (set_deformed_vertices).
// Every scene allows a context filter (intersect_instance).
// Either way geometry ID i (flat) or instance ID i is instance i: hit_instance() reads it.
// surface_point() rebuilds world data from the object-space mesh at the ray time for both kinds.
#pragma once

#include "render/embree_device.h"
#include "render/scene_geometry.h"

#include <Imath/ImathBox.h>
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <embree3/rtcore.h>

#include <limits>
#include <optional>
#include <vector>

namespace gt::render {

// An affine transform as Embree's RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR: m[0..2], m[3..5], m[6..8] are the
// images of the x, y, z axes, m[9..11] the translation.
struct Affine3f {
  float m[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};

  static Affine3f from_row_vector(const Imath::M44d& M);  // Imath p * M convention
  Imath::V3f point(const Imath::V3f& p) const {
    return {m[0] * p.x + m[3] * p.y + m[6] * p.z + m[9], m[1] * p.x + m[4] * p.y + m[7] * p.z + m[10],
            m[2] * p.x + m[5] * p.y + m[8] * p.z + m[11]};
  }
  Imath::V3f vector(const Imath::V3f& v) const {
    return {m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
            m[2] * v.x + m[5] * v.y + m[8] * v.z};
  }
  // Normals transform by the cofactor matrix (det * inverse transpose): it keeps the winding-based
  // orientation under mirroring and needs no inverse. Result is not normalised.
  Imath::V3f normal(const Imath::V3f& n) const;
};

// Embree's T * R * S decomposition of an affine row-vector matrix (QR of the linear part, rotation with
// positive determinant; a mirror goes into a negative scale_z).
RTCQuaternionDecomposition decompose_transform(const Imath::M44d& M);

// A ray for TracingScene: origin, unit direction, the interval (tnear, tfar) and the time in [0, 1]
// over the shutter.
struct Ray {
  Imath::V3f org{0, 0, 0};
  Imath::V3f dir{0, 0, 1};
  float tnear = 0.0f;
  float tfar = std::numeric_limits<float>::infinity();
  float time = 0.5f;
};

// The closest hit of a ray: which instance and triangle, Embree's barycentrics (u, v) and the distance.
struct Hit {
  int instance = -1;
  unsigned prim = 0;
  float u = 0, v = 0;
  float t = 0;
};

struct SurfacePoint {
  Imath::V3f p{0, 0, 0};   // world position
  Imath::V3f ng{0, 0, 1};  // world geometric normal, unit, by the triangle's winding (front side)
  Imath::V3f n{0, 0, 1};   // world interpolated vertex normal, unit (ng if the mesh has none)
  Imath::V2f uv{0, 0};
  Imath::V4f tangent{0, 0, 0, 0};  // world xyz + glTF bitangent sign; zero if the mesh has none
  float area_scale = 1.0f;         // world area / object area of this triangle at this time
};

class TracingScene {
 public:
  // Builds the instance level with every instance held still at `initial` (one world transform per instance;
  // empty: the identity), as set_instance_transforms with one step each would; meshes' own BVHs are built
  // when a motion-blurred instance first needs them. The geometry must outlive the TracingScene.
  TracingScene(const EmbreeDevice& device, const SceneGeometry& geometry, const std::vector<Imath::M44d>& initial = {});

  // World transforms per instance, per motion step (steps evenly spaced over the shutter; 1 step =
  // static). Commits the top scene. Throws std::invalid_argument on size mismatch or 0 / >129 steps.
  void set_instance_transforms(const std::vector<std::vector<Imath::M44d>>& per_instance_steps);

  // A deforming instance's world positions and unit normals per motion step (steps evenly spaced over
  // the shutter, 1..129; Embree vertex time steps): the skin's own scene is refitted (triangles whose
  // vertices hold still over the shutter) and rebuilt (the moving ones) and committed; the next
  // set_instance_transforms commits the top scene (it leaves instances with deformed vertices alone).
  // Throws std::invalid_argument on a size mismatch or a non-deforming instance.
  void set_deformed_vertices(int inst, const std::vector<std::vector<Imath::V3f>>& positions,
                             const std::vector<std::vector<Imath::V3f>>& normals);
  // The hand joint a hit belongs to: the instance's joint, or for a deforming instance the dominant
  // joint of the hit triangle's nearest vertex; -1 none.
  int hit_joint(int inst, unsigned prim, float b1, float b2) const;

  // The closest hit in (tnear, tfar), or nothing. `coherent` marks camera rays (a traversal hint).
  std::optional<Hit> intersect(const Ray& ray, bool coherent = false) const;
  // The closest hit on instance inst alone (others are passed through, coincident surfaces too), never
  // on its triangle skip_prim (>= 0: a ray leaving that triangle): subsurface walks stay in the object
  // they entered.
  std::optional<Hit> intersect_instance(const Ray& ray, int inst, int skip_prim = -1) const;
  // Whether anything lies in (tnear, tfar): shadow rays.
  bool occluded(const Ray& ray) const;
  // occluded() for up to 16 rays at once (Embree's ray packets, 8 or 16 wide by the machine: rays from one
  // point, such as a vertex's sky samples, traverse together). blocked[i] as occluded(rays[i]).
  void occluded_many(const Ray* rays, int n, bool* blocked) const;
  // occluded_many's packet width: 16 or 8 where the device traces that width natively, else 1. set_packet_width
  // narrows it (tests: every width the machine has); a width the device lacks is refused.
  int packet_width() const { return packet_width_; }
  void set_packet_width(int width);

  // The Embree scene, for benchmarks that measure Embree itself (tools/bench_render).
  RTCScene top() const { return top_.get(); }
  // The instance index of an Embree hit in top() (flattened or instanced).
  static int hit_instance(const RTCHit& h) {
    return static_cast<int>(h.instID[0] != RTC_INVALID_GEOMETRY_ID ? h.instID[0] : h.geomID);
  }
  const SceneGeometry& geometry() const { return geometry_; }
  int instance_count() const { return static_cast<int>(geometry_.instances.size()); }
  bool instance_moves(int inst) const { return steps_[inst] > 1; }
  // World bounds of the committed top scene (union over the shutter).
  Imath::Box3f bounds() const;

  // The instance's world transform at ray time in [0, 1], interpolated exactly as Embree does.
  Affine3f instance_transform(int inst, float time) const;
  // World surface data of triangle prim of instance inst at barycentrics (b1, b2) (Embree's u, v).
  SurfacePoint surface_point(int inst, unsigned prim, float b1, float b2, float time) const;
  // World positions of triangle prim's vertices at ray time.
  void triangle_vertices(int inst, unsigned prim, float time, Imath::V3f out[3]) const;
  // Object-space area of one triangle.
  float object_area(int mesh, unsigned prim) const;

 private:
  void set_flat(size_t i, const Imath::M44d& world);  // instance i holds still: world-space triangles
  void build_mesh_scene(int mesh);                    // commits mesh_scenes_[mesh] (its BVH) once

  const EmbreeDevice& device_;
  const SceneGeometry& geometry_;
  // Per mesh, its object-space BVH for instances. Built on first use: an instance that holds still is
  // flattened (set_flat), so only motion-blurred rigid instances need it (the HIGH-quality builds of every
  // mesh were 70 ms of a process's start-up, for scenes without motion blur never traversed).
  std::vector<EmbreeScene> mesh_scenes_;
  std::vector<char> mesh_built_;
  std::vector<EmbreeGeometry> instances_;
  std::vector<EmbreeGeometry> flat_;  // world-space copy of an instance's triangles, made on first use
  std::vector<char> attached_flat_;   // per instance: 1 = flat geometry attached as ID i, 0 = instance
  std::vector<int> steps_;
  std::vector<Affine3f> static_xf_;   // valid when steps_ == 1
  std::vector<Affine3f> static_cof_;  // its cofactor matrix (normal transform), same layout, no translation
  // Per mesh, what surface_point reads at a hit, laid out for few cache misses: per triangle its three
  // vertices' positions and normals (18 floats, so one hit touches one or two cache lines instead of
  // the index, position and normal arrays), and whether the material reads UVs / tangents at all.
  struct ShadingMesh {
    std::vector<float> tri;  // 18 per triangle: p0 n0 p1 n1 p2 n2 (n = 0 when the mesh has no normals)
    bool normals = false, uvs = false, tangents = false;
  };
  std::vector<ShadingMesh> shading_;
  // Deforming instances: world positions and normals per step (empty until set_deformed_vertices).
  // Embree sees the skin in two parts of its own scene: part 0, the triangles whose vertices hold still
  // over the shutter (all of them when the skin has one step), one time step, refitted while the part's
  // triangle set stays the same; part 1, the triangles that move, with every vertex time step, rebuilt
  // per frame (Embree 3 has no refit for motion blur), paired into quads (half the primitives, half
  // the motion-blur build; a lone triangle is a quad with v3 = v2). Hits are mapped back to mesh
  // triangles and their barycentrics (to_mesh_hit).
  struct SkinQuad {
    uint32_t v[4];    // Embree's quad: triangles (v0 v1 v3) and (v2 v3 v1)
    uint32_t tri[2];  // their mesh triangles; tri[1] = kNoTriangle for a lone triangle (v3 = v2)
  };
  static constexpr uint32_t kNoTriangle = 0xFFFFFFFFu;
  struct Deformed {
    std::vector<std::vector<Imath::V3f>> p, n;
    EmbreeGeometry part[2];
    std::vector<uint32_t> still_tris;  // part 0: Embree primID -> mesh triangle
    std::vector<SkinQuad> quads;       // part 1: Embree primID -> quad
    std::vector<uint32_t> local_of;    // per mesh triangle: part 0 primID, or part 1 2 * quad + half
    std::vector<char> part_of;         // per mesh triangle: 0 still, 1 moving
    size_t moving_steps = 0;           // time steps of part[1]
    EmbreeScene scene;  // the skin's own BVH (instanced into the top scene by `instance`)
    EmbreeGeometry instance;
  };
  // Which half of a part-1 quad Embree's (u, v) lies in: Embree's quad parametrisation, p = v0 + u (v1 -
  // v0) + v (v3 - v0) on the first triangle (u + v <= 1), v2 + (1 - u) (v3 - v2) + (1 - v) (v1 - v2)
  // on the second.
  static int quad_half(const SkinQuad& q, float u, float v) { return q.tri[1] != kNoTriangle && u + v > 1.0f; }
  // intersect_instance's Embree context and its filter (hits on one instance, never on the skipped triangle).
  struct ConfinedContext;
  static void confine_to_instance(const RTCFilterFunctionNArguments* args);
  // An Embree hit on instance inst (geomID, primID, u, v as Embree reports them) as mesh triangle and
  // its barycentrics.
  void to_mesh_hit(int inst, unsigned geom, Hit& h) const;
  void set_skin_parts(Deformed& d, const Mesh& mesh, std::vector<char> part_of);
  std::vector<Deformed> deformed_;
  bool deformed_set(int inst) const { return !deformed_[inst].p.empty(); }
  SurfacePoint deformed_point(int inst, unsigned prim, float b1, float b2, float time) const;
  EmbreeScene top_;
  int packet_width_ = 1;  // occluded_many's packets (packet_width())
  int native_packet_width_ = 1;
};

}  // namespace gt::render
