// The gnuplot adapter (io/gnuplot.hpp) and the atomic file writer (io/atomic_file.hpp).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/atomic_file.hpp"
#include "io/gnuplot.hpp"
#include "io_test_support.hpp"

namespace creepdem::io {
namespace {

using testing::file_bytes;
using testing::ScratchDir;

bool is_png(const std::string& path) {
  const std::string b = file_bytes(path);
  return b.size() > 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

// --- gnuplot adapter -----------------------------------------------------------------------

TEST(IoGnuplot, BadScriptNamesScriptAndGnuplotMessage) {
  ScratchDir dir;
  const std::string good = std::string(kGnuplotTmpDefault) +
                           "\nset terminal png size 200,100\nset output 'a.png'.tmp\nplot x\n";
  run_gnuplot({dir.path().string(), "good.gp", good, {"a.png"}});
  ASSERT_TRUE(is_png(dir.file("a.png")));
  const std::string before = file_bytes(dir.file("a.png"));

  const std::string bad = std::string(kGnuplotTmpDefault) +
                          "\nset terminal png size 200,100\nset output 'a.png'.tmp\n"
                          "plot sin(x) with lnes\n";
  try {
    run_gnuplot({dir.path().string(), "bad.gp", bad, {"a.png"}});
    FAIL() << "no error";
  } catch (const GnuplotError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.script(), dir.file("bad.gp"));
    EXPECT_NE(m.find(dir.file("bad.gp")), std::string::npos) << m;
    EXPECT_NE(m.find("exit status 1"), std::string::npos) << m;
    EXPECT_NE(e.gnuplot_message().find("unrecognized plot type"), std::string::npos)
        << e.gnuplot_message();
    EXPECT_NE(m.find("unrecognized plot type"), std::string::npos) << m;
  }
  EXPECT_EQ(file_bytes(dir.file("a.png")), before) << "old figure must survive";
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(IoGnuplot, MissingOutputAndMissingExecutable) {
  ScratchDir dir;
  try {
    run_gnuplot({dir.path().string(), "quiet.gp", "print 1\n", {"never.png"}});
    FAIL() << "no error";
  } catch (const GnuplotError& e) {
    EXPECT_NE(std::string(e.what()).find("did not produce 'never.png'"), std::string::npos)
        << e.what();
  }
  try {
    run_gnuplot({dir.path().string(), "x.gp", "print 1\n", {}}, "/nonexistent/gnuplot");
    FAIL() << "no error";
  } catch (const GnuplotError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot start '/nonexistent/gnuplot'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)png_terminal("/nonexistent/gnuplot"), GnuplotError);
  const std::string t = png_terminal();
  EXPECT_TRUE(t == "pngcairo" || t == "png") << t;
}

TEST(IoGnuplot, QuoteDoublesSingleQuotes) { EXPECT_EQ(gnuplot_quote("it's"), "'it''s'"); }

// --- atomic file writer ----------------------------------------------------------------

TEST(IoAtomicFile, WritesAndReplacesWholeFiles) {
  ScratchDir dir;
  const std::string f = dir.file("a.txt");
  write_file_atomic(f, "first");
  EXPECT_EQ(file_bytes(f), "first");
  write_file_atomic(f, std::string(100000, 'x'));
  EXPECT_EQ(file_bytes(f), std::string(100000, 'x'));
  write_file_atomic(f, "");
  EXPECT_EQ(file_bytes(f), "");
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(IoAtomicFile, FailureLeavesTargetAndNoTemporary) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  ScratchDir dir;
  const std::string f = dir.file("keep.txt");
  write_file_atomic(f, "old");
  ::chmod(dir.path().c_str(), 0500);  // no new entries: the temporary cannot be created
  try {
    write_file_atomic(f, "new");
    FAIL() << "no error";
  } catch (const FileWriteError& e) {
    EXPECT_EQ(e.path(), f);
    EXPECT_NE(e.operation().find("create temporary"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
  ::chmod(dir.path().c_str(), 0700);
  EXPECT_EQ(file_bytes(f), "old");
}

// A directory in the way of the rename: the temporary is written, the rename fails and the
// temporary is removed (runs as root too).
TEST(IoAtomicFile, FailedRenameLeavesNoTemporary) {
  ScratchDir dir;
  const std::string d = dir.file("sub");
  std::filesystem::create_directories(std::filesystem::path(d) / "x");
  EXPECT_THROW(write_file_atomic(d, "text"), FileWriteError);
  EXPECT_TRUE(std::filesystem::is_directory(std::filesystem::path(d) / "x"));
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(IoAtomicFile, MissingDirectoryIsAnError) {
  ScratchDir dir;
  EXPECT_THROW(write_file_atomic(dir.file("no/such/dir/f.txt"), "x"), FileWriteError);
}

}  // namespace
}  // namespace creepdem::io
