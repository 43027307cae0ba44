// Reference reader for a DEM creep-test result (study/results.hpp layout, docs/results.md):
// /time_series/{t_lab, sigma1, eps1, eps3} through the io/ HDF5 adapter. The lab time axis is
// used, so a DEM run and a lab record are compared on the same clock.
#include <algorithm>
#include <cmath>

#include "io/h5_archive.hpp"
#include "models/errors.hpp"
#include "models/report/reference.hpp"

namespace creepdem::models {

namespace {
// A dataset of `group` that must be present, else an InputError naming file and path.
template <class Map>
const typename Map::mapped_type& required(const Map& m, const std::string& file, const char* group,
                                          const char* name) {
  const auto it = m.find(name);
  if (it == m.end()) throw InputError(file + ": " + group + "/" + name + " is missing");
  return it->second;
}
}  // namespace

SegmentationResult DemResultReader::read_stages(const std::vector<double>& t_dem,
                                                const std::vector<double>& t_lab) const {
  // The run's own stage records (/stages, docs/results.md): loading ramps and creep holds at
  // their target stress, so a short final hold that ends in tertiary failure is not merged
  // into the ramp before it, as stress segmentation would do. Rows after the last stage end
  // (the post-failure margin) belong to the last stage.
  dem::Archive a;
  try {
    a = io::read_archive(file_, "/stages");
  } catch (const std::exception& e) {
    throw InputError(file_ + ": /stages cannot be read (" + e.what() + ")");
  }
  const auto& kind = required(a.ints, file_, "/stages", "kind");
  const auto& target = required(a.reals, file_, "/stages", "target_stress");
  const auto& t0 = required(a.reals, file_, "/stages", "t_dem_start");
  if (target.size() != kind.size() || t0.size() != kind.size())
    throw InputError(file_ + ": /stages datasets have different lengths");
  SegmentationResult seg;
  const std::size_t n = t_dem.size();
  for (std::size_t k = 0; k < kind.size(); ++k) {
    const auto begin = static_cast<std::size_t>(
        std::lower_bound(t_dem.begin(), t_dem.end(), t0[k]) - t_dem.begin());
    const std::size_t end =
        k + 1 < kind.size()
            ? static_cast<std::size_t>(std::lower_bound(t_dem.begin(), t_dem.end(), t0[k + 1]) -
                                       t_dem.begin())
            : n;
    if (end <= begin + 1) continue;  // a stage with fewer than two samples (e.g. 0 -> sigma_i = 0)
    Stage st;
    st.kind = kind[k] == 1 ? StageKind::creep_hold : StageKind::loading;
    st.begin = begin;
    st.end = end;
    st.t_begin = t_lab[begin];
    st.t_end = end < n ? t_lab[end] : t_lab.back();
    st.level = target[k];
    if (!seg.stages.empty() && seg.stages.back().end != begin) seg.stages.back().end = begin;
    seg.stages.push_back(st);
  }
  if (seg.stages.empty()) throw InputError(file_ + ": /stages has no stage with samples");
  return seg;
}

ReferenceRecord DemResultReader::read() const {
  dem::Archive a;
  try {
    a = io::read_archive(file_, "/time_series");
  } catch (const std::exception& e) {
    throw InputError(file_ + ": not a creepdem DEM result (" + e.what() + ")");
  }
  auto column = [&](const char* name) -> const std::vector<double>& {
    return required(a.reals, file_, "/time_series", name);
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
  const auto& td = column("t_dem");
  if (td.size() != t.size())
    throw InputError(file_ + ": /time_series/t_dem has " + std::to_string(td.size()) +
                     " rows but t_lab has " + std::to_string(t.size()) +
                     " (columns must have equal lengths)");
  // A confined run (test.confining_stress) records the walls' sigma3; older or uniaxial
  // records have no such column or zeros, and stay uniaxial (compare then uses sigma1).
  const auto s3_it = a.reals.find("sigma3");
  const bool confined =
      s3_it != a.reals.end() && s3_it->second.size() == t.size() &&
      std::any_of(s3_it->second.begin(), s3_it->second.end(), [](double v) { return v != 0.0; });
  std::vector<double> kept_dem;  // DEM time of every kept row, for the stage ranges below
  // Rows sampled at the same lab time (stage switches) keep the last one: time must increase.
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(s[k]) || !std::isfinite(e1[k])) continue;
    if (!rec.time.empty() && !(t[k] > rec.time.back())) {
      rec.axial_stress.back() = s[k];
      rec.axial_strain.back() = e1[k];
      rec.lateral_strain.back() = e3[k];
      if (confined) rec.confining_stress.back() = s3_it->second[k];
      kept_dem.back() = td[k];
      ++rec.dropped_duplicates;
      continue;
    }
    rec.time.push_back(t[k]);
    rec.axial_stress.push_back(s[k]);
    rec.axial_strain.push_back(e1[k]);
    rec.lateral_strain.push_back(
        e3[k]);  // both compression positive: lateral extension is negative
    if (confined) rec.confining_stress.push_back(s3_it->second[k]);
    rec.line.push_back(k + 1);
    kept_dem.push_back(td[k]);
  }
  if (rec.time.size() < 3) throw InputError(file_ + ": fewer than 3 usable rows in /time_series");
  r.known_stages = read_stages(kept_dem, rec.time);
  return r;
}

}  // namespace creepdem::models
