// Verified checkpoints: out-of-range indices and inconsistent counters are refused by name
// before the run uses them, and mutated checkpoint files (random byte flips, overwritten runs
// of bytes, truncations; deterministic seed) are either refused with an error or read back
// bit-identical to the original state, never accepted with a changed state, never a crash or
// a hang (each read runs in a child process under an alarm).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dem/conventions.hpp"
#include "helpers.hpp"
#include "io/h5_archive.hpp"
#include "study/record_io.hpp"
#include "study/run_driver.hpp"
#include "study/ucmct.hpp"

using namespace creepdem;
using namespace creepdem::study::testing;
namespace fs = std::filesystem;

namespace {

struct Fixture {
  study::Study study = tiny_study();
  std::string dir = temp_dir("ckpt-integrity");
  std::string file = dir + "/checkpoint.h5";
  dem::Archive sim, runner, record;
};

// The tiny study stopped at the end of stage 2's ramp, its checkpoint written.
Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    const study::Sample sample = study::make_sample(x.study, {x.dir + "/cache", {}});
    study::UcmctRun run(x.study, sample);
    while (run.progress().stage < 2) (void)run.advance(1e9);
    study::write_run_checkpoint(x.file, run);
    x.sim = run.sim_archive();
    x.runner = run.runner_archive();
    x.record = study::pack_record(run.record());
    return x;
  }();
  return f;
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool same_bits(const dem::Archive& a, const dem::Archive& b) {
  if (a.texts != b.texts || a.units != b.units || a.ints != b.ints ||
      a.reals.size() != b.reals.size())
    return false;
  for (const auto& [k, v] : a.reals) {
    const auto it = b.reals.find(k);
    if (it == b.reals.end() || it->second.size() != v.size() ||
        (!v.empty() && std::memcmp(v.data(), it->second.data(), v.size() * sizeof(double)) != 0))
      return false;
  }
  return true;
}

// Expects the resume to be refused with an InputError whose message contains `part`.
void expect_refused(const dem::Archive& sim, const dem::Archive& runner, const dem::Archive& record,
                    const std::string& part) {
  const Fixture& f = fixture();
  const std::string file = f.dir + "/edited.h5";
  io::write_archives(file, {{"/sim", &sim}, {"/runner", &runner}, {"/record", &record}});
  try {
    (void)study::read_run_checkpoint(f.study, file);
    ADD_FAILURE() << "accepted; expected a refusal mentioning '" << part << "'";
  } catch (const dem::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(part), std::string::npos) << m;
    EXPECT_NE(m.find(file), std::string::npos) << m;
  }
}

enum Outcome { identical = 0, refused = 2, changed = 3 };

// Reads a (mutated) checkpoint in a child process: refused, identical state, or changed state;
// a signal or the alarm (a hang) is reported as such.
int read_in_child(const std::string& file) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::alarm(20);
    int code = refused;
    try {
      const Fixture& f = fixture();
      const auto run = study::read_run_checkpoint(f.study, file);
      const bool same = same_bits(run->sim_archive(), f.sim) &&
                        same_bits(run->runner_archive(), f.runner) &&
                        same_bits(study::pack_record(run->record()), f.record);
      code = same ? identical : changed;
    } catch (const std::exception&) {
      code = refused;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return 100 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

}  // namespace

TEST(CheckpointIntegrity, OutOfRangeIndicesAreRefusedByName) {
  const Fixture& f = fixture();
  const auto n = static_cast<std::int64_t>(f.sim.real("particles/x").size());
  {
    dem::Archive r = f.runner;
    r.ints["ints"][2] = n + 7;  // left gage ball
    expect_refused(f.sim, r, f.record,
                   "left gage ball = " + std::to_string(n + 7) + " is outside the " +
                       std::to_string(n) + " particles");
  }
  {
    dem::Archive r = f.runner;
    r.ints["ints"][0] = 9;  // phase
    expect_refused(f.sim, r, f.record, "phase = 9 is outside [0, 3]");
  }
  {
    dem::Archive r = f.runner;
    r.ints["ints"][1] = 40;  // stage beyond the schedule
    expect_refused(f.sim, r, f.record, "stage = 40 is outside [0, 4]");
  }
  {
    // A stage counter still inside the schedule but one ahead of the record: it would skip a
    // stage and mark every stage completed.
    dem::Archive r = f.runner;
    r.ints["ints"][1] += 1;
    expect_refused(f.sim, r, f.record, "differs from the runner's stage");
  }
  {
    dem::Archive s = f.sim;
    s.ints["pairs/i"][0] = n;
    expect_refused(
        s, f.runner, f.record,
        "pairs/i[0] = " + std::to_string(n) + " outside the " + std::to_string(n) + " particles");
  }
  {
    dem::Archive s = f.sim;
    s.ints["flat_joints/j"].back() = -1;
    expect_refused(s, f.runner, f.record, "flat_joints/j[");
  }
  {
    dem::Archive s = f.sim;
    ASSERT_FALSE(s.ints["wall_contacts/wall"].empty());
    s.ints["wall_contacts/wall"][0] = 17;
    expect_refused(s, f.runner, f.record, "wall_contacts/wall[0] = 17 outside the");
  }
  {
    dem::Archive s = f.sim;
    s.ints["circles/members"][0] = 1 << 30;
    expect_refused(s, f.runner, f.record, "circles/members[0]");
  }
  {
    dem::Archive s = f.sim;
    s.reals["particles/x"][3] = NAN;
    expect_refused(s, f.runner, f.record, "particles/x[3] = nan is not finite");
  }
  {
    dem::Archive s = f.sim;
    s.ints["clock/stage"][0] = -2;
    expect_refused(s, f.runner, f.record, "clock/stage[0] = -2");
  }
}

