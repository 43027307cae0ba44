#pragma once
// What the run driver and the CLIs need of study/results.* and study/report.*: the record as
// an archive (for checkpoints: record_to_archive/record_from_archive), all outputs of a run
// into one folder (results.h5, results.xdmf, report/), and the series as CSV.
#include <string>
#include <vector>

#include "dem/archive.hpp"
#include "study/run_record.hpp"

namespace creepdem::study {

[[nodiscard]] dem::Archive pack_record(const RunRecord& r);
[[nodiscard]] RunRecord unpack_record(const dem::Archive& a);
// Results and report into `dir` (which exists).
void write_outputs(const std::string& dir, const RunRecord& r);
// The series as CSV text: a header of kSeriesColumns ("name_unit", "name" when dimensionless)
// and one row per sample, each number in its shortest exact form (it reads back bit for bit).
[[nodiscard]] std::string series_csv(const std::vector<SeriesRow>& rows);

}  // namespace creepdem::study
