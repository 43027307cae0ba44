#pragma once
// Reference records for `compare`: anything that yields an axial stress/strain time series.
// Extension point: a DEM result reader (HDF5, io/) implements ReferenceReader, returning the
// sample's axial stress and strain histories as a LabRecord, and registers its kind in
// make_reference_reader(). Only the lab-CSV reader exists today.
#include <memory>
#include <string>
#include <vector>

#include "models/lab/lab_record.hpp"

namespace creepdem::models {

struct ReferenceRecord {
  std::string kind;         // "lab"
  std::string description;  // human-readable, from the mapping or the reader
  std::string source;       // data file
  std::string mapping;      // mapping file ("" when header conventions were used)
  LabRecord record;
  SegmentationSettings segmentation;
};

class ReferenceReader {
 public:
  virtual ~ReferenceReader() = default;
  [[nodiscard]] virtual std::string kind() const = 0;
  [[nodiscard]] virtual ReferenceRecord read() const = 0;
};

// Lab CSV with an optional mapping TOML (empty = header conventions). csv may be empty when
// the mapping names the file.
class LabCsvReader final : public ReferenceReader {
 public:
  LabCsvReader(std::string csv, std::string mapping_toml)
      : csv_(std::move(csv)), mapping_(std::move(mapping_toml)) {}
  [[nodiscard]] std::string kind() const override { return "lab"; }
  [[nodiscard]] ReferenceRecord read() const override;

 private:
  std::string csv_, mapping_;
};

[[nodiscard]] std::vector<std::string> reference_kinds();
// Throws InputError for kinds without a reader.
[[nodiscard]] std::unique_ptr<ReferenceReader> make_reference_reader(const std::string& kind,
                                                                     const std::string& data,
                                                                     const std::string& mapping);

}  // namespace creepdem::models
