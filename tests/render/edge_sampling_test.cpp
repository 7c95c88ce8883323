// Object-edge samples (RenderSettings::edge_spp): a pixel whose first spp samples see more than one
// surface takes edge_spp samples in all; every other pixel is bit-identical to a render without them;
// the extended pixels lie on the edges (within the pixel filter's reach of an id change) and cover them;
// with edge_radius_px a band of that width around them too;
// an edge between two static objects (same bone id, other instance) counts; the edge pixels' error
// against a converged render falls with the extra samples; the result is the same for any thread count.
// Hand samples (RenderSettings::hand_spp): a pixel whose samples saw a bone takes hand_spp in all, an edge
// pixel the larger count, a static object none; every other pixel keeps its bits; with hand_radius_px the pixels
// near the bone too.
#include "render/renderer.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace gt::render {
namespace {

using namespace testing;

// A sphere (bone id 1 when as_bone, else a second static object) on a floor, under an area light and a
// dim sky; the camera looks down past the sphere, so its silhouette lies against the floor and the sky.
SceneGeometry edge_scene(bool as_bone) {
  SceneGeometry g;
  add_object(g, make_sphere(0.05f, 24, 48), diffuse(0.7f), translate(0, 0.05, 0), as_bone ? 0 : -1);
  add_object(g, make_floor(0.12f), diffuse(0.4f));
  return g;
}

RenderParts edge_parts(int spp, int edge_spp, uint32_t seed = 1, int threads = 2, float radius = 0, int hand_spp = 0) {
  RenderParts p = basic_parts(48, 32, spp);
  set_constant_environment(p, 0.3f);
  p.lights.areas.push_back(area_light({0.2f, 0.3f, 0.2f}, {0, 0, 0}, {0.1f, 0.1f}, 20));
  p.camera.position = {0, 0.12, 0.3};
  p.camera.look_at = {0, 0.04, 0};
  p.camera.fov_deg = 40;
  p.settings.seed = seed;
  p.settings.threads = threads;
  p.settings.max_depth = 3;
  p.settings.edge_spp = edge_spp;
  p.settings.edge_radius_px = radius;
  p.settings.hand_spp = hand_spp;
  return p;
}

// Pixels within `reach` pixels (Chebyshev) of a pixel-centre change of bone id or of hit / miss (alpha).
std::vector<bool> near_id_change(const FrameBuffers& fb, int reach) {
  const int w = fb.width, h = fb.height;
  auto key = [&](int x, int y) {
    const size_t i = static_cast<size_t>(y) * w + x;
    return fb.bone_id[i] * 2u + (fb.depth[i] < FrameBuffers::kBackgroundDepth ? 1u : 0u);
  };
  std::vector<bool> change(static_cast<size_t>(w) * h, false), near(change.size(), false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x + 1 < w && key(x, y) != key(x + 1, y)) || (y + 1 < h && key(x, y) != key(x, y + 1)))
        change[static_cast<size_t>(y) * w + x] = true;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u >= 0 && v >= 0 && u < w && v < h && change[static_cast<size_t>(v) * w + u])
            near[static_cast<size_t>(y) * w + x] = true;
        }
  return near;
}

