#pragma once
// A flat, typed image of engine state (checkpoint) or results, so that dem/ needs no file
// library: io/ writes and reads it as HDF5 (io/h5_archive.hpp). Keys are '/'-separated paths
// ("particles/x"); every array is one-dimensional, any structure is flattened by the writer
// and documented beside it. Units live in `units` (key -> unit string), SI throughout.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace creepdem::dem {

struct Archive {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> ints;
  std::map<std::string, std::string> texts;
  std::map<std::string, std::string> units;

  const std::vector<double>& real(const std::string& key) const {
    auto it = reals.find(key);
    if (it == reals.end()) throw std::runtime_error("archive: missing real array '" + key + "'");
    return it->second;
  }
  const std::vector<std::int64_t>& integer(const std::string& key) const {
    auto it = ints.find(key);
    if (it == ints.end()) throw std::runtime_error("archive: missing integer array '" + key + "'");
    return it->second;
  }
  const std::string& text(const std::string& key) const {
    auto it = texts.find(key);
    if (it == texts.end()) throw std::runtime_error("archive: missing text '" + key + "'");
    return it->second;
  }
};

}  // namespace creepdem::dem
