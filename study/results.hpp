#pragma once
// A RunRecord as a dem::Archive (lossless, for checkpoints), as one HDF5 result file per run
// and as an XDMF 3 description of its snapshots for ParaView. Layout: docs/results.md.
#include <string>
#include <vector>

#include "dem/archive.hpp"
#include "study/run_record.hpp"

namespace creepdem::study {

// Identifies the archive layout; stored as the text "format" and checked on reading.
inline constexpr const char* kRecordFormat = "creepdem.run_record/1";

// Every field of the record, bit for bit: doubles are copied as they are (NaN payloads and
// -0.0 included), integers widened to int64 (the seed bit-cast), enums and bools as int64.
// Texts that contain NUL bytes survive this archive but not io::write_archive (it rejects
// them before writing).
[[nodiscard]] dem::Archive record_to_archive(const RunRecord& record);

// Inverse of record_to_archive. Keys it does not know (the derived datasets that
// write_results adds) are ignored. Throws std::runtime_error naming the key for a missing
// key, a wrong format tag, table columns (series, stages, cracks) of unequal length or a
// value out of range of its field. Snapshot arrays are taken as they are, so that any record
// round-trips; consistency is checked by validate_record.
[[nodiscard]] RunRecord record_from_archive(const dem::Archive& archive);

// Every reason the record cannot be written as a results file, one message each: snapshot
// particle or contact arrays of unequal length, contact indices outside the particles.
[[nodiscard]] std::vector<std::string> validate_record(const RunRecord& record);

// record_to_archive plus derived datasets for XDMF (interleaved point coordinates,
// velocity vectors, vertex and contact connectivity), written atomically with
// io::write_archive. Throws std::invalid_argument listing validate_record() first.
void write_results(const std::string& h5_path, const RunRecord& record);

// XDMF 3 file for the snapshots of a results file written by write_results: a temporal
// collection with, per snapshot, a Polyvertex grid of particles and a Polyline grid of
// contacts. The HDF5 file is referenced relative to the XDMF file's directory, so the two
// can be moved together. Written to a temporary and renamed.
void write_xdmf(const std::string& xdmf_path, const std::string& h5_path, const RunRecord& record);

// Group of snapshot `position` in the archive and the results file ("snapshots/stage_<k>",
// "snapshots/stage_<k>_<n>" for the n-th repeat of stage k, n >= 2).
[[nodiscard]] std::string snapshot_group(const RunRecord& record, std::size_t position);

}  // namespace creepdem::study
