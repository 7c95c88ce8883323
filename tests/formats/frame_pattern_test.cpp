// Frame name patterns: #### and %04d padding, extension from format, errors for bad patterns.
#include <gtest/gtest.h>

#include "common/input_error.h"
#include "formats/frame_pattern.h"

using gt::formats::expand_frame_pattern;
using gt::formats::FramePattern;

TEST(FramePattern, HashesAndPrintfPad) {
  EXPECT_EQ(expand_frame_pattern("counting.####", 17, "exr"), "counting.0017.exr");
  EXPECT_EQ(expand_frame_pattern("counting.%04d", 17, "png"), "counting.0017.png");
  EXPECT_EQ(expand_frame_pattern("c_#_x", 3, "exr"), "c_3_x.exr");
  EXPECT_EQ(expand_frame_pattern("shot%d", 123, "exr"), "shot123.exr");
  EXPECT_EQ(expand_frame_pattern("counting.##", 12345, "exr"), "counting.12345.exr") << "wider frames print fully";
  EXPECT_EQ(expand_frame_pattern("counting.####.exr", 1, "exr"), "counting.0001.exr") << "matching extension kept once";
  EXPECT_EQ(FramePattern("a.######", "exr").width(), 6);
}

TEST(FramePattern, BadPatternsThrowWithField) {
  for (const char* bad : {"counting", "a.##.b.##", "a.%04d.####", "a/b.####", "a.%4d", "a.%x", "a.####.png",
                          ".hidden.####", "a%%.####", "a.%0d"}) {
    try {
      FramePattern(bad, "exr", "scene.json");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const gt::InputError& e) {
      EXPECT_EQ(e.file(), "scene.json");
      EXPECT_EQ(e.where(), "/output/name");
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}
