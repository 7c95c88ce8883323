// Confinement and message escaping (common/input_policy.h, common/printable.h; issue 18): paths inside a
// root pass, ".." and symlinks that leave every root are refused after resolution, and error text with a
// NUL, an escape sequence and invalid UTF-8 prints escaped on one line, long parts cut with an ellipsis.
#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/printable.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

namespace gt {
namespace {
namespace fs = std::filesystem;

struct Sandbox {
  fs::path dir = fs::temp_directory_path() / ("gt-policy-test-" + std::to_string(::getpid()));
  Sandbox() {
    fs::remove_all(dir);
    fs::create_directories(dir / "root/sub");
    fs::create_directories(dir / "outside");
    std::ofstream(dir / "root/sub/in.txt") << "in";
    std::ofstream(dir / "outside/secret.txt") << "secret";
    fs::create_symlink(dir / "outside/secret.txt", dir / "root/link-out.txt");
    fs::create_symlink(dir / "root/sub/in.txt", dir / "root/link-in.txt");
    fs::create_directory_symlink(dir / "outside", dir / "root/dir-out");
    InputPolicy p;
    p.confined = true;
    p.roots = {*canonical_root(dir / "root")};
    set_policy(p);
  }
  ~Sandbox() {
    set_policy(InputPolicy{});
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

TEST(Confinement, InsideARootPasses) {
  const Sandbox s;
  EXPECT_FALSE(confinement_error(s.dir / "root/sub/in.txt"));
  EXPECT_FALSE(confinement_error(s.dir / "root/sub/../sub/in.txt"));
  EXPECT_FALSE(confinement_error(s.dir / "root/link-in.txt"));          // a symlink that stays inside
  EXPECT_FALSE(confinement_error(s.dir / "root/not-yet-written.png"));  // output names need not exist
}

TEST(Confinement, DotDotAbsoluteAndSymlinkEscapesAreRefused) {
  const Sandbox s;
  const auto up = confinement_error(s.dir / "root/sub/../../outside/secret.txt");
  ASSERT_TRUE(up);
  EXPECT_NE(up->find("outside/secret.txt"), std::string::npos) << *up;
  EXPECT_NE(up->find("outside the allowed roots"), std::string::npos) << *up;
  EXPECT_TRUE(confinement_error("/etc/shadow"));
  EXPECT_TRUE(confinement_error(s.dir / "root/../../../../../../../../etc/shadow"));
  const auto link = confinement_error(s.dir / "root/link-out.txt");
  ASSERT_TRUE(link);  // resolved before the check: the message names the real target
  EXPECT_NE(link->find("outside/secret.txt"), std::string::npos) << *link;
  EXPECT_TRUE(confinement_error(s.dir / "root/dir-out/secret.txt"));
  // A sibling folder whose name merely starts with the root's is not inside it.
  fs::create_directories(s.dir / "root-evil");
  EXPECT_TRUE(confinement_error(s.dir / "root-evil/x"));
}

TEST(Confinement, AnAddedRootAdmitsAndUnconfinedAllowsAll) {
  const Sandbox s;
  InputPolicy p = policy();
  p.roots.push_back(*canonical_root(s.dir / "outside"));
  set_policy(p);
  EXPECT_FALSE(confinement_error(s.dir / "root/link-out.txt"));
  EXPECT_FALSE(confinement_error(s.dir / "outside/secret.txt"));
  set_policy(InputPolicy{});
  EXPECT_FALSE(confinement_error("/etc/shadow"));
  EXPECT_FALSE(canonical_root(s.dir / "root/sub/in.txt"));  // a file is not a root
}

// The symlink swapped after the check (TOCTOU): the name passes confinement_error() while it points inside,
// then is re-pointed outside before the loader opens it. open_confined() checks the file it opened, so the
// swapped link is refused and names the real target; a file opened before a swap stays the checked one.
TEST(Confinement, ASymlinkSwappedAfterTheCheckIsRefusedAtTheOpen) {
  const Sandbox s;
  const fs::path link = s.dir / "root/swapped.txt";
  fs::create_symlink(s.dir / "root/sub/in.txt", link);
  ASSERT_FALSE(confinement_error(link));  // the check sees the inside target
  {
    const OpenedFile held = open_confined("scene.json", "/hand", link);
    fs::remove(link);
    fs::create_symlink(s.dir / "outside/secret.txt", link);
    EXPECT_EQ(held.read_all("scene.json", "/hand"), "in");  // the file that was checked, not the new target
  }
  try {
    (void)open_confined("scene.json", "/hand", link);
    FAIL() << "the swapped symlink was opened";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("scene.json: /hand: path ", 0), 0u) << m;
    EXPECT_NE(m.find("outside/secret.txt"), std::string::npos) << m;
    EXPECT_NE(m.find("outside the allowed roots"), std::string::npos) << m;
  }
  EXPECT_THROW((void)read_confined_file(link.string()), InputError);  // the JSON and library reader
  EXPECT_EQ(read_confined_file((s.dir / "root/link-in.txt").string()), "in");
}

TEST(Confinement, OpenRefusesWhatIsNotARegularFileWithoutBlocking) {
  const Sandbox s;
  const fs::path fifo = s.dir / "root/fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    (void)read_confined_file(fifo.string());  // a blocking open would hang here: no writer
    FAIL() << "a FIFO was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), fifo.string() + ": not a regular file");
  }
  EXPECT_THROW((void)read_confined_file((s.dir / "root/sub").string()), InputError);  // a folder
  try {
    (void)open_confined("prop.gltf", "", s.dir / "root/missing.bin");
    FAIL() << "a missing file was opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.bin\": No such file"), std::string::npos) << e.what();
  }
}

