#pragma once
// The cache-key scheme of study/: the canonical text of every input a cached object depends
// on (every double as hexfloat, so the key changes with any bit of any input and with nothing
// else), hashed with FNV-1a 64 and written as 16 hex digits. Used by the genesis specimens
// (genesis.cpp) and the finished creep runs (run_cache.cpp).
#include <cstdint>
#include <cstdio>
#include <string>

#include "dem/contact_models/contact_model.hpp"

namespace creepdem::study {

[[nodiscard]] std::uint64_t fnv1a64(const std::string& bytes);  // genesis.cpp

namespace detail {

class KeyText {
 public:
  KeyText& add(const char* name, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", v);
    s_ += name;
    s_ += '=';
    s_ += buf;
    s_ += ';';
    return *this;
  }
  KeyText& add(const std::string& name, double v) { return add(name.c_str(), v); }
  KeyText& add(const char* name, const std::string& v) {
    s_ += name;
    s_ += '=';
    s_ += v;
    s_ += ';';
    return *this;
  }
  [[nodiscard]] const std::string& str() const { return s_; }

 private:
  std::string s_;
};

[[nodiscard]] inline std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Every field of a parameter struct, from the model's field list (kParamFields): a field added
// to the list changes the key, so no cached object is reused with a stale value.
template <class P, class Fields>
void add_fields(KeyText& k, const std::string& prefix, const P& p, const Fields& fields) {
  dem::for_each_field(fields, [&](const auto& f) {
    k.add(prefix + "." + f.name, static_cast<double>(p.*f.member));
  });
}

}  // namespace detail
}  // namespace creepdem::study
