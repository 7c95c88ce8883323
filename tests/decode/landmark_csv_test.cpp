// Landmark CSV reader (decode input): wide rows with or without header and pass-through columns, the long
// per-joint CSV of `gesturetrace motion`, and every kind of bad input named by file and line.
#include "common/input_error.h"
#include "decode/landmark_csv.h"
#include "decode/landmark_order.h"

#include <gtest/gtest.h>

#include <sstream>

using namespace gt::decode;

namespace {

std::string wide_values(double base) {
  std::ostringstream s;
  for (int i = 0; i < 63; ++i) s << (i ? "," : "") << base + i;
  return s.str();
}

std::string long_frame(int frame, bool drop_last = false) {
  std::ostringstream s;
  for (size_t j = 0; j < kWebXrJoints.size() - (drop_last ? 1 : 0); ++j)
    s << frame << ",one,two," << kWebXrJoints[j].name << "," << j << "," << 10 * j << "," << -double(j) << ",0.5\n";
  return s.str();
}

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
  std::istringstream in(text);
  try {
    LandmarkCsvReader r(in, "in.csv");
    LandmarkRow row;
    while (r.next(row)) {
    }
    ADD_FAILURE() << "accepted";
  } catch (const gt::InputError& e) {
    EXPECT_EQ(e.file(), "in.csv");
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(LandmarkCsv, WideWithHeaderAndPassThrough) {
  std::string header = "label,id";
  for (int i = 0; i < 63; ++i) header += "," + std::string(1, "xyz"[i % 3]) + std::to_string(i / 3);
  std::istringstream in(header + "\nfist,a," + wide_values(1) + "\r\n\nfive,b," + wide_values(2) + "\n");
  LandmarkCsvReader r(in, "in.csv");
  EXPECT_FALSE(r.long_format());
  ASSERT_EQ(r.passthrough_names().size(), 2u);
  EXPECT_EQ(r.passthrough_names()[1], "id");
  LandmarkRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.passthrough[0], "fist");
  EXPECT_EQ(row.line, 2);
  EXPECT_DOUBLE_EQ(row.points[20].z, 63);
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 4);
  EXPECT_DOUBLE_EQ(row.points[0].x, 2);
  EXPECT_FALSE(r.next(row));
}

TEST(LandmarkCsv, WideWithoutHeader) {
  std::istringstream in(wide_values(0) + "\n" + wide_values(5) + "\n");
  LandmarkCsvReader r(in, "in.csv");
  EXPECT_TRUE(r.passthrough_names().empty());
  LandmarkRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_DOUBLE_EQ(row.points[1].y, 4);
  ASSERT_TRUE(r.next(row));
  EXPECT_DOUBLE_EQ(row.points[0].x, 5);
  EXPECT_FALSE(r.next(row));
}

TEST(LandmarkCsv, LongMotionCsvDropsMetacarpals) {
  std::istringstream in("frame,from_gesture,to_gesture,joint,x,y,z,t\n" + long_frame(0) + long_frame(1));
  LandmarkCsvReader r(in, "in.csv");
  EXPECT_TRUE(r.long_format());
  LandmarkRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.passthrough[0], "0");
  EXPECT_EQ(row.line, 2);
  // landmark 5 (index MCP) is WebXR joint 6 (index-finger-phalanx-proximal): x = 6.
  EXPECT_DOUBLE_EQ(row.points[5].x, 6);
  EXPECT_DOUBLE_EQ(row.points[20].y, 240);
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.passthrough[0], "1");
  EXPECT_EQ(row.line, 27);
  EXPECT_FALSE(r.next(row));
}

TEST(LandmarkCsv, BadInputNamesFileAndLine) {
  const std::string good = wide_values(0);
  expect_error(good + "\n" + good + ",7\n", "line 2", "expected 63 columns, got 64");
  expect_error(good + "\n" + good.substr(0, good.rfind(',')) + ",abc\n", "line 2", "column z20: expected a number");
  expect_error(good + "\n" + good.substr(0, good.rfind(',')) + ",nan\n", "line 2", "finite");
  expect_error(good + "\n" + good.substr(0, good.rfind(',')) + ",1e999\n", "line 2", "expected a number");
  expect_error("1,2,3\n", "line 1", "too few columns");
  expect_error("", "line 1", "empty file");
  expect_error("frame,from_gesture,to_gesture,joint,x,y,z,t\n" + long_frame(0, true), "line 2",
               "lacks joint 'pinky-finger-tip'");
  expect_error("frame,from_gesture,to_gesture,joint,x,y,z\n0,a,b,elbow,1,2,3\n", "line 2", "unknown WebXR joint");
  expect_error("frame,from_gesture,to_gesture,joint,x,y,z\n0,a,b,wrist,1,2,3\n0,a,b,wrist,1,2,3\n", "line 3",
               "given twice");
  expect_error("frame,from_gesture,to_gesture,joint,x,y,z\n0,a,b,wrist,1,2\n", "line 2", "expected 7 columns");
}

TEST(LandmarkCsv, KeypointClassifierLayoutIs2d) {
  // Class id + 42 numbers (x, y per landmark), no header: one pass-through column, z = 0, planar.
  std::ostringstream s;
  for (int r = 0; r < 2; ++r) {
    s << r;
    for (int i = 0; i < 42; ++i) s << ',' << (r * 100 + i) * 0.01;
    s << '\n';
  }
  std::istringstream in(s.str());
  LandmarkCsvReader reader(in, "kp.csv");
  EXPECT_TRUE(reader.planar_layout());
  ASSERT_EQ(reader.passthrough_names().size(), 1u);
  LandmarkRow row;
  ASSERT_TRUE(reader.next(row));
  EXPECT_EQ(row.passthrough[0], "0");
  EXPECT_DOUBLE_EQ(row.points[20].x, 0.40);
  EXPECT_DOUBLE_EQ(row.points[20].y, 0.41);
  for (const auto& p : row.points) EXPECT_EQ(p.z, 0.0);
  ASSERT_TRUE(reader.next(row));
  EXPECT_DOUBLE_EQ(row.points[1].x, 1.02);
  EXPECT_FALSE(reader.next(row));
}

TEST(LandmarkCsv, HeaderNamesTell2dFrom3d) {
  std::ostringstream h, r;
  h << "id";
  r << "a";
  for (int i = 0; i < 21; ++i) h << ",x" << i << ",y" << i;
  for (int i = 0; i < 42; ++i) r << ',' << i;
  std::istringstream in(h.str() + "\n" + r.str() + "\n");
  LandmarkCsvReader reader(in, "kp.csv");
  EXPECT_TRUE(reader.planar_layout());
  ASSERT_EQ(reader.passthrough_names(), std::vector<std::string>{"id"});
  expect_error("1,2,3\n", "line 1", "at least 42");
  std::ostringstream bad;
  bad << "0";
  for (int i = 0; i < 42; ++i) bad << ',' << i;
  expect_error(bad.str() + "\n" + bad.str() + ",7\n", "line 2", "expected 43 columns, got 44");
  expect_error(bad.str() + "\n" + bad.str().substr(0, bad.str().rfind(',')) + ",oops\n", "line 2", "column y20");
}
