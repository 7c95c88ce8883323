// Labels sidecar: frames recorded in any order or over several runs give the same labels.csv/json
// bytes as one ordered run; CSV quoting; re-recording a frame replaces its row.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "formats/labels_sidecar.h"

namespace fs = std::filesystem;
using namespace gt::formats;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(GT_BINARY_DIR) / "test-tmp" / ("labels-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
std::vector<LabelRow> sample_rows() {
  std::vector<LabelRow> rows;
  const char* gestures[] = {"one -> two", "two", "two -> three", "three"};
  for (int f = 1; f <= 12; ++f) {  // few frames: each record fsyncs three files
    LabelRow r;
    r.frame = f;
    r.file = "counting." + std::string(f < 10 ? "000" : "00") + std::to_string(f) + ".exr";
    r.gesture = gestures[(f - 1) / 3];
    r.decoded_label = f < 3 ? "one" : (f < 9 ? "two" : "three");
    r.snapshot = f % 3 == 0;
    r.fingers_matched = f % 6;
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

TEST(LabelsSidecar, OrderAndRunSplitDoNotChangeBytes) {
  const auto rows = sample_rows();
  const fs::path a = fresh_dir("ordered"), b = fresh_dir("shuffled");
  for (const auto& r : rows) LabelsSidecar(a).record(r);

  auto shuffled = rows;
  std::mt19937 rng(7);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  // Two "farm chunks" with separate sidecar objects, as separate processes would have.
  for (size_t i = 0; i < shuffled.size() / 2; ++i) LabelsSidecar(b).record(shuffled[i]);
  for (size_t i = shuffled.size() / 2; i < shuffled.size(); ++i) LabelsSidecar(b).record(shuffled[i]);

  EXPECT_EQ(read_all(a / "labels.csv"), read_all(b / "labels.csv"));
  EXPECT_EQ(read_all(a / "labels.json"), read_all(b / "labels.json"));
  EXPECT_EQ(LabelsSidecar(b).rows(), rows);
  EXPECT_EQ(read_all(a / "labels.csv"), labels_csv(rows));

  // Rebuilding from the per-frame rows alone reproduces the merged files.
  const std::string csv = read_all(b / "labels.csv");
  fs::remove(b / "labels.csv");
  LabelsSidecar(b).rebuild();
  EXPECT_EQ(read_all(b / "labels.csv"), csv);
}

// Deferred merging (the render command merges every few seconds): rows recorded without a merge leave
// the merged files untouched until rebuild(), which then gives the bytes of merging after every row.
TEST(LabelsSidecar, DeferredMergeGivesTheSameBytes) {
  const auto rows = sample_rows();
  const fs::path a = fresh_dir("eager"), b = fresh_dir("deferred");
  for (const auto& r : rows) LabelsSidecar(a).record(r);
  for (const auto& r : rows) LabelsSidecar(b).record(r, /*rebuild_merged=*/false);
  EXPECT_FALSE(fs::exists(b / "labels.csv"));
  EXPECT_EQ(LabelsSidecar(b).rows(), rows);
  LabelsSidecar(b).rebuild();
  EXPECT_EQ(read_all(a / "labels.csv"), read_all(b / "labels.csv"));
  EXPECT_EQ(read_all(a / "labels.json"), read_all(b / "labels.json"));
}

TEST(LabelsSidecar, CsvLayoutAndQuoting) {
  LabelRow r;
  r.frame = 3;
  r.file = "f.0003.png";
  r.gesture = "ok, \"sure\"";
  r.decoded_label = "";
  r.snapshot = true;
  r.fingers_matched = 4;
  EXPECT_EQ(labels_csv({r}),
            "frame,file,gesture,decoded_label,snapshot,fingers_matched\n"
            "3,f.0003.png,\"ok, \"\"sure\"\"\",,yes,4\n");
}

TEST(LabelsSidecar, RerecordReplacesRow) {
  const fs::path d = fresh_dir("rerecord");
  LabelsSidecar s(d);
  auto rows = sample_rows();
  s.record(rows[0]);
  rows[0].decoded_label = "changed";
  s.record(rows[0]);
  ASSERT_EQ(s.rows().size(), 1u);
  EXPECT_EQ(s.rows()[0].decoded_label, "changed");
  EXPECT_TRUE(fs::exists(s.row_path(1)));
  EXPECT_EQ(s.row_path(1).filename(), "00000001.json");
}
