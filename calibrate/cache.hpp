#pragma once
// On-disk evaluation cache: one JSON line per evaluation, appended with a single write(2) and
// fsync'd, so a killed run loses at most the line being written; a truncated last line is
// dropped on open. Keyed by the exact bits of every parameter, the specimen seed and the
// model's cache_identity (which carries the code version).
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "calibrate/objective.hpp"

namespace creepdem::calibrate {

// FNV-1a 64 over identity, seed and (name, bit pattern) of each parameter in name order.
std::uint64_t cache_key(const std::string& identity, const EvaluationRequest& request);

class EvaluationCache {
 public:
  // Opens (creating if absent) the file; throws EvaluationError if it cannot.
  explicit EvaluationCache(std::string path);
  EvaluationCache(const EvaluationCache&) = delete;
  EvaluationCache& operator=(const EvaluationCache&) = delete;
  ~EvaluationCache();

  [[nodiscard]] std::optional<Evaluation> find(const std::string& identity,
                                               const EvaluationRequest& request) const;
  void store(const std::string& identity, const EvaluationRequest& request, const Evaluation& e);

  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] std::size_t skipped_lines() const {
    return skipped_;
  }  // unparsable (truncated) lines
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  struct Entry {
    std::string identity;
    EvaluationRequest request;
    Evaluation evaluation;
  };
  std::string path_;
  int fd_ = -1;
  std::size_t skipped_ = 0;
  std::unordered_multimap<std::uint64_t, Entry> entries_;
  mutable std::mutex mutex_;
};

// Exact textual round trip of doubles (%.17g; nan/inf as strings) used by cache and trace files.
std::string encode_double(double v);

}  // namespace creepdem::calibrate