// The whole-file checksum (io/h5_archive.cpp) refuses the file before HDF5 parses it; the
// per-dataset checksums are the second layer, for files written without the header.
TEST(CheckpointIntegrity, AChecksumMismatchIsRefusedNamingTheFile) {
  const Fixture& f = fixture();
  // Flip one bit inside the stored coordinates: find x's first value in the file.
  std::string b = bytes_of(f.file);
  const auto& x = f.sim.real("particles/x");
  const std::string needle(reinterpret_cast<const char*>(x.data()), 2 * sizeof(double));
  const auto at = b.find(needle);
  ASSERT_NE(at, std::string::npos);
  b[at + 3] = static_cast<char>(b[at + 3] ^ 0x10);
  const std::string bad = f.dir + "/flipped.h5";
  std::ofstream(bad, std::ios::binary) << b;
  try {
    (void)study::read_run_checkpoint(f.study, bad);
    ADD_FAILURE() << "a flipped coordinate was accepted";
  } catch (const io::H5Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(bad), std::string::npos) << m;
    EXPECT_NE(m.find("whole-file checksum"), std::string::npos) << m;
  }
}

TEST(CheckpointIntegrity, MutatedCheckpointsAreRefusedOrReadBackIdentical) {
  const Fixture& f = fixture();
  const std::string original = bytes_of(f.file);
  ASSERT_EQ(read_in_child(f.file), identical);
  std::mt19937_64 rng(20261218);
  int counts[4] = {0, 0, 0, 0};                           // identical, -, refused, changed
  int flips = 0, flips_refused = 0, flips_identical = 0;  // the single-byte flips among them
  constexpr int kMutations = 300;
  for (int m = 0; m < kMutations; ++m) {
    std::string b = original;
    const std::size_t at = rng() % b.size();
    switch (m % 4) {
      case 0:
      case 1:  // one byte changed (the experiment)
        b[at] = static_cast<char>(b[at] ^ static_cast<char>(1 + rng() % 255));
        break;
      case 2:  // a run of up to 16 random bytes
        for (std::size_t k = at; k < std::min(b.size(), at + 1 + rng() % 16); ++k)
          b[k] = static_cast<char>(rng());
        break;
      case 3:  // truncated
        b.resize(at);
        break;
    }
    const std::string file = f.dir + "/mutated.h5";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << b;
    const int r = read_in_child(file);
    ASSERT_TRUE(r == identical || r == refused || r == changed)
        << "mutation " << m << " at byte " << at << ": "
        << (r >= 100 ? "signal " + std::to_string(r - 100) : "exit " + std::to_string(r));
    ++counts[r];
    if (m % 4 < 2) {
      ++flips;
      flips_refused += r == refused;
      flips_identical += r == identical;
    }
  }
  std::printf(
      "{\"mutations\": %d, \"refused\": %d, \"accepted_identical\": %d, \"accepted_changed\": %d, "
      "\"byte_flips\": %d, \"byte_flips_refused\": %d, \"byte_flips_accepted_identical\": %d}\n",
      kMutations, counts[refused], counts[identical], counts[changed], flips, flips_refused,
      flips_identical);
  EXPECT_EQ(counts[changed], 0);
  EXPECT_GT(counts[refused], kMutations / 2);
}

// A state the checks accept but the engine cannot integrate (one ball far too fast: finite, so
// no check refuses it) must stop the run with the divergence error, not run on with NaN
// comparisons to the strain limit or forever (study/ucmct.cpp, UcmctRun::control).
TEST(CheckpointIntegrity, ADivergedEngineStopsTheRunNamingTimeAndStage) {
  const Fixture& f = fixture();
  dem::Archive s = f.sim;
  auto& vx = s.reals["particles/vx"];
  ASSERT_FALSE(vx.empty());
  vx[vx.size() / 2] = 1e200;  // m/s: the next position update overflows to inf
  const std::string file = f.dir + "/diverging.h5";
  io::write_archives(file, {{"/sim", &s}, {"/runner", &f.runner}, {"/record", &f.record}});
  std::unique_ptr<study::UcmctRun> run;
  try {
    run = study::read_run_checkpoint(f.study, file);
  } catch (const std::exception& e) {
    GTEST_SKIP() << "the checkpoint checks refuse the state already: " << e.what();
  }
  try {
    for (int i = 0; i < 1000; ++i)
      if (run->advance(1e9) == study::AdvanceResult::done) break;
    FAIL() << "the run did not stop";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the simulation diverged at t_DEM = "), std::string::npos) << m;
    EXPECT_NE(m.find("in stage 2"), std::string::npos) << m;
  }
}
