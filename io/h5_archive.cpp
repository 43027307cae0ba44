#include "io/h5_archive.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "io/atomic_file.hpp"
#include "io/h5_path.hpp"

namespace creepdem::io {

namespace {

void check_text(const std::string& what, const std::string& key, const std::string& value,
                std::vector<std::string>& errors) {
  if (value.find('\0') != std::string::npos) {
    errors.push_back(what + " '" + key + "' contains a NUL byte (not storable as HDF5 string)");
  }
}

std::string join_messages(const std::string& head, const std::vector<std::string>& errors) {
  std::string m = head;
  for (std::size_t i = 0; i < errors.size(); ++i) m += (i ? "; " : "") + errors[i];
  return m;
}

// FNV-1a, 64 bit (Fowler, Noll, Vo; IETF draft-eastlake-fnv): every step is a bijection of
// the state, so any single changed byte changes the result.
class Fnv64 {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
  }
  void text(const std::string& s) {
    const std::uint64_t n = s.size();
    bytes(&n, sizeof n);
    bytes(s.data(), s.size());
  }
  [[nodiscard]] std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

// Checksum of one dataset: its kind, its values' bytes (IEEE doubles and int64 as stored in
// memory, little-endian on every platform io/ supports) and its unit.
template <class T>
std::uint64_t dataset_checksum(char kind, const T& values, const dem::Archive& a,
                               const std::string& key) {
  Fnv64 h;
  h.bytes(&kind, 1);
  if constexpr (std::is_same_v<T, std::string>) {
    h.text(values);
  } else {
    const std::uint64_t n = values.size();
    h.bytes(&n, sizeof n);
    h.bytes(values.data(), values.size() * sizeof(typename T::value_type));
  }
  const auto it = a.units.find(key);
  h.text(it == a.units.end() ? std::string("\x01no-unit") : it->second);
  return h.value();
}

// Checksum of the archive as a whole: every key with its dataset checksum, so that a renamed,
// added or missing dataset is caught as well as a changed one.
std::uint64_t archive_checksum(const dem::Archive& a) {
  Fnv64 h;
  for (const auto& [k, v] : a.reals) {
    h.text("r" + k);
    const auto c = dataset_checksum('r', v, a, k);
    h.bytes(&c, sizeof c);
  }
  for (const auto& [k, v] : a.ints) {
    h.text("i" + k);
    const auto c = dataset_checksum('i', v, a, k);
    h.bytes(&c, sizeof c);
  }
  for (const auto& [k, v] : a.texts) {
    h.text("t" + k);
    const auto c = dataset_checksum('t', v, a, k);
    h.bytes(&c, sizeof c);
  }
  return h.value();
}

std::int64_t as_attribute(std::uint64_t c) { return std::bit_cast<std::int64_t>(c); }

// Whole-file integrity, checked before HDF5 parses anything: HDF5 1.10 can crash or spin on
// corrupted metadata (a flipped byte in a datatype message, for instance), so a dataset
// checksum alone, read through the library, cannot protect the reader. The HDF5 image is
// written after a 512-byte user block (HDF5 finds its superblock at 0, 512, 1024, ... and
// takes that as the file's base address, so every HDF5 reader opens such a file) holding a
// text header with the FNV-1a 64 of every byte after the block and their count.
constexpr std::size_t kUserBlock = 512;
constexpr const char* kImageMagic = "creepdem-image-fnv1a64 ";

std::vector<unsigned char> sealed_image(const std::vector<unsigned char>& image) {
  Fnv64 h;
  h.bytes(image.data(), image.size());
  std::vector<unsigned char> out(kUserBlock + image.size(), 0);
  char header[96];
  const int n = std::snprintf(header, sizeof header, "%s%016llx %llu\n", kImageMagic,
                              static_cast<unsigned long long>(h.value()),
                              static_cast<unsigned long long>(image.size()));
  std::copy(header, header + n, out.begin());
  std::copy(image.begin(), image.end(), out.begin() + kUserBlock);
  return out;
}

void write_into(h5::File& f, const std::string& group, const dem::Archive& a) {
  h5::Group root = f.root();
  h5::Group g = group == "/" ? std::move(root) : root.create_group(group.substr(1));
  const auto tag = [&](h5::Dataset& d, const std::string& key, std::uint64_t checksum) {
    if (auto it = a.units.find(key); it != a.units.end())
      d.write_text_attribute("units", it->second);
    d.write_int64_attribute(kChecksumAttribute, as_attribute(checksum));
  };
  for (const auto& [key, v] : a.reals) {
    h5::Dataset d = g.write_reals(key, v);
    tag(d, key, dataset_checksum('r', v, a, key));
  }
  for (const auto& [key, v] : a.ints) {
    h5::Dataset d = g.write_ints(key, v);
    tag(d, key, dataset_checksum('i', v, a, key));
  }
  for (const auto& [key, v] : a.texts) {
    h5::Dataset d = g.write_text(key, v);
    tag(d, key, dataset_checksum('t', v, a, key));
  }
  g.write_int64_attribute(kArchiveChecksumAttribute, as_attribute(archive_checksum(a)));
}

}  // namespace

std::vector<std::string> validate_archive(const dem::Archive& a) {
  std::vector<std::string> errors;
  std::set<std::string> keys;
  const auto add_key = [&](const std::string& key, const char* kind) {
    if (auto why = detail::path_problem(key)) {
      errors.push_back(std::string(kind) + " key '" + key + "': " + *why);
    }
    if (!keys.insert(key).second) {
      errors.push_back("key '" + key + "' is used by more than one of reals/ints/texts");
    }
  };
  for (const auto& kv : a.reals) add_key(kv.first, "real");
  for (const auto& kv : a.ints) add_key(kv.first, "integer");
  for (const auto& [key, value] : a.texts) {
    add_key(key, "text");
    check_text("text", key, value, errors);
  }
  // A key that is a parent path of another would have to be a dataset and a group at once;
  // in sorted order its descendants directly follow "key/".
  for (const auto& key : keys) {
    auto it = keys.lower_bound(key + "/");
    if (it != keys.end() && it->compare(0, key.size() + 1, key + "/") == 0) {
      errors.push_back("key '" + key + "' is also the parent of key '" + *it + "'");
    }
  }
  for (const auto& [key, unit] : a.units) {
    if (!keys.count(key))
      errors.push_back("units given for key '" + key + "' which holds no value");
    check_text("unit of", key, unit, errors);
  }
  return errors;
}

void write_archive(const std::string& file, const dem::Archive& a, const std::string& root_group) {
  write_archives(file, {{root_group, &a}});
}

void write_archives(const std::string& file,
                    const std::vector<std::pair<std::string, const dem::Archive*>>& groups) {
  std::vector<std::string> errors;
  std::vector<std::string> names;
  for (const auto& [group, archive] : groups) {
    if (auto why = detail::group_problem(group)) {
      errors.push_back("group '" + group + "': " + *why);
      continue;
    }
    const std::string name = detail::normalize_group(group);
    if (archive == nullptr) {
      errors.push_back("group '" + name + "': archive pointer is null");
      continue;
    }
    for (const auto& e : validate_archive(*archive)) errors.push_back("group '" + name + "': " + e);
    for (const auto& other : names) {
      if (detail::contains(other, name) || detail::contains(name, other)) {
        errors.push_back("groups '" + other + "' and '" + name + "' overlap");
      }
    }
    names.push_back(name);
  }
  if (!errors.empty()) {
    throw std::invalid_argument(join_messages("write_archives('" + file + "'): ", errors));
  }

  // Built in memory and written with POSIX calls (io/atomic_file.hpp): HDF5 never writes to the
  // disk here, so a full disk is an ordinary write error and never a half-closed HDF5 file.
  // The in-memory file carries the temporary's name (HDF5 keeps a list of open file names).
  const std::string label = file + ".tmp-" + std::to_string(::getpid());
  std::vector<unsigned char> bytes;
  try {
    h5::File f = h5::File::create_in_memory(label);
    for (std::size_t i = 0; i < groups.size(); ++i) write_into(f, names[i], *groups[i].second);
    bytes = sealed_image(f.image());
    f.close();
  } catch (const H5Error& e) {
    // Report the target the caller named; the temporary appears in the detail.
    throw H5Error(file, e.object(), e.operation(),
                  e.detail() + " (building the image as '" + label + "')");
  }
  try {
    write_file_atomic(file,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  } catch (const FileWriteError& e) {
    throw H5Error(file, "", e.operation(), e.reason());
  }
}

namespace {

[[noreturn]] void corrupted(const std::string& file, const std::string& object,
                            const std::string& why) {
  throw H5Error(file, object, "verify checksum",
                why + ": the file is corrupted or was changed after it was written; refusing it");
}

[[noreturn]] void unverifiable(const std::string& file, const std::string& object,
                               const std::string& why) {
  throw H5Error(file, object, "verify checksum",
                why +
                    ": written by an older creepdem or another program, or damaged; it cannot be "
                    "verified, refusing it");
}

std::string hex(std::uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

void read_tree(const h5::Group& g, const std::string& prefix, dem::Archive& a, Checksum mode) {
  for (const auto& [name, member] : g.members()) {
    const std::string key = prefix.empty() ? name : prefix + "/" + name;
    if (member == h5::Group::Member::group) {
      read_tree(g.open_group(name), key, a, mode);
      continue;
    }
    if (member != h5::Group::Member::dataset) continue;
    const h5::Dataset d = g.open_dataset(name);
    std::uint64_t computed = 0;
    if (d.has_attribute("units")) a.units[key] = d.read_text_attribute("units");
    switch (d.type()) {
      case h5::Dataset::Type::real:
        computed = dataset_checksum('r', a.reals[key] = d.read_reals(), a, key);
        break;
      case h5::Dataset::Type::integer:
        computed = dataset_checksum('i', a.ints[key] = d.read_ints(), a, key);
        break;
      case h5::Dataset::Type::text:
        computed = dataset_checksum('t', a.texts[key] = d.read_text(), a, key);
        break;
      case h5::Dataset::Type::other:
        throw H5Error(d.file_path(), d.path(), "read archive",
                      "datatype is neither float, integer nor string");
    }
    if (d.has_attribute(kChecksumAttribute)) {
      const auto stored = std::bit_cast<std::uint64_t>(d.read_int64_attribute(kChecksumAttribute));
      if (stored != computed)
        corrupted(d.file_path(), d.path(),
                  "dataset checksum " + hex(computed) + " differs from the stored " + hex(stored));
    } else if (mode == Checksum::required) {
      unverifiable(d.file_path(), d.path(),
                   std::string("dataset has no ") + kChecksumAttribute + " attribute");
    }
  }
}

}  // namespace

// Verifies the sealed image (seal_image) of `file` before HDF5 opens it. A file without the
// header (an older version or another writer) passes unless the checksum is required.
void verify_image(const std::string& file, Checksum mode) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return;  // HDF5's open reports the missing or unreadable file
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  const std::string magic = kImageMagic;
  const bool sealed =
      bytes.size() >= kUserBlock && std::equal(magic.begin(), magic.end(), bytes.begin());
  if (!sealed) {
    if (mode == Checksum::required)
      corrupted(file, "/", "the file has no whole-file checksum header");
    return;
  }
  unsigned long long stored = 0, length = 0;
  const std::string header(bytes.begin() + static_cast<std::ptrdiff_t>(magic.size()),
                           bytes.begin() + 96);
  if (std::sscanf(header.c_str(), "%16llx %llu", &stored, &length) != 2)
    corrupted(file, "/", "the whole-file checksum header is unreadable");
  if (length != bytes.size() - kUserBlock)
    corrupted(file, "/",
              "the file holds " + std::to_string(bytes.size() - kUserBlock) +
                  " bytes after its header, the header says " + std::to_string(length) +
                  " (truncated or extended)");
  Fnv64 h;
  h.bytes(bytes.data() + kUserBlock, bytes.size() - kUserBlock);
  if (h.value() != stored)
    corrupted(file, "/",
              "whole-file checksum " + hex(h.value()) + " differs from the stored " + hex(stored));
}

dem::Archive read_archive(const std::string& file, const std::string& root_group, Checksum mode) {
  if (auto why = detail::group_problem(root_group)) {
    throw std::invalid_argument("read_archive('" + file + "'): group '" + root_group +
                                "': " + *why);
  }
  const std::string name = detail::normalize_group(root_group);
  verify_image(file, mode);
  try {
    const h5::File f = h5::File::open_read(file);
    const h5::Group root = f.root();
    dem::Archive a;
    const h5::Group g = root.open_group(name.substr(1));
    read_tree(g, "", a, mode);
    if (g.has_attribute(kArchiveChecksumAttribute)) {
      const auto stored =
          std::bit_cast<std::uint64_t>(g.read_int64_attribute(kArchiveChecksumAttribute));
      const std::uint64_t computed = archive_checksum(a);
      if (stored != computed)
        corrupted(file, name,
                  "archive checksum over the keys " + hex(computed) + " differs from the stored " +
                      hex(stored) + " (a dataset was renamed, added or removed)");
    } else if (mode == Checksum::required) {
      unverifiable(file, name,
                   std::string("group has no ") + kArchiveChecksumAttribute + " attribute");
    }
    return a;
  } catch (const H5Error& e) {
    if (!e.object().empty()) throw;
    // File-level failures (missing, not HDF5) still say which group was wanted.
    throw H5Error(e.file(), name, e.operation(), e.detail());
  }
}

}  // namespace creepdem::io
