#include "models/report/reference.hpp"

#include "models/errors.hpp"

namespace creepdem::models {

ReferenceRecord LabCsvReader::read() const {
  LabMapping m = mapping_.empty() ? mapping_from_header(csv_) : read_lab_mapping(mapping_);
  const std::string csv = csv_.empty() ? m.csv_file : csv_;
  if (csv.empty())
    throw InputError(mapping_ + ": no CSV given (set [source] csv or pass the data file)");
  ReferenceRecord r;
  r.kind = kind();
  r.description = m.description.empty() ? csv : m.description;
  r.source = csv;
  r.mapping = mapping_;
  r.record = read_lab_csv(csv, m);
  r.segmentation = m.segmentation;
  return r;
}

std::vector<std::string> reference_kinds() { return {"lab", "dem"}; }

std::unique_ptr<ReferenceReader> make_reference_reader(const std::string& kind,
                                                       const std::string& data,
                                                       const std::string& mapping) {
  if (kind == "lab") return std::make_unique<LabCsvReader>(data, mapping);
  if (kind == "dem") {
    if (data.empty()) throw InputError("reference kind 'dem' needs --data RESULTS.h5");
    return std::make_unique<DemResultReader>(data);
  }
  throw InputError("no reader for reference kind '" + kind + "' (available: lab, dem)");
}

}  // namespace creepdem::models
