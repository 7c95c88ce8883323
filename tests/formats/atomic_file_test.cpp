// Atomic writes: the final name appears only complete, failures remove the temporary and name the
// path, stray temporaries of this/dead processes are removed and those of live ones kept.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <vector>

#include "common/input_error.h"
#include "formats/atomic_file.h"
#include "formats/frame_writer.h"

namespace fs = std::filesystem;
using namespace gt::formats;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(GT_BINARY_DIR) / "test-tmp" / ("atomic-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
int temp_files_in(const fs::path& d) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(d))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}
std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST(AtomicFile, TempNameIsHiddenBesideFinal) {
  const std::string t = temp_path_for("/a/b/c.0001.exr").string();
  const std::string prefix = "/a/b/.c.0001.exr.tmp.", suffix = "-" + std::to_string(::getpid());
  ASSERT_EQ(t.rfind(prefix, 0), 0u) << t;
  ASSERT_GT(t.size(), prefix.size() + suffix.size()) << "carries a host name: " << t;
  EXPECT_EQ(t.substr(t.size() - suffix.size()), suffix) << t;
}

TEST(AtomicFile, OtherHostsTemporariesAreNeverJudged) {
  // Farm nodes share the output folder; a pid from another host says nothing about liveness here.
  const fs::path d = fresh_dir("hosts");
  const std::string mine = temp_path_for(d / "x.exr").filename().string();  // ".x.exr.tmp.<host>-<pid>"
  const std::string host =
      mine.substr(std::string(".x.exr.tmp.").size(), mine.rfind('-') - std::string(".x.exr.tmp.").size());
  std::ofstream(d / (".a.exr.tmp." + host + "-999999999")) << "x";
  std::ofstream(d / ".b.exr.tmp.some-other-node-999999999") << "x";
  EXPECT_EQ(remove_stray_temp_files(d, StrayScope::kDeadProcesses), 1);
  EXPECT_FALSE(fs::exists(d / (".a.exr.tmp." + host + "-999999999")));
  EXPECT_TRUE(fs::exists(d / ".b.exr.tmp.some-other-node-999999999"));
}

TEST(AtomicFile, WritesAndReplaces) {
  const fs::path d = fresh_dir("replace");
  write_text_atomically(d / "x.txt", "one");
  write_text_atomically(d / "x.txt", "two");
  EXPECT_EQ(read_all(d / "x.txt"), "two");
  EXPECT_EQ(temp_files_in(d), 0);
}

TEST(AtomicFile, FailingWriterLeavesNoTempAndKeepsPrevious) {
  const fs::path d = fresh_dir("fail");
  write_text_atomically(d / "x.txt", "complete");
  try {
    write_file_atomically(d / "x.txt", [](const fs::path& temp) {
      std::ofstream(temp) << "half";
      throw std::runtime_error("disk on fire");
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((d / "x.txt").string()), std::string::npos) << what;
    EXPECT_NE(what.find("disk on fire"), std::string::npos) << what;
  }
  EXPECT_EQ(read_all(d / "x.txt"), "complete");
  EXPECT_EQ(temp_files_in(d), 0);
}

TEST(AtomicFile, FolderThatIsAFileFailsWithPath) {
  // As root, permission bits do not stop writes; a path under a regular file always fails.
  const fs::path d = fresh_dir("notdir");
  std::ofstream(d / "plain") << "x";
  const fs::path target = d / "plain" / "frame.exr";
  try {
    write_text_atomically(target, "data");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a folder"), std::string::npos) << e.what();
  }
  EXPECT_EQ(temp_files_in(d), 0);
  EXPECT_EQ(read_all(d / "plain"), "x");
}

TEST(AtomicFile, UnwritableProcFolderFailsOnce) {
  // /proc/self is a folder nobody can create files in, root included.
  EXPECT_THROW(write_text_atomically("/proc/self/gt-frame.exr", "data"), std::runtime_error);
  EXPECT_FALSE(fs::exists("/proc/self/gt-frame.exr"));
}

TEST(AtomicFile, FrameWriterRejectsUnwritableFolderInOneLine) {
  const fs::path d = fresh_dir("writer");
  std::ofstream(d / "plain") << "x";
  for (const fs::path& bad : {d / "plain", d / "plain" / "sub", fs::path("/proc/self/gt-out")}) {
    try {
      FrameWriter w(bad, "f.####", OutputOptions{});
      ADD_FAILURE() << "accepted " << bad;
    } catch (const gt::InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos);
      EXPECT_NE(what.find("cannot write " + bad.string()), std::string::npos) << what;
    }
  }
  EXPECT_EQ(temp_files_in(d), 0);
}

TEST(AtomicFile, RemovesStrayTempsByScope) {
  const fs::path d = fresh_dir("stray");
  fs::create_directories(d / ".labels");
  const std::string self = std::to_string(::getpid());
  for (const std::string& n : std::vector<std::string>{".a.exr.tmp." + self, ".b.exr.tmp.999999999", ".c.exr.tmp.1",
                                                       "keep.exr", ".not-ours.tmp.12x", "d.exr.tmp.5"})
    std::ofstream(d / n) << "x";
  std::ofstream(d / ".labels" / (".00000001.json.tmp." + self)) << "x";

  EXPECT_EQ(remove_stray_temp_files(d, StrayScope::kThisProcess), 2);
  EXPECT_FALSE(fs::exists(d / (".a.exr.tmp." + self)));
  EXPECT_TRUE(fs::exists(d / ".b.exr.tmp.999999999"));

  EXPECT_EQ(remove_stray_temp_files(d, StrayScope::kDeadProcesses), 1) << "pid 999999999 cannot exist";
  EXPECT_TRUE(fs::exists(d / ".c.exr.tmp.1")) << "pid 1 is alive: a concurrent writer's temp is kept";
  EXPECT_TRUE(fs::exists(d / "keep.exr"));
  EXPECT_TRUE(fs::exists(d / ".not-ours.tmp.12x"));
  EXPECT_TRUE(fs::exists(d / "d.exr.tmp.5")) << "only hidden names are ours";
  EXPECT_EQ(remove_stray_temp_files(d / "missing", StrayScope::kDeadProcesses), 0);
}
