#pragma once
// Archive arrays generated from field lists (dem/contact_models/contact_model.hpp): one array
// per field, named <prefix>/<field>, holding that field of every element in order (N values per
// element for a std::array<T, N> field). Reals are stored as doubles, integers, enums and
// bools as int64. Reading checks every size, so a truncated or foreign archive is an error.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/archive.hpp"
#include "dem/contact_models/contact_model.hpp"
#include "dem/conventions.hpp"

namespace creepdem::dem {

template <class S, class T>
void write_field(Archive& a, const std::string& prefix, const std::vector<S>& v,
                 const Field<S, T>& f) {
  const std::string key = prefix + "/" + f.name;
  constexpr std::size_t n = kFieldExtent<T>;
  auto put = [&](auto& out) {
    out.reserve(v.size() * n);
    for (const S& s : v) {
      if constexpr (ArrayExtent<T>::value == 0) {
        out.push_back(static_cast<typename std::decay_t<decltype(out)>::value_type>(s.*f.member));
      } else {
        for (const auto& e : s.*f.member)
          out.push_back(static_cast<typename std::decay_t<decltype(out)>::value_type>(e));
      }
    }
  };
  if constexpr (kFieldIsReal<T>) {
    std::vector<double> out;
    put(out);
    a.reals[key] = std::move(out);
  } else {
    std::vector<std::int64_t> out;
    put(out);
    a.ints[key] = std::move(out);
  }
  if (f.unit[0] != '\0') a.units[key] = f.unit;
}

// `v` has its final size already (the element count comes from another array).
template <class S, class T>
void read_field(const Archive& a, const std::string& prefix, std::vector<S>& v,
                const Field<S, T>& f) {
  const std::string key = prefix + "/" + f.name;
  constexpr std::size_t n = kFieldExtent<T>;
  auto get = [&](const auto& in) {
    if (in.size() != v.size() * n)
      throw InputError("restore: " + key + " has " + std::to_string(in.size()) +
                       " values, expected " + std::to_string(v.size() * n) + " (" +
                       std::to_string(v.size()) + " x " + std::to_string(n) + ")");
    for (std::size_t k = 0; k < v.size(); ++k) {
      if constexpr (ArrayExtent<T>::value == 0) {
        v[k].*f.member = static_cast<T>(in[k]);
      } else {
        using E = typename ArrayElement<T>::type;
        for (std::size_t e = 0; e < n; ++e) (v[k].*f.member)[e] = static_cast<E>(in[n * k + e]);
      }
    }
  };
  if constexpr (kFieldIsReal<T>)
    get(a.real(key));
  else
    get(a.integer(key));
}

template <class S, class Fields>
void write_fields(Archive& a, const std::string& prefix, const std::vector<S>& v,
                  const Fields& fields) {
  for_each_field(fields, [&](const auto& f) { write_field(a, prefix, v, f); });
}

template <class S, class Fields>
void read_fields(const Archive& a, const std::string& prefix, std::vector<S>& v,
                 const Fields& fields) {
  for_each_field(fields, [&](const auto& f) { read_field(a, prefix, v, f); });
}

}  // namespace creepdem::dem
