// The DEM-result reference reader: a results.h5 in the study/results layout becomes a lab-like
// record on the lab time axis; malformed files are refused with the file named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/h5_archive.hpp"
#include "models/errors.hpp"
#include "models/report/reference.hpp"

using namespace creepdem;

TEST(DemReference, ReadsTheTimeSeriesOnTheLabClock) {
  const auto dir = std::filesystem::temp_directory_path() / "creepdem_dem_reference_test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "results.h5").string();
  dem::Archive a;
  std::vector<double> t, s, e1, e3;
  for (int k = 0; k < 50; ++k) {
    const double tl = 100.0 * k;  // repeated time at k = 10 (a stage switch) must be merged
    t.push_back(k == 11 ? 100.0 * 10 : tl);
    s.push_back(3.3e6);
    e1.push_back(1e-4 + 1e-6 * std::log1p(tl));
    e3.push_back(-0.25 * e1.back());
  }
  a.reals["time_series/t_lab"] = t;
  a.reals["time_series/sigma1"] = s;
  a.reals["time_series/eps1"] = e1;
  a.reals["time_series/eps3"] = e3;
  std::vector<double> td;
  for (double x : t) td.push_back(x / 1e6);  // t_DEM = t_lab / S, S = 1e6
  a.reals["time_series/t_dem"] = td;
  // Two stages: loading from t_DEM 0, the creep hold from row 10 on (t_lab 1000 s).
  a.ints["stages/kind"] = {0, 1};
  a.reals["stages/target_stress"] = {3.3e6, 3.3e6};
  a.reals["stages/t_dem_start"] = {0.0, 1e-3};
  io::write_archive(file, a);
  const auto r = models::make_reference_reader("dem", file, "")->read();
  EXPECT_EQ(r.kind, "dem");
  ASSERT_EQ(r.record.size(), 49u);
  EXPECT_EQ(r.record.dropped_duplicates, 1u);
  EXPECT_DOUBLE_EQ(r.record.axial_stress[3], 3.3e6);
  EXPECT_DOUBLE_EQ(r.record.axial_strain[5], e1[5]);
  EXPECT_DOUBLE_EQ(r.record.lateral_strain[5], e3[5]);  // one convention: extension negative
  for (std::size_t k = 1; k < r.record.size(); ++k)
    EXPECT_GT(r.record.time[k], r.record.time[k - 1]);
  // The run's own stages replace stress segmentation: rows [0, 10) loading, [10, 49) the hold.
  ASSERT_TRUE(r.known_stages.has_value());
  ASSERT_EQ(r.known_stages->stages.size(), 2u);
  EXPECT_EQ(r.known_stages->stages[0].kind, models::StageKind::loading);
  EXPECT_EQ(r.known_stages->stages[0].end, 10u);
  EXPECT_EQ(r.known_stages->stages[1].kind, models::StageKind::creep_hold);
  EXPECT_EQ(r.known_stages->stages[1].begin, 10u);
  EXPECT_EQ(r.known_stages->stages[1].end, 49u);
  EXPECT_DOUBLE_EQ(r.known_stages->stages[1].level, 3.3e6);
  EXPECT_DOUBLE_EQ(r.known_stages->stages[1].t_begin, 1000.0);

  dem::Archive bad;
  bad.reals["time_series/t_lab"] = t;
  io::write_archive(file, bad);
  try {
    (void)models::make_reference_reader("dem", file, "")->read();
    FAIL() << "a result without sigma1 was accepted";
  } catch (const models::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/time_series/sigma1 is missing"), std::string::npos);
  }
  EXPECT_THROW((void)models::make_reference_reader("dem", "", ""), models::InputError);
  std::filesystem::remove_all(dir);
}

// Any /time_series or /stages column shorter or longer than the others is refused with the file
// named (a short t_dem was once read past its end).
TEST(DemReference, ColumnsOfUnequalLengthAreRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "creepdem_dem_reference_lengths";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "results.h5").string();
  const std::size_t n = 40;
  std::vector<double> t(n), s(n, 3.3e6), e(n), td(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = 100.0 * static_cast<double>(k);
    e[k] = 1e-4 + 1e-7 * static_cast<double>(k);
    td[k] = t[k] / 1e6;
  }
  const std::vector<std::string> series{"t_lab", "sigma1", "eps1", "eps3", "t_dem"};
  int refused = 0, cases = 0;
  for (const auto& victim : series) {
    for (const std::size_t len : {std::size_t{1}, n / 2, n - 1, n + 7}) {
      dem::Archive a;
      for (const auto& c : series) {
        const std::vector<double>& src = c == "t_lab"    ? t
                                         : c == "sigma1" ? s
                                         : c == "t_dem"  ? td
                                                         : e;
        std::vector<double> v = src;
        if (c == victim) v.resize(len, src.back() + 1.0);
        a.reals["time_series/" + c] = v;
      }
      a.ints["stages/kind"] = {0, 1};
      a.reals["stages/target_stress"] = {3.3e6, 3.3e6};
      a.reals["stages/t_dem_start"] = {0.0, 1e-3};
      io::write_archive(file, a);
      ++cases;
      try {
        (void)models::make_reference_reader("dem", file, "")->read();
      } catch (const models::InputError& x) {
        EXPECT_NE(std::string(x.what()).find(file), std::string::npos) << x.what();
        ++refused;
      }
    }
  }
  EXPECT_EQ(refused, cases);
  for (const char* victim : {"kind", "target_stress", "t_dem_start"}) {
    dem::Archive a;
    for (const auto& c : series)
      a.reals["time_series/" + c] = c == "t_lab" ? t : c == "sigma1" ? s : c == "t_dem" ? td : e;
    a.ints["stages/kind"] = {0, 1};
    a.reals["stages/target_stress"] = {3.3e6, 3.3e6};
    a.reals["stages/t_dem_start"] = {0.0, 1e-3};
    if (std::string(victim) == "kind")
      a.ints["stages/kind"] = {0};
    else
      a.reals["stages/" + std::string(victim)] = {0.0};
    io::write_archive(file, a);
    EXPECT_THROW((void)models::make_reference_reader("dem", file, "")->read(), models::InputError)
        << victim;
  }
  std::filesystem::remove_all(dir);
}
