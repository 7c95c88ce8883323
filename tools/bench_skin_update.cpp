// bench_skin_update: the per-frame update of a skinned hand (issue 13), as the render job does it:
// skinning at every motion step (pipeline SkinnedHand::pose), then the Embree vertex update and commit
// (Renderer::set_deformed_vertices + set_instance_transforms). Google Benchmark; frames cycle through the
// scene's sequence so the hand really deforms. Process CPU time (all threads) per frame is reported as
// the counter cpu_ms, since the machine is shared and Embree builds on TBB's workers.
//   bench_skin_update [--scene FILE] [--threads N] [benchmark flags]
// Default scene: scenes/skin-counting.json of the source tree; threads: 2.
#include "pipeline/frame_pose.h"
#include "pipeline/scene_file.h"
#include "pipeline/skin_pose.h"
#include "render/renderer.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace gt;

std::string g_scene = GT_SOURCE_DIR "/scenes/skin-counting.json";
int g_threads = 2;

struct Setup {
  std::unique_ptr<pipeline::Scene> scene;
  render::SceneGeometry geometry;
  std::unique_ptr<pipeline::SkinnedHand> skinned;
  std::unique_ptr<render::Renderer> renderer;
  size_t triangles = 0;
};

Setup& setup() {
  static Setup s = [] {
    Setup t;
    t.scene = pipeline::load_scene(g_scene);
    t.geometry = pipeline::scene_geometry(*t.scene);
    t.skinned = std::make_unique<pipeline::SkinnedHand>(*t.scene, t.geometry);
    render::RenderParts parts = t.scene->render;
    parts.settings.width = 64;
    parts.settings.height = 36;
    t.renderer = std::make_unique<render::Renderer>(t.geometry, parts);
    for (const auto& si : t.geometry.skinned) t.triangles += t.geometry.meshes[si.mesh].indices.size() / 3;
    return t;
  }();
  return s;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// frame f of the sequence, cycling over frames that move (the shutter makes 2 motion steps there).
int frame_at(const Setup& s, int64_t i) { return 1 + static_cast<int>(i % s.scene->sequence.frame_count()); }

void BM_Skinning(benchmark::State& state) {
  Setup& s = setup();
  const render::RenderSettings& settings = s.renderer->settings();
  int64_t i = 0;
  const double c0 = cpu_seconds();
  for (auto _ : state) benchmark::DoNotOptimize(s.skinned->pose(*s.scene, settings, frame_at(s, i++)));
  state.counters["cpu_ms"] = 1e3 * (cpu_seconds() - c0) / static_cast<double>(state.iterations());
  state.counters["triangles"] = static_cast<double>(s.triangles);
}

// Mesh triangles with a vertex that moves over the shutter (what TracingScene rebuilds with motion blur).
size_t moving_triangles(const Setup& s, const pipeline::SkinnedHand::Deformed& d) {
  const auto& idx = s.geometry.meshes[s.geometry.instances[d.instance].mesh].indices;
  std::vector<char> moves(d.positions[0].size(), 0);
  for (size_t st = 1; st < d.positions.size(); ++st)
    for (size_t k = 0; k < moves.size(); ++k) moves[k] |= !(d.positions[st][k] == d.positions[0][k]);
  size_t n = 0;
  for (size_t t = 0; t < idx.size() / 3; ++t) n += moves[idx[3 * t]] | moves[idx[3 * t + 1]] | moves[idx[3 * t + 2]];
  return n;
}

// state.range(0): 1 = the scene's shutter (2 motion steps where the hand moves), 0 = no shutter (1 step),
// 2 = the scene's shutter with every vertex moving (the second step shifted 1 mm in x: a hand that moves
// as a whole, the worst case);
// state.range(1): the first of 8 consecutive frames cycled (the same gesture transition: what moves stays
// the same, as from one frame to the next of a sequence; the first frame of a transition regroups, see
// BM_FrameUpdate for the whole sequence).
void BM_EmbreeUpdate(benchmark::State& state) {
  Setup& s = setup();
  render::RenderSettings settings = s.renderer->settings();
  if (state.range(0) == 0) settings.shutter = 0;
  std::vector<std::vector<pipeline::SkinnedHand::Deformed>> posed;
  std::vector<std::vector<std::vector<Imath::M44d>>> xf;
  for (int k = 0; k < 8; ++k) {
    const int f = static_cast<int>(state.range(1)) + k;
    posed.push_back(s.skinned->pose(*s.scene, settings, f));
    xf.push_back(pipeline::instance_transforms(*s.scene, s.geometry, settings, f));
    if (state.range(0) == 2)
      for (auto& d : posed.back()) {
        d.positions.resize(2, d.positions[0]);
        d.normals.resize(2, d.normals[0]);
        for (auto& p : d.positions[1]) p.x += 0.001f;
      }
  }
  int64_t i = 0;
  double cpu = 0;
  for (auto _ : state) {
    const size_t k = static_cast<size_t>(i++ % 8);
    const double c0 = cpu_seconds();
    for (const auto& d : posed[k]) s.renderer->set_deformed_vertices(d.instance, d.positions, d.normals);
    s.renderer->set_instance_transforms(xf[k]);
    cpu += cpu_seconds() - c0;
  }
  state.counters["cpu_ms"] = 1e3 * cpu / static_cast<double>(state.iterations());
  state.counters["steps"] = static_cast<double>(posed[0].empty() ? 0 : posed[0][0].positions.size());
  state.counters["moving_tris"] = static_cast<double>(posed[0].empty() ? 0 : moving_triangles(s, posed[0][0]));
}

void BM_FrameUpdate(benchmark::State& state) {
  Setup& s = setup();
  const render::RenderSettings& settings = s.renderer->settings();
  int64_t i = 0;
  const double c0 = cpu_seconds();
  for (auto _ : state) {
    const int f = frame_at(s, i++);
    for (const auto& d : s.skinned->pose(*s.scene, settings, f))
      s.renderer->set_deformed_vertices(d.instance, d.positions, d.normals);
    s.renderer->set_instance_transforms(pipeline::instance_transforms(*s.scene, s.geometry, settings, f));
  }
  state.counters["cpu_ms"] = 1e3 * (cpu_seconds() - c0) / static_cast<double>(state.iterations());
}

BENCHMARK(BM_Skinning)->Unit(benchmark::kMillisecond)->UseRealTime();
// The counting sequence's five transitions (frames 5-17 fist -> one, 21-33, 37-49, 53-65, 69-81 move).
BENCHMARK(BM_EmbreeUpdate)
    ->ArgNames({"shutter", "frame"})
    ->Args({1, 6})
    ->Args({1, 22})
    ->Args({1, 38})
    ->Args({1, 54})
    ->Args({1, 70})
    ->Args({2, 6})
    ->Args({0, 6})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FrameUpdate)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest{argv[0]};
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--scene") && a + 1 < argc) {
      g_scene = argv[++a];
    } else if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) {
      g_threads = std::max(1, std::atoi(argv[++a]));
    } else {
      rest.push_back(argv[a]);
    }
  }
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(g_threads));
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  try {
    setup();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_skin_update: %s\n", e.what());
    return 2;
  }
  std::printf("scene %s, %zu skinned triangles, %d threads\n", g_scene.c_str(), setup().triangles, g_threads);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
