#pragma once
// Shared by the study tests: studies/quick.toml shrunk to a tiny specimen.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "study/run_record.hpp"
#include "study/study_file.hpp"

namespace creepdem::study::testing {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void replace(std::string& s, const std::string& a, const std::string& b) {
  const auto p = s.find(a);
  if (p == std::string::npos)
    throw std::runtime_error("test helper: '" + a + "' not in quick.toml");
  s.replace(p, a.size(), b);
}

// quick.toml at 10 x 20 mm (about 90 balls).
inline std::string tiny_text() {
  std::string t = read_text("studies/quick.toml");
  replace(t, "width_mm = 20.0", "width_mm = 10.0");
  replace(t, "height_mm = 40.0", "height_mm = 20.0");
  replace(t, "measurement_radius_mm = 6.0", "measurement_radius_mm = 3.0");
  return t;
}

inline Study tiny_study() { return parse_study(tiny_text(), "tiny.toml", "studies"); }

inline std::string temp_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("creepdem-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

// Creep strain of the first creep stage of a run (NaN if it has none).
inline double first_creep(const RunRecord& r) {
  for (const auto& st : r.stages)
    if (st.kind == StageKind::creep) return st.eps1_end - st.eps1_start;
  return NAN;
}

}  // namespace creepdem::study::testing
