// Decoder benchmark (paper section 5: "decoded ... a matter of milliseconds"): time per snapshot match,
// i.e. angle recovery from 21 landmarks (hand_shape) plus the best-fit search over the default decoding
// library, and one StreamDecoder observation. Google Benchmark; run build/tools/bench_decode.
#include "decode/best_fit.h"
#include "decode/stream_decoder.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using gt::decode::Landmarks;

// The MediaPipe "victory" world landmarks (shared data sample), a real hand for realistic branch paths.
Landmarks victory() {
  const double v[63] = {0.0169,  0.0863,  0.0358,  0.0419,  0.0567,  0.0195,  0.0504,  0.0318,  0.0023,
                        0.0433,  0.0090,  -0.0250, 0.0160,  0.0050,  -0.0369, 0.0245,  -0.0135, 0.0041,
                        0.0248,  -0.0413, -0.0029, 0.0259,  -0.0619, -0.0102, 0.0231,  -0.0797, -0.0315,
                        0.0007,  -0.0060, 0.0049,  0.0077,  -0.0170, -0.0297, 0.0175,  0.0090,  -0.0369,
                        0.0145,  0.0175,  -0.0113, -0.0181, 0.0061,  -0.0027, -0.0102, 0.0053,  -0.0347,
                        0.0044,  0.0284,  -0.0330, 0.0039,  0.0361,  -0.0075, -0.0318, 0.0299,  -0.0089,
                        -0.0240, 0.0215,  -0.0276, -0.0085, 0.0319,  -0.0324, -0.0129, 0.0387,  -0.0172};
  Landmarks p;
  for (int i = 0; i < 21; ++i) p[i] = Imath::V3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  return p;
}

std::string library_path() { return std::string(GT_SOURCE_DIR) + "/models/decoding.json"; }

void BM_HandShape(benchmark::State& state) {
  const Landmarks p = victory();
  for (auto _ : state) benchmark::DoNotOptimize(gt::decode::hand_shape(p));
}
BENCHMARK(BM_HandShape);

// One snapshot as `decode --static` and the stream decoder read it: decode_snapshot reads only what the
// library asks (states, for the default library) and runs the best fit with margins.
void BM_SnapshotMatch(benchmark::State& state) {
  const auto lib = gt::decode::load_decoding_library(library_path());
  const Landmarks p = victory();
  for (auto _ : state) benchmark::DoNotOptimize(gt::decode::decode_snapshot(lib, p));
}
BENCHMARK(BM_SnapshotMatch);

// The same with every angle read as well (a library with paper-style angle conditions).
void BM_SnapshotMatchFullRead(benchmark::State& state) {
  const auto lib = gt::decode::load_decoding_library(library_path());
  const Landmarks p = victory();
  for (auto _ : state) benchmark::DoNotOptimize(gt::decode::best_fit(lib, gt::decode::hand_shape(p)));
}
BENCHMARK(BM_SnapshotMatchFullRead);

void BM_StreamObserve(benchmark::State& state) {
  gt::decode::StreamDecoder decoder(gt::decode::load_decoding_library(library_path()));
  Landmarks p = victory();
  long long i = 0;
  for (auto _ : state) {
    // A slowly bending index keeps the detector busy without snapshots every frame.
    p[8].y += 0.0001 * std::sin(0.05 * double(i++));
    benchmark::DoNotOptimize(decoder.observe(p));
  }
}
BENCHMARK(BM_StreamObserve);

// Settle mode (noisy trackers, --settle 5): every observation is filtered, read and decoded, and the hand's
// stillness measured against its bone-length noise.
void BM_StreamObserveSettle(benchmark::State& state) {
  gt::decode::DetectorSettings settle;
  settle.settle_frames = 5;
  gt::decode::StreamDecoder decoder(gt::decode::load_decoding_library(library_path()), settle);
  Landmarks p = victory();
  long long i = 0;
  for (auto _ : state) {
    p[8].y += 0.0001 * std::sin(0.05 * double(i++));
    benchmark::DoNotOptimize(decoder.observe(p));
  }
}
BENCHMARK(BM_StreamObserveSettle);

}  // namespace

BENCHMARK_MAIN();
