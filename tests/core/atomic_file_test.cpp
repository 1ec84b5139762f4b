// AtomicFile: a temporary of a unique name made exclusively (NAME.PID.RANDOM.tmp), synced
// and renamed into place, the directory synced; every failure is a FormatError naming the
// file; no temporary is ever left behind.
#include "core/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "core/format_error.h"
#include "tests/support/temp_dir.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;

// The test's directory (tests/support/temp_dir.h) and how many entries it holds.
struct Dir : test::TempDir {
  Dir() : TempDir("atomic") {}
  std::size_t files() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(path)) ++n;
    return n;
  }
};

std::string text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, TwoWritersOfOneFileGetTemporariesOfTheirOwn) {
  Dir d;
  const fs::path out = d.path / "part.cli";
  AtomicFile a(out), b(out);
  EXPECT_NE(a.temporary(), b.temporary());
  const std::regex name("part\\.cli\\." + std::to_string(::getpid()) + "\\.[0-9a-f]{16}\\.tmp");
  EXPECT_TRUE(std::regex_match(a.temporary().filename().string(), name)) << a.temporary();
  EXPECT_TRUE(fs::exists(a.temporary()));
  EXPECT_TRUE(fs::exists(b.temporary()));
  a.stream() << "first";
  b.stream() << "second";
  b.commit();
  a.commit();
  EXPECT_EQ(text(out), "first");
  EXPECT_EQ(d.files(), 1u);  // no temporary left
}

TEST(AtomicFile, AbandonedWritesLeaveTheOldFileAndNoTemporary) {
  Dir d;
  const fs::path out = d.path / "plot.svg";
  std::ofstream(out) << "old";
  {
    AtomicFile f(out);
    f.stream() << "half";
  }
  EXPECT_EQ(text(out), "old");
  EXPECT_EQ(d.files(), 1u);
}

TEST(AtomicFile, AFailedRenameIsAnErrorNamingTheFile) {
  Dir d;
  const fs::path out = d.path / "taken";
  fs::create_directories(out / "inside");  // a non-empty directory where the file goes
  AtomicFile f(out);
  f.stream() << "x";
  try {
    f.commit();
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), out);
    EXPECT_NE(std::string(e.what()).find("cannot rename"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST(AtomicFile, AnUnwritableDirectoryIsAnErrorAtOnce) {
  Dir d;
  EXPECT_THROW(AtomicFile(d.path / "missing" / "x.cli"), FormatError);
}

}  // namespace
}  // namespace cloudrp