TEST(EdgeSamples, OnlyEdgePixelsTakeThemAndEveryOtherPixelIsBitIdentical) {
  const SceneGeometry g = edge_scene(true);
  const FrameBuffers plain = render_frame(g, edge_parts(8, 0));
  const FrameBuffers edged = render_frame(g, edge_parts(8, 64));
  // The filter (Blackman-Harris, radius 1.5 px) reaches 2 pixel centres from an edge.
  const std::vector<bool> near = near_id_change(plain, 2), at = near_id_change(plain, 0);
  size_t extended = 0, at_edge = 0, at_edge_extended = 0;
  for (size_t i = 0; i < plain.samples.size(); ++i) {
    ASSERT_EQ(plain.samples[i], 8u);
    ASSERT_TRUE(edged.samples[i] == 8u || edged.samples[i] == 64u) << edged.samples[i];
    if (edged.samples[i] == 64u) {
      ++extended;
      EXPECT_TRUE(near[i]) << "pixel " << i << " took edge samples far from any edge";
    } else {
      EXPECT_EQ(std::memcmp(&plain.rgba[4 * i], &edged.rgba[4 * i], 4 * sizeof(float)), 0) << "pixel " << i;
      EXPECT_EQ(std::memcmp(&plain.variance[3 * i], &edged.variance[3 * i], 3 * sizeof(float)), 0);
      EXPECT_EQ(std::memcmp(&plain.albedo[3 * i], &edged.albedo[3 * i], 3 * sizeof(float)), 0);
      EXPECT_EQ(plain.bone_id[i], edged.bone_id[i]);
      EXPECT_EQ(plain.depth[i], edged.depth[i]);
    }
    if (at[i]) {
      ++at_edge;
      at_edge_extended += edged.samples[i] == 64u;
    }
  }
  // A pixel whose centre differs from its right or lower neighbour's reaches the other side with a good
  // part of its filter, so its 8 samples see both surfaces nearly always (measured 129 of 146; the rest
  // have the edge near their far border).
  ASSERT_GT(at_edge, 40u);
  EXPECT_GT(at_edge_extended, 0.8 * at_edge) << at_edge_extended << " of " << at_edge;
  EXPECT_LT(extended, plain.samples.size() / 3);
}

TEST(EdgeSamples, ARadiusAlsoTakesThePixelsNearAnEdgeAndNoOthers) {
  // edge_radius_px 3: probes 3 px left, right, up and down. Every pixel the own-samples rule takes is
  // still taken; more are; none is farther from an id change than the probe and the filter reach; the
  // rest keep their bits.
  const SceneGeometry g = edge_scene(true);
  const FrameBuffers plain = render_frame(g, edge_parts(8, 0));
  const FrameBuffers own = render_frame(g, edge_parts(8, 64));
  const FrameBuffers probed = render_frame(g, edge_parts(8, 64, 1, 2, 3.0f));
  const std::vector<bool> near = near_id_change(plain, 3 + 2);
  size_t n_own = 0, n_probed = 0;
  for (size_t i = 0; i < plain.samples.size(); ++i) {
    n_own += own.samples[i] == 64u;
    n_probed += probed.samples[i] == 64u;
    if (own.samples[i] == 64u) {
      EXPECT_EQ(probed.samples[i], 64u) << "pixel " << i;
    }
    if (probed.samples[i] == 64u) {
      EXPECT_TRUE(near[i]) << "pixel " << i << " took edge samples far from any edge";
    } else {
      EXPECT_EQ(probed.samples[i], 8u);
      EXPECT_EQ(std::memcmp(&plain.rgba[4 * i], &probed.rgba[4 * i], 4 * sizeof(float)), 0) << "pixel " << i;
    }
  }
  std::printf("edge pixels: own samples %zu, radius 3 %zu, of %zu\n", n_own, n_probed, plain.samples.size());
  // A band about 2 x 3 px wide instead of about 2 px along every edge (measured 597 against 202).
  EXPECT_GT(n_probed, 2 * n_own) << n_probed << " vs " << n_own;
  EXPECT_LT(n_probed, plain.samples.size() / 2);
}

TEST(EdgeSamples, AnEdgeBetweenTwoStaticObjectsCounts) {
  // Sphere and floor both static (bone id 0): the instance tells them apart.
  const FrameBuffers bone = render_frame(edge_scene(true), edge_parts(8, 64));
  const FrameBuffers statics = render_frame(edge_scene(false), edge_parts(8, 64));
  size_t n_bone = 0, n_static = 0;
  for (size_t i = 0; i < bone.samples.size(); ++i) {
    n_bone += bone.samples[i] == 64u;
    n_static += statics.samples[i] == 64u;
  }
  ASSERT_GT(n_bone, 40u);
  EXPECT_NEAR(static_cast<double>(n_static), static_cast<double>(n_bone), 0.1 * n_bone);
}

