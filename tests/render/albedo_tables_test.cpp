// The GGX albedo tables compiled into the renderer (render/albedo_tables_data.inc) are the computation's
// numbers bit for bit, so renders are the same as when every process integrated them at start-up.
#include "render/albedo_tables.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

namespace gt::render {
namespace {

TEST(AlbedoTables, CompiledTablesEqualTheirComputation) {
  const AlbedoTables computed = compute_albedo_tables();
  const AlbedoTables& compiled = albedo_tables();
  const bool same = std::memcmp(computed.ea.data(), compiled.ea.data(), sizeof computed.ea) == 0 &&
                    std::memcmp(computed.eb.data(), compiled.eb.data(), sizeof computed.eb) == 0 &&
                    std::memcmp(computed.ea_avg.data(), compiled.ea_avg.data(), sizeof computed.ea_avg) == 0 &&
                    std::memcmp(computed.eb_avg.data(), compiled.eb_avg.data(), sizeof computed.eb_avg) == 0;
  if (!same) {
    const std::string path = std::string(GT_BINARY_DIR) + "/albedo_tables_data.inc";
    std::ofstream(path) << albedo_tables_source(computed);
    ADD_FAILURE() << "src/render/albedo_tables_data.inc is stale: copy the regenerated " << path << " over it";
  }
  // The tables are albedos: within [0, 1], Ea >= Eb, and the average of a column between its extremes.
  for (int i = 0; i < kMuRes * kRRes; ++i) {
    EXPECT_GE(compiled.eb[i], 0.0f);
    EXPECT_LE(compiled.ea[i], 1.0f + 1e-4f);
    EXPECT_GE(compiled.ea[i], compiled.eb[i]);
  }
  EXPECT_GT(compiled.ea_avg[0], 0.99f);  // a near-mirror reflects everything under Fresnel 1
  EXPECT_LT(compiled.ea_avg[kRRes - 1], compiled.ea_avg[0]);  // rough GGX loses energy to masking
}

}  // namespace
}  // namespace gt::render
