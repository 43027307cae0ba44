#pragma once
// The only door to the HDF5 1.10 C API: RAII owners for every kind of HDF5 id plus the few
// typed operations io/ needs. No HDF5 header leaks out of here (ids are carried as int64,
// which is hid_t in 1.10; h5_handles.cpp checks that), so callers of io/ never see hdf5.h.
//
// Every failure throws H5Error naming the file, the object path and the operation, with
// HDF5's own error stack text appended. HDF5's automatic stack printing is switched off only
// for the duration of each call and the caller's handler restored afterwards.
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace creepdem::io {

class H5Error : public std::runtime_error {
 public:
  H5Error(std::string file, std::string object, std::string operation, std::string detail);

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] const std::string& object() const noexcept { return object_; }
  [[nodiscard]] const std::string& operation() const noexcept { return operation_; }
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }

 private:
  std::string file_;
  std::string object_;
  std::string operation_;
  std::string detail_;
};

namespace h5 {

using Id = std::int64_t;  // hid_t

// Where an id lives, carried only to make error messages say which file and object failed.
struct Where {
  std::string file;
  std::string object;
};

// Owns one HDF5 id and closes it with the function matching its kind, exactly once: close()
// gives the id up even when HDF5 reports failure, and the destructor makes one quiet attempt
// for an id not closed yet (a destructor must not throw). Call close() where the result matters.
class Handle {
 public:
  // `object`: opened by H5Oopen without knowing whether it is a group or a dataset.
  enum class Kind { file, group, dataset, dataspace, attribute, property_list, datatype, object };

  Handle() noexcept = default;
  Handle(Id id, Kind kind, Where where) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  ~Handle();

  [[nodiscard]] Id id() const noexcept { return id_; }
  [[nodiscard]] bool valid() const noexcept { return id_ >= 0; }
  [[nodiscard]] const Where& where() const noexcept { return where_; }
  void close();

 private:
  Id id_ = -1;
  Kind kind_ = Kind::file;
  Where where_;
};

class Dataspace {
 public:
  static Dataspace scalar(const Where& where);
  // One-dimensional, `size` elements now, growing up to `max_size` (nullopt: unlimited).
  static Dataspace simple(const Where& where, std::uint64_t size,
                          std::optional<std::uint64_t> max_size);
  explicit Dataspace(Handle h) noexcept : h_(std::move(h)) {}

  [[nodiscard]] Id id() const noexcept { return h_.id(); }
  [[nodiscard]] bool is_scalar() const;
  [[nodiscard]] std::vector<std::uint64_t> dims() const;
  [[nodiscard]] std::uint64_t element_count() const;

 private:
  Handle h_;
};

class PropertyList {
 public:
  enum class Class { file_access, file_create, link_create, dataset_create };
  static PropertyList create(Class cls, const Where& where);
  explicit PropertyList(Handle h) noexcept : h_(std::move(h)) {}

  [[nodiscard]] Id id() const noexcept { return h_.id(); }
  // file_access: H5Fclose fails instead of silently deferring while objects are still open,
  // so a successful close really means the bytes were handed to the OS.
  void set_close_semi();
  // link_create: create missing intermediate groups of a path.
  void set_create_intermediate_groups();

 private:
  Handle h_;
};

// Shared by groups and datasets: what can carry attributes.
class Object {
 public:
  [[nodiscard]] Id id() const noexcept { return h_.id(); }
  [[nodiscard]] const std::string& path() const noexcept { return h_.where().object; }
  [[nodiscard]] const std::string& file_path() const noexcept { return h_.where().file; }

  [[nodiscard]] bool has_attribute(const std::string& name) const;
  // Scalar variable-length UTF-8 string attribute.
  void write_text_attribute(const std::string& name, const std::string& value);
  [[nodiscard]] std::string read_text_attribute(const std::string& name) const;
  // Scalar int64 attribute; writing replaces an existing one.
  void write_int64_attribute(const std::string& name, std::int64_t value);
  [[nodiscard]] std::int64_t read_int64_attribute(const std::string& name) const;

  void close() { h_.close(); }

 protected:
  explicit Object(Handle h) noexcept : h_(std::move(h)) {}
  Object() noexcept = default;
  [[nodiscard]] const Where& where() const noexcept { return h_.where(); }

 private:
  Handle h_;
};

class Attribute {
 public:
  explicit Attribute(Handle h) noexcept : h_(std::move(h)) {}
  [[nodiscard]] Id id() const noexcept { return h_.id(); }

 private:
  Handle h_;
};

class Dataset : public Object {
 public:
  enum class Type { real, integer, text, other };

  Dataset() noexcept = default;
  explicit Dataset(Handle h) noexcept : Object(std::move(h)) {}

  [[nodiscard]] Type type() const;
  [[nodiscard]] Dataspace space() const;
  // Reads a 1-D numeric dataset, converting to double / int64 as HDF5 does.
  [[nodiscard]] std::vector<double> read_reals() const;
  [[nodiscard]] std::vector<std::int64_t> read_ints() const;
  // Reads a dataset holding exactly one string, variable- or fixed-length.
  [[nodiscard]] std::string read_text() const;
};

class Group : public Object {
 public:
  enum class Member { group, dataset, other };

  Group() noexcept = default;
  explicit Group(Handle h) noexcept : Object(std::move(h)) {}

  // `rel` is a '/'-separated path below this group.
  [[nodiscard]] bool exists(const std::string& rel) const;
  [[nodiscard]] Group open_group(const std::string& rel) const;
  // Creates the group and any missing parents.
  [[nodiscard]] Group create_group(const std::string& rel);
  [[nodiscard]] Dataset open_dataset(const std::string& rel) const;
  // Fixed-size 1-D datasets (parents created as needed): IEEE little-endian float64 / int64.
  Dataset write_reals(const std::string& rel, std::span<const double> values);
  Dataset write_ints(const std::string& rel, std::span<const std::int64_t> values);
  // Scalar variable-length UTF-8 string dataset.
  Dataset write_text(const std::string& rel, const std::string& value);
  // Hard links directly in this group, by name; soft and external links are not listed.
  [[nodiscard]] std::vector<std::pair<std::string, Member>> members() const;
};

class File {
 public:
  // Truncates an existing file. strict_close: close() fails while objects are still open (see
  // set_close_semi); a file also opened elsewhere in this process must use the default, since
  // HDF5 refuses a second open with a different close degree.
  static File create(const std::string& path, bool strict_close);
  // A new file held in memory only (HDF5's core driver without backing store): nothing reaches
  // the disk, so a full disk cannot fail inside HDF5 (whose failed closes leave ids that crash
  // the library at exit). `name` only labels messages. Write image() out yourself.
  static File create_in_memory(const std::string& name);
  static File open_read(const std::string& path);

  File() noexcept = default;
  [[nodiscard]] bool is_open() const noexcept { return h_.valid(); }
  [[nodiscard]] const std::string& path() const noexcept { return h_.where().file; }
  [[nodiscard]] Group root() const;
  // The complete file as bytes, as it would be on disk (flushed first).
  [[nodiscard]] std::vector<unsigned char> image();
  void close() { h_.close(); }

 private:
  explicit File(Handle h) noexcept : h_(std::move(h)) {}
  Handle h_;
};

}  // namespace h5
}  // namespace creepdem::io
