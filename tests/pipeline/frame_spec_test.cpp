// --frames parsing: accepted forms, sorting/uniqueness, and the error messages for bad specs.
#include <gtest/gtest.h>

#include "common/input_error.h"
#include "pipeline/frame_spec.h"

using gt::pipeline::parse_frame_spec;

TEST(FrameSpec, SingleRangeStepAndLists) {
  EXPECT_EQ(parse_frame_spec("17", 1, 120), (std::vector<int>{17}));
  EXPECT_EQ(parse_frame_spec("3-6", 1, 120), (std::vector<int>{3, 4, 5, 6}));
  EXPECT_EQ(parse_frame_spec("1-10x3", 1, 120), (std::vector<int>{1, 4, 7, 10}));
  EXPECT_EQ(parse_frame_spec("1-10:4", 1, 120), (std::vector<int>{1, 5, 9}));
  EXPECT_EQ(parse_frame_spec(" 5 , 1-2 ,9", 1, 120), (std::vector<int>{1, 2, 5, 9}));
  EXPECT_EQ(parse_frame_spec("0", 0, 0), (std::vector<int>{0}));
}

TEST(FrameSpec, SortedAndUniqueAcrossOverlaps) {
  EXPECT_EQ(parse_frame_spec("8-10,1-9x4,9", 1, 20), (std::vector<int>{1, 5, 8, 9, 10}));
}

namespace {
std::string error_of(const std::string& spec, int first = 1, int last = 120) {
  try {
    parse_frame_spec(spec, first, last);
  } catch (const gt::InputError& e) {
    EXPECT_EQ(e.where(), "--frames");
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
    return e.what();
  }
  ADD_FAILURE() << "no error for \"" << spec << "\"";
  return "";
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST(FrameSpec, ErrorsNameTheProblem) {
  EXPECT_TRUE(contains(error_of(""), "empty frame list"));
  EXPECT_TRUE(contains(error_of("1,,3"), "empty item"));
  EXPECT_TRUE(contains(error_of("1,"), "empty item"));
  EXPECT_TRUE(contains(error_of("20-10"), "reversed range: write 10-20"));
  EXPECT_TRUE(contains(error_of("1-10x0"), "step must be at least 1"));
  EXPECT_TRUE(contains(error_of("1-10x"), "step"));
  EXPECT_TRUE(contains(error_of("-5"), "negative"));
  EXPECT_TRUE(contains(error_of("abc"), "expected a number"));
  EXPECT_TRUE(contains(error_of("5y"), "unexpected 'y'"));
  EXPECT_TRUE(contains(error_of("1-5-7"), "unexpected"));
  EXPECT_TRUE(contains(error_of("121"), "frame 121 is outside the sequence's frames 1-120"));
  EXPECT_TRUE(contains(error_of("0-3"), "frame 0 is outside"));
  EXPECT_TRUE(contains(error_of("1-9999999999"), "too large"));
}
