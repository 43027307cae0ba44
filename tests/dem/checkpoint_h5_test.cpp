// Restart through an HDF5 file (io adapter): 2N cycles equal N, write, read, N more, bitwise.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/h5_archive.hpp"
#include "test_util.hpp"

using namespace creepdem;
using namespace creepdem::dem;

TEST(CheckpointH5, RestartFromFileContinuesBitIdentically) {
  EngineSettings s;
  s.local_damping = 0.2;
  auto make = [&] { return test::make_sim(test::explicit_lm(1e7, 5e6), 0.5, s, 0.2); };
  auto a = make();
  test::add_random_box(a, 200, 0.03, 0.04, 0.6e-3, 0.9e-3, 21, 0.3);
  FlatJointParams fp;
  fp.effective_modulus = 1e9;
  fp.stiffness_ratio = 2;
  fp.tensile_strength = 1e5;
  fp.cohesion = 1e5;
  fp.friction_angle = 0.5;
  a.step(2000);
  Rng rng(5);
  a.install_flat_joints(fp, 1e-5, 1e-4, rng);  // bond whatever touches now
  a.step(2000);
  const auto dir = std::filesystem::temp_directory_path() / "creepdem_ckpt_test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "ckpt.h5").string();
  io::write_archive(file, a.checkpoint());
  a.step(3000);

  auto b = make();
  b.restore(io::read_archive(file));
  b.step(3000);
  EXPECT_TRUE(test::bitwise_equal(a.particles().x, b.particles().x));
  EXPECT_TRUE(test::bitwise_equal(a.particles().vy, b.particles().vy));
  EXPECT_TRUE(test::bitwise_equal(a.particles().torque, b.particles().torque));
  EXPECT_EQ(a.cracks().size(), b.cracks().size());
  EXPECT_GT(a.fj_count(), 0u);
  std::filesystem::remove_all(dir);
}
