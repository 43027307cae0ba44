#pragma once
// Reference records for `compare`: anything that yields an axial stress/strain time series.
// Kinds: "lab" (CSV + mapping) and "dem" (a creepdem results.h5 of a creep test; lab time
// axis). A new kind implements ReferenceReader and registers in make_reference_reader().
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/lab/lab_record.hpp"
#include "models/lab/segmentation.hpp"

namespace creepdem::models {

struct ReferenceRecord {
  std::string kind;         // "lab"
  std::string description;  // human-readable, from the mapping or the reader
  std::string source;       // data file
  std::string mapping;      // mapping file ("" when header conventions were used)
  LabRecord record;
  SegmentationSettings segmentation;
  // Stages known from the source (a DEM run records its own loading and creep stages); compare
  // uses them instead of segmenting the stress signal. Empty for lab records.
  std::optional<SegmentationResult> known_stages;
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

// A DEM creep-test result written by study::write_results (HDF5).
class DemResultReader final : public ReferenceReader {
 public:
  explicit DemResultReader(std::string h5_file) : file_(std::move(h5_file)) {}
  [[nodiscard]] std::string kind() const override { return "dem"; }
  [[nodiscard]] ReferenceRecord read() const override;

 private:
  [[nodiscard]] SegmentationResult read_stages(const std::vector<double>& t_dem,
                                               const std::vector<double>& t_lab) const;
  std::string file_;
};

[[nodiscard]] std::vector<std::string> reference_kinds();
// Throws InputError for kinds without a reader.
[[nodiscard]] std::unique_ptr<ReferenceReader> make_reference_reader(const std::string& kind,
                                                                     const std::string& data,
                                                                     const std::string& mapping);

}  // namespace creepdem::models
