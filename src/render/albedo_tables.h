// GGX directional-albedo tables of the glTF BSDF (render/bsdf.cpp) over (mu = cos theta_o, r = sqrt(alpha)):
// Ea for Fresnel = 1, Eb for Fresnel = (1 - wo.m)^5, so Schlick's E(F0) = F0 Ea + (1 - F0) Eb, and their
// cosine-weighted averages. The mu axis is uniform in sqrt(mu): albedos change fastest at grazing angles,
// where the Fresnel term rises and masking sets in, and linear interpolation there would otherwise break
// energy balance by ~0.5%.
//
// compute_albedo_tables() integrates them (1024 visible-normal samples per node, ~0.1-0.3 s CPU, once per
// process, which every render used to pay on its first shaded sample, holding the other threads at the
// static initialisation). albedo_tables() returns the same numbers compiled in from
// albedo_tables_data.inc; the test AlbedoTables.CompiledTablesEqualTheirComputation checks that they are
// bit-identical to the computation and writes a regenerated file when they are not.
#pragma once

#include <array>
#include <string>

namespace gt::render {

inline constexpr int kMuRes = 48;
inline constexpr int kRRes = 32;

struct AlbedoTables {
  std::array<float, kMuRes * kRRes> ea{}, eb{};
  std::array<float, kRRes> ea_avg{}, eb_avg{};
};

AlbedoTables compute_albedo_tables();
const AlbedoTables& albedo_tables();
// The C++ source of albedo_tables_data.inc for t (hexadecimal floats: exact).
std::string albedo_tables_source(const AlbedoTables& t);

}  // namespace gt::render
