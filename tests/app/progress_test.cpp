// Progress output: per-frame lines off a terminal, a carriage-return bar with ETA on one, and no
// interleaved lines when many threads report at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include "app/progress.h"

namespace {
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}
}  // namespace

TEST(Progress, OneLinePerFrameOffTerminal) {
  std::FILE* f = std::tmpfile();
  {
    gt::app::Progress p(3, f, false);
    p.frame_done(17, 3.24);
    p.frame_skipped(18);
    p.message("warning: x");
  }
  EXPECT_EQ(contents(f), "frame 17 done 3.240 s\nframe 18 skipped (exists)\nwarning: x\n");
  std::fclose(f);
}

// A frame failure names its file, whose name comes from the scene: escaped like every error (issue 18).
TEST(Progress, MessagesAreEscapedAndCut) {
  std::FILE* f = std::tmpfile();
  {
    gt::app::Progress p(1, f, false);
    p.message(std::string("frame 1 failed: out/\x1b[2J\x07\xff.png\nsecond", 37) + std::string(5000, 'x'));
  }
  const std::string out = contents(f);
  const std::string escaped = "frame 1 failed: out/\\x1b[2J\\x07\\xff.png\\x0asecond";
  EXPECT_EQ(out.substr(0, escaped.size()), escaped);
  EXPECT_NE(out.find("x\u2026\n"), std::string::npos);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1);
  EXPECT_LT(out.size(), 2100u);
  std::fclose(f);
}

TEST(Progress, BarWithEtaOnTerminal) {
  std::FILE* f = std::tmpfile();
  {
    gt::app::Progress p(4, f, true);
    p.frame_done(1, 2.0);
    p.frame_done(2, 2.0);
  }
  const std::string s = contents(f);
  EXPECT_NE(s.find('\r'), std::string::npos);
  EXPECT_NE(s.find("2/4 frames  50%"), std::string::npos) << s;
  EXPECT_NE(s.find("ETA 0:00"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\n') << "finish ends the bar line";
  std::fclose(f);
}

TEST(Progress, ThreadSafeLines) {
  std::FILE* f = std::tmpfile();
  {
    gt::app::Progress p(200, f, false);
    std::vector<std::thread> ts;
    for (int t = 0; t < 4; ++t)
      ts.emplace_back([&p, t] {
        for (int i = 0; i < 50; ++i) p.frame_done(t * 50 + i, 0.5);
      });
    for (auto& t : ts) t.join();
  }
  std::istringstream in(contents(f));
  std::string line;
  int lines = 0;
  const std::regex ok(R"(frame \d+ done 0\.500 s)");
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_TRUE(std::regex_match(line, ok)) << line;
  }
  EXPECT_EQ(lines, 200);
  std::fclose(f);
}

TEST(Progress, DurationFormat) {
  EXPECT_EQ(gt::app::Progress::format_duration(247), "4:07");
  EXPECT_EQ(gt::app::Progress::format_duration(3907), "1:05:07");
  EXPECT_EQ(gt::app::Progress::format_duration(-1), "--:--");
}
