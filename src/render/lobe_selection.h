// The probability with which the glTF BSDF (render/bsdf.cpp) samples its specular lobe rather than the
// cosine lobe, chosen to minimise the variance of f cos / pdf: the second moment of the one-sample mixture
// estimator, integral (f cos)^2 / (a p_spec + (1 - a) p_cos), under uniform light. Picking the lobe in
// proportion to its albedo (pbrt's and Cycles' rule, and ours before) is optimal only when each lobe's pdf
// is proportional to its own f cos. The visible-normal samples of a rough GGX lobe are not (many fall
// below the horizon, and its f cos is nearly cosine-shaped, which the cosine lobe samples better), so the
// optimum samples it less: at roughness 0.9 and normal view, not at all. At grazing views it samples it
// more; glossy lobes keep about the albedo rule. Dielectrics only: Bsdf moves from the table to the rule as
// metallic goes to 1 (a metal's cosine lobe is its multiple scattering, of another shape).
//
// The table is over (sqrt(mu_o), r = sqrt(alpha), w), w being the albedo rule's probability, which stands
// for the two lobes' shares: for each (mu_o, r) the unit specular lobe (F0 0.04) and the unit diffuse layer
// under it are mixed by w, and a is the minimiser on a grid of 1/64. compute_lobe_table() integrates it
// (2048 samples per (mu_o, r), half from each lobe; ~1 s); lobe_table() returns the same numbers compiled
// in from lobe_selection_data.inc, which the test LobeSelection.CompiledTableEqualsItsComputation checks
// bit for bit (and regenerates when stale).
#pragma once

#include <array>
#include <string>

namespace gt::render {

inline constexpr int kLobeMuRes = 16;
inline constexpr int kLobeRRes = 16;
inline constexpr int kLobeWRes = 17;

struct LobeTable {
  std::array<float, kLobeMuRes * kLobeRRes * kLobeWRes> a{};  // [mu][r][w]
};

LobeTable compute_lobe_table();
const LobeTable& lobe_table();
std::string lobe_table_source(const LobeTable& t);  // the C++ source of lobe_selection_data.inc

// The specular lobe's selection probability at mu_o = cos theta_o, r = sqrt(alpha) and the albedo rule's w,
// interpolated; 0 at w = 0. (Not 1 at w = 1: a rough lobe seen head-on is sampled better by the cosine lobe
// even alone; Bsdf does not look up w = 1, where it has no cosine lobe.) The table's specular lobe includes
// its multiple scattering, which the albedo rule counts on the cosine side: for a black rough dielectric the
// rule's w is ~4% below the table's, well inside a cell.
float specular_selection(const LobeTable& t, float mu_o, float r, float w);

}  // namespace gt::render
