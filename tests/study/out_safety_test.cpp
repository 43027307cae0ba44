// `creep run --out`: what may be replaced, path normalisation before any work, the lock, and
// an unfinished checkpoint that a rerun must not discard silently.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"

using namespace creepdem::study::testing;
namespace fs = std::filesystem;

namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

// The refusals come before genesis: nothing is created, nothing is touched.
TEST(CreepOut, AnExistingFileOrUnrelatedDirectoryIsNeverReplacedWithoutForce) {
  const std::string dir = temp_dir("out-refuse");
  const std::string study = write(dir + "/tiny.toml", tiny_text());
  const std::string cache = " --cache " + dir + "/cache --threads 1";
  write(dir + "/notes.txt", "precious\n");
  CliResult r = creep("run " + study + " --out " + dir + "/notes.txt" + cache, dir);
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "--out " + dir + "/notes.txt is an existing file")) << r.err;
  EXPECT_TRUE(has(r.err, "--force")) << r.err;
  EXPECT_EQ(read_text(dir + "/notes.txt"), "precious\n");
  fs::create_directories(dir + "/thesis");
  write(dir + "/thesis/chapter1.tex", "precious\n");
  for (const std::string& out : {dir + "/thesis", dir + "/thesis/", dir + "/thesis/."}) {
    r = creep("run " + study + " --out " + out + cache, dir);
    EXPECT_EQ(r.rc, 2) << out;
    EXPECT_TRUE(has(r.err, "does not hold a creepdem result")) << r.err;
  }
  // "." is the working directory itself, which is not a result either.
  r = creep("run " + study + " --out ." + cache, dir, dir + "/thesis");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "--out " + dir + "/thesis is a directory that does not hold")) << r.err;
  EXPECT_EQ(read_text(dir + "/thesis/chapter1.tex"), "precious\n");
  EXPECT_FALSE(fs::exists(dir + "/cache"));
  EXPECT_FALSE(fs::exists(dir + "/thesis.partial"));
  EXPECT_FALSE(fs::exists(dir + "/thesis/.partial"));
  EXPECT_FALSE(fs::exists(dir + "/thesis.lock"));
  fs::remove_all(dir);
}

// --resume without a checkpoint is refused by the library before anything is created (the
// CLI has no check of its own).
TEST(CreepOut, ResumeWithoutACheckpointIsRefusedBeforeAnyWork) {
  const std::string dir = temp_dir("out-resume-none");
  const std::string study = write(dir + "/tiny.toml", tiny_text());
  const CliResult r = creep(
      "run " + study + " --resume --out " + dir + "/out --cache " + dir + "/cache --threads 1",
      dir);
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "--resume: no checkpoint at " + dir + "/out.partial/checkpoint.h5"))
      << r.err;
  for (const char* p : {"/out", "/out.partial", "/out.lock", "/cache"})
    EXPECT_FALSE(fs::exists(dir + p)) << p;
  fs::remove_all(dir);
}

TEST(CreepOut, ASecondRunOnALockedOutputIsRefused) {
  const std::string dir = temp_dir("out-lock");
  const std::string study = write(dir + "/tiny.toml", tiny_text());
  // Another run holds the lock (as OutputLock takes it: flock on <out>.lock).
  const int fd = ::open((dir + "/out.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  ASSERT_EQ(::write(fd, "4242\n", 5), 5);
  const CliResult r =
      creep("run " + study + " --out " + dir + "/out/ --cache " + dir + "/cache --threads 1", dir);
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "--out " + dir + "/out is in use by another run (pid 4242)")) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/cache"));
  EXPECT_FALSE(fs::exists(dir + "/out.partial"));
  ::close(fd);
  fs::remove_all(dir);
}

// "--out DIR/" once ran the whole test and then failed to rename; now the result lands in DIR,
// marked, with its checkpoint and no leftovers, and a rerun may replace it. An unfinished
// checkpoint in DIR.partial is kept unless --resume or --force says what to do with it.
TEST(CreepOut, TrailingSlashRunsToTheEndAndAnUnfinishedCheckpointNeedsResumeOrForce) {
  const std::string dir = temp_dir("out-slash");
  const std::string study = write(dir + "/tiny.toml", tiny_text());
  const std::string cache = " --cache " + dir + "/cache --threads 1";
  CliResult r = creep("run " + study + " --out " + dir + "/out/" + cache, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out, dir + "/out\n");
  EXPECT_TRUE(fs::exists(dir + "/out/results.h5"));
  EXPECT_TRUE(fs::exists(dir + "/out/checkpoint.h5"));
  EXPECT_TRUE(fs::exists(dir + "/out/.creepdem-result"));
  EXPECT_FALSE(fs::exists(dir + "/out.partial"));
  EXPECT_FALSE(fs::exists(dir + "/out/.partial"));
  EXPECT_FALSE(fs::exists(dir + "/out.lock"));
  // An interrupted run left a checkpoint (here: the finished one, put back).
  fs::create_directories(dir + "/out.partial");
  fs::copy_file(dir + "/out/checkpoint.h5", dir + "/out.partial/checkpoint.h5");
  write(dir + "/out.partial/.creepdem-result", "x\n");
  r = creep("run " + study + " --out " + dir + "/out" + cache, dir);
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "use --resume to continue it or --force")) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/out.partial/checkpoint.h5"));
  // --resume with a trailing slash finds it and publishes into the same DIR.
  r = creep("run " + study + " --resume --out " + dir + "/out/" + cache, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(has(r.err, "resumed from " + dir + "/out.partial/checkpoint.h5")) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/out/results.h5"));
  EXPECT_FALSE(fs::exists(dir + "/out.partial"));
  fs::remove_all(dir);
}
