#include "io/h5_handles.hpp"

#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <type_traits>

namespace creepdem::io {

namespace {

std::string describe(const std::string& file, const std::string& object,
                     const std::string& operation, const std::string& detail) {
  std::string m = "HDF5: " + operation + " failed";
  if (!object.empty()) m += " for '" + object + "'";
  m += " in file '" + file + "'";
  if (!detail.empty()) m += ": " + detail;
  return m;
}

}  // namespace

H5Error::H5Error(std::string file, std::string object, std::string operation, std::string detail)
    : std::runtime_error(describe(file, object, operation, detail)),
      file_(std::move(file)),
      object_(std::move(object)),
      operation_(std::move(operation)),
      detail_(std::move(detail)) {}

namespace h5 {

static_assert(std::is_same_v<Id, hid_t>, "io/h5_handles.hpp assumes hid_t is int64 (HDF5 1.10)");

namespace {

// Switches HDF5's automatic error-stack printing off for one call and restores whatever the
// caller had, so the only state we touch is HDF5's own and only for the call's duration.
class QuietErrors {
 public:
  QuietErrors() noexcept {
    saved_ = H5Eget_auto2(H5E_DEFAULT, &func_, &data_) >= 0;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors() {
    if (saved_) H5Eset_auto2(H5E_DEFAULT, func_, data_);
  }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
  bool saved_ = false;
};

herr_t collect_error(unsigned /*n*/, const H5E_error2_t* e, void* out) noexcept {
  try {
    auto& lines = *static_cast<std::vector<std::string>*>(out);
    std::string line = e->func_name ? e->func_name : "?";
    line += ": ";
    line += e->desc ? e->desc : "";
    // Some HDF5 descriptions embed ctime() output with its newline; keep messages one line.
    std::replace(line.begin(), line.end(), '\n', ' ');
    lines.push_back(std::move(line));
    return 0;
  } catch (...) {
    return -1;
  }
}

// The innermost few entries of HDF5's error stack (the innermost says why, e.g. the errno of
// a failed open), then clears it so the next failure starts clean.
std::string take_error_stack() {
  std::vector<std::string> lines;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &lines);
  H5Eclear2(H5E_DEFAULT);
  std::string out;
  const std::size_t keep = std::min<std::size_t>(lines.size(), 3);
  for (std::size_t i = 0; i < keep; ++i) {
    if (i) out += " <- ";
    out += lines[i];
  }
  return out;
}

[[noreturn]] void fail(const Where& w, const std::string& operation,
                       const std::string& detail = {}) {
  std::string d = detail;
  std::string stack = take_error_stack();
  if (!stack.empty()) d += (d.empty() ? "" : "; ") + stack;
  throw H5Error(w.file, w.object, operation, d);
}

// Runs one HDF5 call quietly; a negative result (hid_t, herr_t, htri_t, ssize_t) is failure.
template <class F>
auto checked(const Where& w, const char* operation, F&& f) {
  QuietErrors quiet;
  auto r = f();
  if (r < 0) fail(w, operation);
  return r;
}

std::string join(const std::string& base, const std::string& rel) {
  if (rel.empty() || rel == ".") return base;
  if (base.empty() || base == "/") return "/" + rel;
  return base + "/" + rel;
}

Where at(const Where& w, const std::string& rel) { return {w.file, join(w.object, rel)}; }

Handle vlen_utf8_type(const Where& w) {
  Handle t(checked(w, "copy string type", [] { return H5Tcopy(H5T_C_S1); }), Handle::Kind::datatype,
           w);
  checked(w, "set string size", [&] { return H5Tset_size(t.id(), H5T_VARIABLE); });
  checked(w, "set string charset", [&] { return H5Tset_cset(t.id(), H5T_CSET_UTF8); });
  return t;
}

// Decodes strings stored as variable- or fixed-length, element by element; `read` is H5Dread
// or H5Aread bound to the object, taking (memory type, buffer).
template <class Read>
std::vector<std::string> read_strings(const Where& w, Id file_type, Id space, std::size_t n,
                                      Read&& read) {
  std::vector<std::string> out;
  out.reserve(n);
  const bool variable =
      checked(w, "query string type", [&] { return H5Tis_variable_str(file_type); }) > 0;
  if (variable) {
    std::vector<char*> ptrs(n, nullptr);
    checked(w, "read strings", [&] { return read(file_type, static_cast<void*>(ptrs.data())); });
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    checked(w, "reclaim strings",
            [&] { return H5Dvlen_reclaim(file_type, space, H5P_DEFAULT, ptrs.data()); });
    return out;
  }
  const std::size_t size = [&] {
    QuietErrors quiet;
    const std::size_t s = H5Tget_size(file_type);
    if (s == 0) fail(w, "query string size");
    return s;
  }();
  const H5T_str_t pad = [&] {
    QuietErrors quiet;
    const H5T_str_t p = H5Tget_strpad(file_type);
    if (p == H5T_STR_ERROR) fail(w, "query string padding");
    return p;
  }();
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(w.file, ec);
  if (!ec && size > bytes / std::max<std::size_t>(n, 1))
    fail(w, "read strings",
         "the strings claim " + std::to_string(size) + " bytes each, more than the file's " +
             std::to_string(bytes) + " (damaged file)");
  std::string buf(size * n, '\0');
  checked(w, "read strings", [&] { return read(file_type, static_cast<void*>(buf.data())); });
  for (std::size_t i = 0; i < n; ++i) {
    std::string s = buf.substr(i * size, size);
    if (pad == H5T_STR_NULLTERM) {
      s.resize(std::min(s.find('\0'), s.size()));
    } else {
      const char fill = pad == H5T_STR_SPACEPAD ? ' ' : '\0';
      const auto last = s.find_last_not_of(fill);
      s.resize(last == std::string::npos ? 0 : last + 1);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------- Handle

Handle::Handle(Id id, Kind kind, Where where) noexcept
    : id_(id), kind_(kind), where_(std::move(where)) {}

Handle::Handle(Handle&& other) noexcept
    : id_(std::exchange(other.id_, -1)), kind_(other.kind_), where_(std::move(other.where_)) {}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    try {
      close();
    } catch (...) {
      // A failing close of the replaced id cannot be reported from a move; the id is dropped.
    }
    id_ = std::exchange(other.id_, -1);
    kind_ = other.kind_;
    where_ = std::move(other.where_);
  }
  return *this;
}

namespace {

struct Closer {
  herr_t (*fn)(hid_t);
  const char* operation;
};

Closer closer_for(Handle::Kind kind) noexcept {
  switch (kind) {
    case Handle::Kind::file:
      return {H5Fclose, "close file"};
    case Handle::Kind::group:
      return {H5Gclose, "close group"};
    case Handle::Kind::dataset:
      return {H5Dclose, "close dataset"};
    case Handle::Kind::dataspace:
      return {H5Sclose, "close dataspace"};
    case Handle::Kind::attribute:
      return {H5Aclose, "close attribute"};
    case Handle::Kind::property_list:
      return {H5Pclose, "close property list"};
    case Handle::Kind::datatype:
      return {H5Tclose, "close datatype"};
    case Handle::Kind::object:
      return {H5Oclose, "close object"};
  }
  return {H5Oclose, "close object"};
}

}  // namespace

Handle::~Handle() {
  if (id_ < 0) return;
  // One quiet attempt and nothing more: a destructor must not throw, and closing again an id
  // whose close already failed (a file whose last flush hit a full disk) crashes inside HDF5.
  QuietErrors quiet;
  (void)closer_for(kind_).fn(id_);
  H5Eclear2(H5E_DEFAULT);
}

void Handle::close() {
  if (id_ < 0) return;
  // The id is given up before the call: after a failed close HDF5 may have released part of
  // it, so it is never closed a second time (see the destructor).
  const Id id = std::exchange(id_, -1);
  const Closer c = closer_for(kind_);
  checked(where_, c.operation, [&] { return c.fn(id); });
}

// ------------------------------------------------------------------------------------- Dataspace

Dataspace Dataspace::scalar(const Where& where) {
  return Dataspace(
      Handle(checked(where, "create scalar dataspace", [] { return H5Screate(H5S_SCALAR); }),
             Handle::Kind::dataspace, where));
}

Dataspace Dataspace::simple(const Where& where, std::uint64_t size,
                            std::optional<std::uint64_t> max_size) {
  const hsize_t dim = size;
  const hsize_t max = max_size ? static_cast<hsize_t>(*max_size) : H5S_UNLIMITED;
  return Dataspace(
      Handle(checked(where, "create dataspace", [&] { return H5Screate_simple(1, &dim, &max); }),
             Handle::Kind::dataspace, where));
}

bool Dataspace::is_scalar() const {
  QuietErrors quiet;
  const H5S_class_t c = H5Sget_simple_extent_type(id());
  if (c == H5S_NO_CLASS) fail(h_.where(), "query dataspace class");
  return c == H5S_SCALAR;
}

std::vector<std::uint64_t> Dataspace::dims() const {
  const int rank =
      checked(h_.where(), "query dataspace rank", [&] { return H5Sget_simple_extent_ndims(id()); });
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  if (rank > 0) {
    checked(h_.where(), "query dataspace dims",
            [&] { return H5Sget_simple_extent_dims(id(), d.data(), nullptr); });
  }
  return {d.begin(), d.end()};
}

std::uint64_t Dataspace::element_count() const {
  return static_cast<std::uint64_t>(checked(h_.where(), "query dataspace size",
                                            [&] { return H5Sget_simple_extent_npoints(id()); }));
}

// ---------------------------------------------------------------------------------- PropertyList

PropertyList PropertyList::create(Class cls, const Where& where) {
  const auto create = [cls]() -> hid_t {
    switch (cls) {
      case Class::file_access:
        return H5Pcreate(H5P_FILE_ACCESS);
      case Class::file_create:
        return H5Pcreate(H5P_FILE_CREATE);
      case Class::link_create:
        return H5Pcreate(H5P_LINK_CREATE);
      case Class::dataset_create:
        return H5Pcreate(H5P_DATASET_CREATE);
    }
    return H5I_INVALID_HID;
  };
  return PropertyList(
      Handle(checked(where, "create property list", create), Handle::Kind::property_list, where));
}

void PropertyList::set_close_semi() {
  checked(h_.where(), "set file close degree",
          [&] { return H5Pset_fclose_degree(id(), H5F_CLOSE_SEMI); });
}

void PropertyList::set_create_intermediate_groups() {
  checked(h_.where(), "set intermediate group creation",
          [&] { return H5Pset_create_intermediate_group(id(), 1); });
}

// ---------------------------------------------------------------------------------------- Object

bool Object::has_attribute(const std::string& name) const {
  const Where w = {where().file, where().object + "@" + name};
  return checked(w, "query attribute", [&] { return H5Aexists(id(), name.c_str()); }) > 0;
}

void Object::write_text_attribute(const std::string& name, const std::string& value) {
  const Where w = {where().file, where().object + "@" + name};
  if (has_attribute(name)) {
    checked(w, "delete attribute", [&] { return H5Adelete(id(), name.c_str()); });
  }
  Handle type = vlen_utf8_type(w);
  Dataspace space = Dataspace::scalar(w);
  Attribute a(Handle(checked(w, "create attribute",
                             [&] {
                               return H5Acreate2(id(), name.c_str(), type.id(), space.id(),
                                                 H5P_DEFAULT, H5P_DEFAULT);
                             }),
                     Handle::Kind::attribute, w));
  const char* p = value.c_str();
  checked(w, "write attribute", [&] { return H5Awrite(a.id(), type.id(), &p); });
}

std::string Object::read_text_attribute(const std::string& name) const {
  const Where w = {where().file, where().object + "@" + name};
  Attribute a(
      Handle(checked(w, "open attribute", [&] { return H5Aopen(id(), name.c_str(), H5P_DEFAULT); }),
             Handle::Kind::attribute, w));
  Handle type(checked(w, "query attribute type", [&] { return H5Aget_type(a.id()); }),
              Handle::Kind::datatype, w);
  Dataspace space(Handle(checked(w, "query attribute space", [&] { return H5Aget_space(a.id()); }),
                         Handle::Kind::dataspace, w));
  if (space.element_count() != 1) fail(w, "read text attribute", "expected exactly one string");
  auto v = read_strings(w, type.id(), space.id(), 1,
                        [&](Id mem, void* buf) { return H5Aread(a.id(), mem, buf); });
  return v.front();
}

void Object::write_int64_attribute(const std::string& name, std::int64_t value) {
  const Where w = {where().file, where().object + "@" + name};
  // Rewritten in place when present: delete + create would churn file space.
  Id aid = -1;
  if (has_attribute(name)) {
    aid = checked(w, "open attribute", [&] { return H5Aopen(id(), name.c_str(), H5P_DEFAULT); });
  } else {
    Dataspace space = Dataspace::scalar(w);
    aid = checked(w, "create attribute", [&] {
      return H5Acreate2(id(), name.c_str(), H5T_STD_I64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT);
    });
  }
  Attribute a(Handle(aid, Handle::Kind::attribute, w));
  checked(w, "write attribute", [&] { return H5Awrite(a.id(), H5T_NATIVE_INT64, &value); });
}

std::int64_t Object::read_int64_attribute(const std::string& name) const {
  const Where w = {where().file, where().object + "@" + name};
  Attribute a(
      Handle(checked(w, "open attribute", [&] { return H5Aopen(id(), name.c_str(), H5P_DEFAULT); }),
             Handle::Kind::attribute, w));
  Dataspace space(Handle(checked(w, "query attribute space", [&] { return H5Aget_space(a.id()); }),
                         Handle::Kind::dataspace, w));
  if (space.element_count() != 1) fail(w, "read integer attribute", "expected a scalar");
  std::int64_t v = 0;
  checked(w, "read attribute", [&] { return H5Aread(a.id(), H5T_NATIVE_INT64, &v); });
  return v;
}

// --------------------------------------------------------------------------------------- Dataset

Dataset::Type Dataset::type() const {
  Handle t(checked(where(), "query dataset type", [&] { return H5Dget_type(id()); }),
           Handle::Kind::datatype, where());
  QuietErrors quiet;
  switch (H5Tget_class(t.id())) {
    case H5T_FLOAT:
      return Type::real;
    case H5T_INTEGER:
      return Type::integer;
    case H5T_STRING:
      return Type::text;
    case H5T_NO_CLASS:
      fail(where(), "query type class");
    default:
      return Type::other;
  }
}

Dataspace Dataset::space() const {
  return Dataspace(
      Handle(checked(where(), "query dataset space", [&] { return H5Dget_space(id()); }),
             Handle::Kind::dataspace, where()));
}

namespace {

// Element count of a dataset that must be one-dimensional. A damaged header can claim any
// size; io/ writes uncompressed data only, so more elements than the file has bytes for is
// refused before allocating for them.
std::size_t vector_length(const Dataspace& s, const Where& w, const char* operation,
                          std::size_t element_size) {
  const auto d = s.dims();
  if (s.is_scalar() || d.size() != 1) {
    fail(w, operation, "expected a 1-D dataset, found rank " + std::to_string(d.size()));
  }
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(w.file, ec);
  if (!ec && d[0] > bytes / element_size)
    fail(w, operation,
         "the dataset claims " + std::to_string(d[0]) + " elements, more than the file's " +
             std::to_string(bytes) + " bytes can hold (damaged file)");
  return static_cast<std::size_t>(d[0]);
}

// A stored element type that converts to double / int64 without loss of the format's meaning:
// IEEE floats of at most 64 bits, integers of at most 8 bytes. A corrupted type message can
// claim a 2e10-bit float, whose conversion HDF5 would grind through for minutes.
void check_stored_type(hid_t dataset, H5T_class_t expected, const Where& w, const char* operation) {
  Handle t(checked(w, "query dataset type", [&] { return H5Dget_type(dataset); }),
           Handle::Kind::datatype, w);
  QuietErrors quiet;
  const H5T_class_t cls = H5Tget_class(t.id());
  const std::size_t size = H5Tget_size(t.id());
  const std::size_t precision = H5Tget_precision(t.id());
  const bool ok = cls == expected && size >= 1 && size <= 8 && precision >= 1 && precision <= 64;
  if (!ok)
    fail(w, operation,
         "stored element type is not a " +
             std::string(expected == H5T_FLOAT ? "float" : "integer") +
             " of at most 64 bits (class " + std::to_string(static_cast<int>(cls)) + ", " +
             std::to_string(size) + " bytes, " + std::to_string(precision) +
             " bits): the file is corrupt");
}

}  // namespace

std::vector<double> Dataset::read_reals() const {
  check_stored_type(id(), H5T_FLOAT, where(), "read real array");
  std::vector<double> v(vector_length(space(), where(), "read real array", 4));  // float32 at least
  if (!v.empty()) {
    checked(where(), "read real array", [&] {
      return H5Dread(id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    });
  }
  return v;
}

std::vector<std::int64_t> Dataset::read_ints() const {
  check_stored_type(id(), H5T_INTEGER, where(), "read integer array");
  std::vector<std::int64_t> v(vector_length(space(), where(), "read integer array", 1));
  if (!v.empty()) {
    checked(where(), "read integer array", [&] {
      return H5Dread(id(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    });
  }
  return v;
}

std::string Dataset::read_text() const {
  Handle t(checked(where(), "query dataset type", [&] { return H5Dget_type(id()); }),
           Handle::Kind::datatype, where());
  Dataspace s = space();
  if (s.element_count() != 1) fail(where(), "read text", "expected exactly one string");
  return read_strings(where(), t.id(), s.id(), 1,
                      [&](Id mem, void* buf) {
                        return H5Dread(id(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
                      })
      .front();
}

// ----------------------------------------------------------------------------------------- Group

bool Group::exists(const std::string& rel) const {
  // H5Lexists fails (rather than answering false) when a parent is missing or not a group,
  // so walk the path one component at a time.
  std::string prefix;
  std::size_t pos = 0;
  while (pos <= rel.size()) {
    const std::size_t slash = std::min(rel.find('/', pos), rel.size());
    prefix = rel.substr(0, slash);
    const Where w = at(where(), prefix);
    if (checked(w, "query link", [&] { return H5Lexists(id(), prefix.c_str(), H5P_DEFAULT); }) ==
        0) {
      return false;
    }
    if (slash == rel.size()) return true;
    Handle o(checked(w, "open object", [&] { return H5Oopen(id(), prefix.c_str(), H5P_DEFAULT); }),
             Handle::Kind::object, w);
    if (H5Iget_type(o.id()) != H5I_GROUP) return false;
    pos = slash + 1;
  }
  return true;
}

Group Group::open_group(const std::string& rel) const {
  const Where w = at(where(), rel);
  const std::string name = rel.empty() ? "." : rel;
  return Group(
      Handle(checked(w, "open group", [&] { return H5Gopen2(id(), name.c_str(), H5P_DEFAULT); }),
             Handle::Kind::group, w));
}

Group Group::create_group(const std::string& rel) {
  const Where w = at(where(), rel);
  PropertyList lcpl = PropertyList::create(PropertyList::Class::link_create, w);
  lcpl.set_create_intermediate_groups();
  return Group(Handle(
      checked(w, "create group",
              [&] { return H5Gcreate2(id(), rel.c_str(), lcpl.id(), H5P_DEFAULT, H5P_DEFAULT); }),
      Handle::Kind::group, w));
}

Dataset Group::open_dataset(const std::string& rel) const {
  const Where w = at(where(), rel);
  return Dataset(
      Handle(checked(w, "open dataset", [&] { return H5Dopen2(id(), rel.c_str(), H5P_DEFAULT); }),
             Handle::Kind::dataset, w));
}

namespace {

Dataset create_dataset(Id parent, const Where& w, const std::string& rel, Id file_type,
                       const Dataspace& space, Id dcpl) {
  PropertyList lcpl = PropertyList::create(PropertyList::Class::link_create, w);
  lcpl.set_create_intermediate_groups();
  return Dataset(Handle(checked(w, "create dataset",
                                [&] {
                                  return H5Dcreate2(parent, rel.c_str(), file_type, space.id(),
                                                    lcpl.id(), dcpl, H5P_DEFAULT);
                                }),
                        Handle::Kind::dataset, w));
}

}  // namespace

Dataset Group::write_reals(const std::string& rel, std::span<const double> values) {
  const Where w = at(where(), rel);
  Dataspace space = Dataspace::simple(w, values.size(), values.size());
  // Little-endian IEEE on disk equals the in-memory layout here, so HDF5 copies the bytes
  // unconverted and NaN payloads, signed zeros and denormals survive.
  Dataset d = create_dataset(id(), w, rel, H5T_IEEE_F64LE, space, H5P_DEFAULT);
  if (!values.empty()) {
    checked(w, "write real array", [&] {
      return H5Dwrite(d.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    });
  }
  return d;
}

Dataset Group::write_ints(const std::string& rel, std::span<const std::int64_t> values) {
  const Where w = at(where(), rel);
  Dataspace space = Dataspace::simple(w, values.size(), values.size());
  Dataset d = create_dataset(id(), w, rel, H5T_STD_I64LE, space, H5P_DEFAULT);
  if (!values.empty()) {
    checked(w, "write integer array", [&] {
      return H5Dwrite(d.id(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    });
  }
  return d;
}

Dataset Group::write_text(const std::string& rel, const std::string& value) {
  const Where w = at(where(), rel);
  Handle type = vlen_utf8_type(w);
  Dataspace space = Dataspace::scalar(w);
  Dataset d = create_dataset(id(), w, rel, type.id(), space, H5P_DEFAULT);
  const char* p = value.c_str();
  checked(w, "write text",
          [&] { return H5Dwrite(d.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p); });
  return d;
}

namespace {

herr_t collect_hard_link(hid_t /*group*/, const char* name, const H5L_info_t* info,
                         void* out) noexcept {
  try {
    if (info->type == H5L_TYPE_HARD)
      static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  } catch (...) {
    return -1;
  }
}

}  // namespace

std::vector<std::pair<std::string, Group::Member>> Group::members() const {
  std::vector<std::string> names;
  checked(where(), "list group", [&] {
    return H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_hard_link, &names);
  });
  std::vector<std::pair<std::string, Member>> out;
  out.reserve(names.size());
  for (const auto& name : names) {
    const Where w = at(where(), name);
    Handle o(checked(w, "open object", [&] { return H5Oopen(id(), name.c_str(), H5P_DEFAULT); }),
             Handle::Kind::object, w);
    const H5I_type_t kind = H5Iget_type(o.id());
    out.emplace_back(name, kind == H5I_GROUP     ? Member::group
                           : kind == H5I_DATASET ? Member::dataset
                                                 : Member::other);
  }
  return out;
}

// ------------------------------------------------------------------------------------------ File

File File::create(const std::string& path, bool strict_close) {
  const Where w = {path, ""};
  PropertyList fapl = PropertyList::create(PropertyList::Class::file_access, w);
  if (strict_close) fapl.set_close_semi();
  return File(Handle(
      checked(w, "create file",
              [&] { return H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()); }),
      Handle::Kind::file, w));
}

File File::create_in_memory(const std::string& name) {
  const Where w = {name, ""};
  PropertyList fapl = PropertyList::create(PropertyList::Class::file_access, w);
  fapl.set_close_semi();
  checked(w, "select in-memory driver", [&] { return H5Pset_fapl_core(fapl.id(), 1 << 20, 0); });
  return File(Handle(
      checked(w, "create in-memory file",
              [&] { return H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()); }),
      Handle::Kind::file, w));
}

File File::open_read(const std::string& path) {
  const Where w = {path, ""};
  PropertyList fapl = PropertyList::create(PropertyList::Class::file_access, w);
  return File(Handle(checked(w, "open file for reading",
                             [&] { return H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.id()); }),
                     Handle::Kind::file, w));
}

Group File::root() const {
  const Where w = {path(), "/"};
  return Group(
      Handle(checked(w, "open root group", [&] { return H5Gopen2(h_.id(), "/", H5P_DEFAULT); }),
             Handle::Kind::group, w));
}

std::vector<unsigned char> File::image() {
  checked(h_.where(), "flush file", [&] { return H5Fflush(h_.id(), H5F_SCOPE_GLOBAL); });
  const ssize_t n = checked(h_.where(), "query file image size",
                            [&] { return H5Fget_file_image(h_.id(), nullptr, 0); });
  std::vector<unsigned char> bytes(static_cast<std::size_t>(n));
  checked(h_.where(), "copy file image",
          [&] { return H5Fget_file_image(h_.id(), bytes.data(), bytes.size()); });
  return bytes;
}

}  // namespace h5
}  // namespace creepdem::io