TEST(SafeText, ALibraryMessageLosesTheFileNameTheErrorAlreadyGives) {
  EXPECT_EQ(without_name("Could not open \"/m/sky.exr\": bad magic", "/m/sky.exr"),
            "Could not open the file: bad magic");
  EXPECT_EQ(without_name("read /proc/self/fd/7 failed", "/proc/self/fd/7"), "read the file failed");
  EXPECT_EQ(without_name("no name here", ""), "no name here");
}

TEST(Limits, CheckNamesTheLimitAndHowToRaiseIt) {
  InputPolicy p;
  p.limits.frames = 10;
  set_policy(p);
  EXPECT_NO_THROW(check_limit("s.json", "/sequence", "frames", 10, "a sequence of 10 frames"));
  try {
    check_limit("s.json", "/sequence", "frames", 11, "a sequence of 11 frames");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "s.json: /sequence: a sequence of 11 frames exceeds the limit frames=10 (raise with --limit frames=N)");
  }
  set_policy(InputPolicy{});
}

TEST(SafeText, NulEscapeSequenceAndInvalidUtf8PrintEscapedOnOneLine) {
  const std::string hostile = std::string("a\0b", 3) + "\x1b[31mred\n\xff\xc3(" + "\xe2\x82" + "ok\xc3\xa9";
  const InputError e("scene\x07.json", "/props/0/gltf", "file not found: " + hostile);
  const std::string m = e.what();
  EXPECT_EQ(m,
            "scene\\x07.json: /props/0/gltf: file not found: a\\x00b\\x1b[31mred\\x0a\\xff\\xc3(\\xe2\\x82ok\xc3\xa9");
  for (unsigned char c : m) EXPECT_TRUE(c >= 0x20 && c != 0x7f) << int(c);
  EXPECT_EQ(quote(hostile), "\"a\\x00b\\x1b[31mred\\n\\xff\\xc3(\\xe2\\x82ok\xc3\xa9\"");
}

TEST(SafeText, LongPartsAreCutWithAnEllipsisNeverInsideACharacterOrEscape) {
  const std::string path(5000, 'p');
  const InputError e(path, "/hand", std::string(5000, 'w'));
  const std::string m = e.what();
  EXPECT_LT(m.size(), InputError::kMaxFileChars + InputError::kMaxWhatChars + 40);
  EXPECT_NE(m.find("\u2026"), std::string::npos);
  // Cuts land before a multi-byte character or a \xNN escape, not inside.
  for (size_t n = 1; n < 12; ++n) {
    const std::string cut = printable_cut(std::string(n, 'a') + "\xc3\xa9\xff\xc3\xa9", n + 3);
    EXPECT_EQ(cut.substr(cut.size() - 3), "\u2026");
    const std::string body = cut.substr(0, cut.size() - 3);
    EXPECT_TRUE(body == std::string(n, 'a') || body == std::string(n, 'a') + "\xc3\xa9") << body;
  }
  EXPECT_EQ(quote(std::string(100, 'x'), 10), "\"xxxxxxxxxx\u2026\"");
}

}  // namespace
}  // namespace gt
