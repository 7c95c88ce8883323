// Skinned meshes (issue 13; glTF 2.0 "Skins"; skinned-hands.md section 2): each vertex follows up to
// K joints with normalised weights, p' = sum_i w_i * p * M_i (row vectors; M_i = inverseBind_i *
// jointWorld_i). Linear blend skinning (LBS) blends the matrices; dual-quaternion skinning (DQS, Kavan,
// Collins, Zara, O'Sullivan 2007) blends rigid motions as unit dual quaternions, so a twisting joint
// keeps its volume where LBS collapses ("candy wrapper"). Normals: LBS by the blended matrix's cofactor
// (inverse transpose up to scale), DQS by the blended rotation.
#pragma once

#include "common/name_table.h"

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gt::render {

enum class SkinningMethod { Linear, DualQuaternion };
inline constexpr NameTable<SkinningMethod, 2> kSkinningMethodNames{
    {{"linear", SkinningMethod::Linear}, {"dual-quaternion", SkinningMethod::DualQuaternion}}};

// Per-vertex influences of a skinned mesh: `count` vertices x `per_vertex` slots, weights normalised
// to sum 1 per vertex (unused slots weight 0, joint 0).
struct SkinWeights {
  int per_vertex = 0;
  std::vector<uint16_t> joint;  // skin-joint index per slot
  std::vector<float> weight;
  size_t vertex_count() const { return per_vertex > 0 ? weight.size() / per_vertex : 0; }
  // The skin joint with the largest weight of vertex v.
  int dominant(size_t v) const;
};

// Normalise raw weights in place (each vertex's sum -> 1). Returns the first vertex whose weights are
// negative, not finite or sum to zero, or -1 if all are usable.
long long normalise_skin_weights(SkinWeights& w);

// Skin `positions` / `normals` (bind space) by per-skin-joint matrices `joint_matrix` (row vectors,
// inverseBind * jointWorld). Output normals are unit length. Sizes must match (std::invalid_argument).
void skin_vertices(const SkinWeights& w, const std::vector<Imath::M44d>& joint_matrix, SkinningMethod method,
                   const std::vector<Imath::V3f>& positions, const std::vector<Imath::V3f>& normals,
                   std::vector<Imath::V3f>& out_positions, std::vector<Imath::V3f>& out_normals);

}  // namespace gt::render