TEST(EdgeSamples, EdgePixelsConvergeWithTheExtraSamples) {
  const SceneGeometry g = edge_scene(true);
  const FrameBuffers ref = render_frame(g, edge_parts(1024, 0, 99));
  const FrameBuffers edged0 = render_frame(g, edge_parts(8, 64, 5));
  const std::vector<bool> at = near_id_change(ref, 0);
  double err_plain = 0, err_edge = 0;
  size_t n = 0;
  for (uint32_t seed = 5; seed < 9; ++seed) {
    const FrameBuffers plain = render_frame(g, edge_parts(8, 0, seed));
    const FrameBuffers edged = seed == 5 ? edged0 : render_frame(g, edge_parts(8, 64, seed));
    for (size_t i = 0; i < ref.samples.size(); ++i) {
      if (!at[i] || edged.samples[i] != 64u) continue;
      for (int c = 0; c < 3; ++c) {
        err_plain += std::pow(plain.rgba[4 * i + c] - ref.rgba[4 * i + c], 2);
        err_edge += std::pow(edged.rgba[4 * i + c] - ref.rgba[4 * i + c], 2);
      }
      ++n;
    }
  }
  ASSERT_GT(n, 100u);
  // 8x the samples: the variance of the mean falls about 8x (Sobol strata do better); asserted 4x.
  EXPECT_LT(err_edge * 4, err_plain) << "plain " << err_plain / n << " edge " << err_edge / n;
}

TEST(EdgeSamples, SameBitsForAnyThreadCount) {
  const SceneGeometry g = edge_scene(true);
  RenderParts one = edge_parts(8, 64, 3, 1, 2.0f, 24), two = edge_parts(8, 64, 3, 2, 2.0f, 24);
  one.settings.denoise_features = two.settings.denoise_features = true;
  one.settings.hand_radius_px = two.settings.hand_radius_px = 2;
  const FrameBuffers a = render_frame(g, one), b = render_frame(g, two);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
  for (int h = 0; h < 2; ++h)
    EXPECT_EQ(std::memcmp(a.color_half[h].data(), b.color_half[h].data(), a.color_half[h].size() * sizeof(float)), 0);
}

TEST(HandSamples, PixelsThatSawTheHandTakeThemAndEveryOtherPixelIsBitIdentical) {
  const SceneGeometry g = edge_scene(true);
  const FrameBuffers plain = render_frame(g, edge_parts(8, 0));
  const FrameBuffers hand = render_frame(g, edge_parts(8, 0, 1, 2, 0, 32));
  // A pixel's samples reach 2 pixel centres (the filter); its stored bone id is its centre sample's.
  const std::vector<bool> near = near_id_change(plain, 2);
  size_t interior = 0, taken = 0;
  for (size_t i = 0; i < plain.samples.size(); ++i) {
    ASSERT_TRUE(hand.samples[i] == 8u || hand.samples[i] == 32u) << hand.samples[i];
    const bool bone = plain.bone_id[i] == 1u;
    if (bone && !near[i]) {
      ++interior;
      EXPECT_EQ(hand.samples[i], 32u) << "pixel " << i << " on the bone took no hand samples";
    }
    if (hand.samples[i] == 32u) {
      ++taken;
      EXPECT_TRUE(bone || near[i]) << "pixel " << i << " took hand samples away from the bone";
    } else {
      EXPECT_FALSE(bone) << "pixel " << i;
      EXPECT_EQ(std::memcmp(&plain.rgba[4 * i], &hand.rgba[4 * i], 4 * sizeof(float)), 0) << "pixel " << i;
      EXPECT_EQ(std::memcmp(&plain.variance[3 * i], &hand.variance[3 * i], 3 * sizeof(float)), 0);
    }
  }
  std::printf("hand samples: %zu pixels, %zu of them bone interior, of %zu\n", taken, interior, plain.samples.size());
  ASSERT_GT(interior, 30u);  // measured 51 (the sphere's disc away from its silhouette)
  EXPECT_LT(taken, plain.samples.size() / 2);
}

