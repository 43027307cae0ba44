#pragma once
// dem::Archive <-> HDF5. One dataset per key below a root group ("particles/x" becomes
// <root>/particles/x, parents created), reals as IEEE float64 LE, ints as int64 LE, texts as
// scalar variable-length UTF-8 strings, units as a `units` string attribute on the dataset.
// Layout and guarantees: docs/io.md.
#include <string>
#include <utility>
#include <vector>

#include "dem/archive.hpp"
#include "io/h5_handles.hpp"  // H5Error

namespace creepdem::io {

// Every reason the archive cannot be stored as described above, one message per problem:
// malformed keys (empty, leading/trailing '/', empty or "."/".." component), a key used by
// two kinds, a key that is also the parent path of another key, units for a key that holds no
// value, NUL bytes in texts or units (HDF5 variable-length strings end at NUL).
[[nodiscard]] std::vector<std::string> validate_archive(const dem::Archive& a);

// Atomic: the file is built in memory, written to "<file>.tmp-<pid>", fsynced and renamed over
// `file`, so readers see the old file or the complete new one. On any error the target is
// untouched and the temporary removed. Invalid archives throw std::invalid_argument listing
// validate_archive(); file-level failures throw H5Error naming `file`.
void write_archive(const std::string& file, const dem::Archive& a,
                   const std::string& root_group = "/");

// Several archives in one file, in one atomic write. Groups must be distinct and none may
// contain another ("/" therefore only alone), so that each reads back exactly.
void write_archives(const std::string& file,
                    const std::vector<std::pair<std::string, const dem::Archive*>>& groups);

// Integrity: write_archives stores on every dataset an FNV-1a 64-bit checksum of its kind,
// bytes and unit (int64 attribute kChecksumAttribute), and on every archive's group one over
// all its keys and dataset checksums (kArchiveChecksumAttribute). read_archive recomputes both
// and throws H5Error naming the file and the dataset (operation "verify checksum") on any
// difference. Files without checksums (older versions, other writers) are read unverified
// unless Checksum::required.
inline constexpr const char* kChecksumAttribute = "fnv1a64";
inline constexpr const char* kArchiveChecksumAttribute = "fnv1a64_archive";
enum class Checksum { verify_if_present, required };

// Everything below `root_group` (datasets and their `units`), keys relative to it. Numbers
// come back bit-identical; other attributes, soft links and named datatypes are ignored.
// Errors name the file and the group.
[[nodiscard]] dem::Archive read_archive(const std::string& file,
                                        const std::string& root_group = "/",
                                        Checksum mode = Checksum::verify_if_present);

}  // namespace creepdem::io
