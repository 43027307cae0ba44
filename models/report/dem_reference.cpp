// Reference reader for a DEM creep-test result (study/results.hpp layout, docs/results.md):
// /time_series/{t_lab, sigma1, eps1, eps3} through the io/ HDF5 adapter. The lab time axis is
// used, so a DEM run and a lab record are compared on the same clock.
#include <cmath>

#include "io/h5_archive.hpp"
#include "models/errors.hpp"
#include "models/report/reference.hpp"

namespace creepdem::models {

ReferenceRecord DemResultReader::read() const {
  dem::Archive a;
  try {
    a = io::read_archive(file_, "/time_series");
  } catch (const std::exception& e) {
    throw InputError(file_ + ": not a creepdem DEM result (" + e.what() + ")");
  }
  auto column = [&](const char* name) -> const std::vector<double>& {
    const auto it = a.reals.find(name);
    if (it == a.reals.end()) throw InputError(file_ + ": /time_series/" + name + " is missing");
    return it->second;
  };
  const auto& t = column("t_lab");
  const auto& s = column("sigma1");
  const auto& e1 = column("eps1");
  const auto& e3 = column("eps3");
  if (s.size() != t.size() || e1.size() != t.size() || e3.size() != t.size())
    throw InputError(file_ + ": /time_series columns have different lengths");
  ReferenceRecord r;
  r.kind = kind();
  r.source = file_;
  r.description = "DEM-RPT creep test " + file_;
  LabRecord& rec = r.record;
  rec.source = file_;
  // Rows sampled at the same lab time (stage switches) keep the last one: time must increase.
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(s[k]) || !std::isfinite(e1[k])) continue;
    if (!rec.time.empty() && !(t[k] > rec.time.back())) {
      rec.axial_stress.back() = s[k]; rec.axial_strain.back() = e1[k]; rec.lateral_strain.back() = e3[k];
      ++rec.dropped_duplicates;
      continue;
    }
    rec.time.push_back(t[k]);
    rec.axial_stress.push_back(s[k]);
    rec.axial_strain.push_back(e1[k]);
    rec.lateral_strain.push_back(e3[k]);  // both compression positive: lateral extension is negative
    rec.line.push_back(k + 1);
  }
  if (rec.time.size() < 3) throw InputError(file_ + ": fewer than 3 usable rows in /time_series");
  return r;
}

}  // namespace creepdem::models
