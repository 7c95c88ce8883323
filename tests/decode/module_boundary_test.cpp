// The decoder is "math only" (DESIGN.md; paper section 5: its only hook is joint positions): no file in
// src/decode may include anything from src/motion, src/render, src/io or src/hand. Also keeps the copied
// landmark constants (decode/landmark_order.h) in step with hand/joints.h by reading its text.
#include "decode/landmark_order.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

TEST(ModuleBoundary, DecodeIncludesNoMotionRenderIoOrHand) {
  const fs::path dir = fs::path(GT_SOURCE_DIR) / "src" / "decode";
  ASSERT_TRUE(fs::is_directory(dir));
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  const std::regex forbidden(R"((^|/)(motion|render|io|hand)/)");
  int files = 0, includes = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const auto ext = entry.path().extension();
    if (ext != ".h" && ext != ".cpp") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      ++includes;
      EXPECT_FALSE(std::regex_search(m[1].str(), forbidden))
          << entry.path().filename().string() << ":" << n << " includes " << m[1].str();
    }
  }
  EXPECT_GE(files, 10);
  EXPECT_GE(includes, 10);  // the scan really read includes
}

TEST(ModuleBoundary, CopiedJointNamesMatchHandJoints) {
  std::ifstream in(fs::path(GT_SOURCE_DIR) / "src" / "hand" / "joints.h");
  if (!in) GTEST_SKIP() << "src/hand/joints.h not found";
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const size_t begin = text.find("kJointNames");
  ASSERT_NE(begin, std::string::npos);
  const std::regex quoted("\"([a-z-]+)\"");
  std::vector<std::string> names;
  const size_t end = text.find("};", begin);
  const std::string block = text.substr(begin, end - begin);
  for (auto it = std::sregex_iterator(block.begin(), block.end(), quoted); it != std::sregex_iterator(); ++it)
    names.push_back((*it)[1]);
  ASSERT_EQ(names.size(), gt::decode::kWebXrJoints.size());
  int landmark = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(names[i], gt::decode::kWebXrJoints[i].name);
    const bool metacarpal = i >= 5 && names[i].find("-metacarpal") != std::string::npos;
    EXPECT_EQ(gt::decode::kWebXrJoints[i].landmark, metacarpal ? -1 : landmark++) << names[i];
  }
  EXPECT_EQ(landmark, 21);
}
