#pragma once
// Report of a discovery run: report.md (localisation, candidates, named effect, gap), CSV
// tables, summary.json, and gnuplot figures (io/gnuplot.hpp). Everything is written
// into a temporary sibling directory and renamed into place, so a failed run leaves an existing
// output directory untouched.
#include <string>
#include <utility>
#include <vector>

#include "discovery/discover.hpp"

namespace creepdem::discovery {

struct ReportInfo {
  std::string data;         // data file
  std::string mapping;      // mapping file, "" = header conventions
  std::string description;  // of the record
  std::string command;      // how the run was started
  std::string dialect;      // how the data file was read (models::LabRecord::dialect)
  std::vector<std::pair<std::string, std::string>> metadata;  // specimen block of the file
  std::string base_section;  // markdown section on the base before localising (DEM base fit)
};

// Machine-readable summary (schema in docs/discovery.md).
[[nodiscard]] std::string summary_json(const DiscoveryResult& r, const ReportInfo& info);

// Writes out_dir atomically; returns the files written (relative to out_dir). out_dir follows
// the output rules of io/output_dir.hpp (replaced only when it is absent, empty or a creepdem
// result, unless `force`; io::OutputError otherwise). Throws models::InputError for a missing
// parent directory, models::SolverError when gnuplot fails.
std::vector<std::string> write_report(const DiscoveryResult& r, const ReportInfo& info,
                                      const std::string& out_dir, bool plots, bool force = false);

}  // namespace creepdem::discovery
