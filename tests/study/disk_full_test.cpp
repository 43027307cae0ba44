// `creep run` on a full disk: small tmpfs mounts (root only; skipped otherwise) from too small
// for one checkpoint to just too small for the final results. Whatever the size, the run either
// finishes or fails with a message and a non-zero exit, never crashes, and no truncated file
// appears at a final path: every .h5 under the mount that is not a temporary reads back whole,
// and a previous result in --out survives a failed run.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "helpers.hpp"
#include "io/h5_archive.hpp"

using namespace creepdem::study::testing;
namespace fs = std::filesystem;

namespace {

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + (WIFSIGNALED(rc) ? WTERMSIG(rc) : 0);
}

}  // namespace

TEST(CreepDiskFull, EveryFinalFileIsCompleteAndAFailedRunKeepsThePreviousResult) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const std::string dir = temp_dir("disk-full");
  const std::string study = dir + "/tiny.toml";
  std::ofstream(study) << tiny_text();
  const std::string mnt = dir + "/mnt";
  fs::create_directories(mnt);
  int finished = 0, failed = 0;
  // 160 kB: no checkpoint fits; 420 kB: checkpoints fit, the results do not; 1600 kB: all fits.
  for (const int kb : {160, 420, 700, 1600}) {
    const std::string opts = "size=" + std::to_string(kb) + "k";
    if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, opts.c_str()) != 0)
      GTEST_SKIP() << "cannot mount tmpfs";
    fs::create_directories(mnt + "/out");
    std::ofstream(mnt + "/out/.creepdem-result") << "previous\n";
    std::ofstream(mnt + "/out/previous.txt") << "previous result\n";
    const int rc =
        run(std::string(CREEP_EXE) + " run " + study + " --out " + mnt + "/out --cache " + dir +
            "/cache --threads 1 > " + dir + "/stdout 2> " + dir + "/stderr");
    const std::string err = read_text(dir + "/stderr");
    EXPECT_TRUE(rc == 0 || rc == 1) << kb << " kB: exit " << rc << "\n" << err;
    if (rc == 0) {
      ++finished;
      EXPECT_FALSE(fs::exists(mnt + "/out/previous.txt"));
      EXPECT_NO_THROW((void)creepdem::io::read_archive(mnt + "/out/results.h5")) << kb;
      EXPECT_NO_THROW((void)creepdem::io::read_archive(mnt + "/out/checkpoint.h5")) << kb;
    } else {
      ++failed;
      EXPECT_NE(err.find("No space left on device"), std::string::npos) << kb << " kB:\n" << err;
      EXPECT_EQ(read_text(mnt + "/out/previous.txt"), "previous result\n") << kb;
    }
    for (const auto& e : fs::recursive_directory_iterator(mnt)) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.find(".tmp-"), std::string::npos) << kb << " kB: temporary left: " << e.path();
      if (e.path().extension() == ".h5") {
        EXPECT_NO_THROW((void)creepdem::io::read_archive(e.path().string()))
            << kb << " kB: " << e.path();
      }
    }
    ASSERT_EQ(::umount(mnt.c_str()), 0);
  }
  EXPECT_GE(failed, 2);  // the small mounts do fail
  EXPECT_GE(finished, 1);
  fs::remove_all(dir);
}
