#include "study/record_io.hpp"

#include <cstring>

#include <fmt/core.h>

#include "study/report.hpp"
#include "study/results.hpp"

namespace creepdem::study {

std::string series_csv(const std::vector<SeriesRow>& rows) {
  std::string s;
  for (std::size_t c = 0; c < kSeriesColumns.size(); ++c) {
    s += c ? "," : "";
    s += kSeriesColumns[c][0];
    if (std::strcmp(kSeriesColumns[c][1], "1") != 0) s += std::string("_") + kSeriesColumns[c][1];
  }
  s += '\n';
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < kSeriesMembers.size(); ++c) {
      if (c) s += ',';
      s += fmt::format("{}", row.*kSeriesMembers[c]);
    }
    s += '\n';
  }
  return s;
}

dem::Archive pack_record(const RunRecord& r) { return record_to_archive(r); }
RunRecord unpack_record(const dem::Archive& a) { return record_from_archive(a); }

void write_outputs(const std::string& dir, const RunRecord& r) {
  write_results(dir + "/results.h5", r);
  write_xdmf(dir + "/results.xdmf", dir + "/results.h5", r);
  ReportOptions o;
  o.title = "Creep test: " + r.provenance.study_path;
  o.results_file = "../results.h5";
  o.xdmf_file = "../results.xdmf";
  write_report(dir + "/report", r, o);
}

}  // namespace creepdem::study
