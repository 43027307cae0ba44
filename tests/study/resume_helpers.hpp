#pragma once
// Shared by the study tests that resume a UCMCT from its checkpoint: the checkpoint through an
// HDF5 file, and the bit-for-bit comparison of two finished runs.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "io/h5_archive.hpp"
#include "study/ucmct.hpp"

namespace creepdem::study::testing {

// `b` continued from its checkpoint written to `file` and read back, run to the end.
inline std::unique_ptr<UcmctRun> resume_through_file(const Study& s, const UcmctRun& b,
                                                     const std::string& file) {
  {
    const auto sim = b.sim_archive(), runner = b.runner_archive();
    io::write_archives(file, {{"/sim", &sim}, {"/runner", &runner}});
  }
  auto c = std::make_unique<UcmctRun>(s, io::read_archive(file, "/sim"),
                                      io::read_archive(file, "/runner"), b.record());
  while (!c->done()) (void)c->advance(1e9);
  return c;
}

// Engine state and every series row (times, lab time, strain, stress) equal to the bit.
inline void expect_same_finished_run(UcmctRun& a, UcmctRun& c) {
  const auto fa = a.sim_archive(), fc = c.sim_archive();
  EXPECT_TRUE(fa.reals == fc.reals);
  EXPECT_TRUE(fa.ints == fc.ints);
  const RunRecord ra = a.finish(), rc = c.finish();
  ASSERT_EQ(ra.series.size(), rc.series.size());
  for (std::size_t k = 0; k < ra.series.size(); ++k) {
    EXPECT_EQ(ra.series[k].t_dem, rc.series[k].t_dem) << "row " << k;
    EXPECT_EQ(ra.series[k].t_lab, rc.series[k].t_lab) << "row " << k;
    EXPECT_EQ(ra.series[k].eps1, rc.series[k].eps1) << "row " << k;
    EXPECT_EQ(ra.series[k].sigma1, rc.series[k].sigma1) << "row " << k;
  }
}

}  // namespace creepdem::study::testing