// RenderSettings::hand_radius_px 2: a pixel also takes the hand's samples when a pixel centre within 2 px sees the
// bone. Every pixel the own-samples rule takes is still taken; more are; none lies farther from a bone pixel than
// the radius (+1: a pixel's stored id is its first sample's, within the filter of its centre); the rest keep their
// bits. At 1 spp the own samples miss most of the silhouette, and the radius takes it.
TEST(HandSamples, ARadiusAlsoTakesThePixelsBesideTheHandAndNoOthers) {
  const SceneGeometry g = edge_scene(true);
  for (int spp : {8, 1}) {
    const FrameBuffers plain = render_frame(g, edge_parts(spp, 0));
    const FrameBuffers own = render_frame(g, edge_parts(spp, 0, 1, 2, 0, 32));
    RenderParts rp = edge_parts(spp, 0, 1, 2, 0, 32);
    rp.settings.hand_radius_px = 2;
    const FrameBuffers radius = render_frame(g, rp);
    const int w = plain.width, h = plain.height;
    size_t n_own = 0, n_radius = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        n_own += own.samples[i] == 32u;
        n_radius += radius.samples[i] == 32u;
        if (own.samples[i] == 32u) {
          EXPECT_EQ(radius.samples[i], 32u) << "spp " << spp << " pixel " << i;
        }
        if (radius.samples[i] == 32u) {
          bool near_bone = false;
          for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx) {
              const int u = x + dx, v = y + dy;
              near_bone = near_bone || (u >= 0 && v >= 0 && u < w && v < h && plain.bone_id[v * w + u] == 1u);
            }
          EXPECT_TRUE(near_bone) << "spp " << spp << " pixel " << i << " took hand samples far from the bone";
        } else {
          ASSERT_EQ(radius.samples[i], static_cast<uint32_t>(spp));
          EXPECT_EQ(std::memcmp(&plain.rgba[4 * i], &radius.rgba[4 * i], 4 * sizeof(float)), 0) << "pixel " << i;
        }
      }
    std::printf("hand pixels at %d spp: own samples %zu, radius 2 %zu, of %zu\n", spp, n_own, n_radius,
                plain.samples.size());
    // A band about 2 px wide around the sphere's disc (measured: 8 spp 197 -> 296, 1 spp 166 -> 296).
    EXPECT_GT(n_radius, n_own + 60) << n_radius << " vs " << n_own;
    EXPECT_LT(n_radius, plain.samples.size() / 2);
  }
}

TEST(HandSamples, EdgePixelsTakeTheLargerCountAndStaticObjectsNone) {
  const SceneGeometry g = edge_scene(true);
  const FrameBuffers edges = render_frame(g, edge_parts(8, 64));
  const FrameBuffers both = render_frame(g, edge_parts(8, 64, 1, 2, 0, 32));
  size_t n64 = 0, n32 = 0;
  for (size_t i = 0; i < edges.samples.size(); ++i) {
    // The same pixels are edge pixels with or without hand samples; the others take 32 or keep 8.
    EXPECT_EQ(edges.samples[i] == 64u, both.samples[i] == 64u) << "pixel " << i;
    n64 += both.samples[i] == 64u;
    n32 += both.samples[i] == 32u;
  }
  EXPECT_GT(n64, 40u);
  EXPECT_GT(n32, 100u);
  // Edge count below the hand count: a silhouette pixel that saw the bone takes the hand's 32.
  const FrameBuffers low_edge = render_frame(g, edge_parts(8, 16, 1, 2, 0, 32));
  for (size_t i = 0; i < edges.samples.size(); ++i)
    if (both.samples[i] == 64u && low_edge.bone_id[i] == 1u) {
      EXPECT_EQ(low_edge.samples[i], 32u) << "pixel " << i;
    }
  // The same sphere as a static object is no hand: edge samples only.
  const FrameBuffers statics = render_frame(edge_scene(false), edge_parts(8, 0, 1, 2, 0, 32));
  for (size_t i = 0; i < statics.samples.size(); ++i) EXPECT_EQ(statics.samples[i], 8u) << "pixel " << i;
}

}  // namespace
}  // namespace gt::render
