// The module graph of docs/architecture.md, read from the #include lines of every file under src/: the
// decoder is "math only" (paper section 5: its only hook is joint positions) and may include nothing
// but common/; render never sees file formats; formats never composes a scene; only app is above
// pipeline. Also keeps the copied landmark constants (decode/landmark_order.h) in step with
// hand/joints.h by reading its text.
#include "decode/landmark_order.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <fstream>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

TEST(ModuleBoundary, DecodeIncludesNoMotionRenderIoOrHand) {
  const fs::path dir = fs::path(GT_SOURCE_DIR) / "src" / "decode";
  ASSERT_TRUE(fs::is_directory(dir));
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  const std::regex forbidden(R"((^|/)(motion|render|io|formats|pipeline|app|hand)/)");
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

// Which project modules each module's files may include (its own always).
TEST(ModuleBoundary, EveryModuleIncludesOnlyWhatItMayUse) {
  const std::map<std::string, std::set<std::string>> may_use = {
      {"common", {}},
      {"hand", {"common"}},
      {"motion", {"common", "hand"}},
      {"decode", {"common"}},
      {"denoise", {"common"}},
      {"render", {"common", "hand"}},
      {"formats", {"common", "hand", "render"}},
      {"pipeline", {"common", "hand", "motion", "decode", "denoise", "render", "formats"}},
      {"app", {"common", "hand", "motion", "decode", "denoise", "render", "formats", "pipeline"}},
  };
  const fs::path src = fs::path(GT_SOURCE_DIR) / "src";
  const std::regex include(R"(^\s*#\s*include\s*"([a-z_]+)/[^"]+")");
  std::set<std::string> seen_modules;
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(src)) {
    const auto ext = entry.path().extension();
    if (ext != ".h" && ext != ".cpp") continue;
    const std::string module = fs::relative(entry.path(), src).begin()->string();
    ASSERT_TRUE(may_use.count(module)) << "src/" << module << " is a module the graph does not know";
    seen_modules.insert(module);
    std::ifstream in(entry.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string target = m[1].str();
      if (!may_use.count(target)) continue;  // not a project module
      ++checked;
      EXPECT_TRUE(target == module || may_use.at(module).count(target))
          << fs::relative(entry.path(), src).string() << ":" << n << ": " << module << " may not include " << target;
    }
  }
  EXPECT_EQ(seen_modules.size(), may_use.size());
  EXPECT_GE(checked, 100);  // the scan really read includes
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
