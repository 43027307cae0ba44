#include "calibrate/cache.hpp"
#include "calibrate/csv.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "calibrate/errors.hpp"

namespace creepdem::calibrate {

namespace {

constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

void fnv(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
}

void fnv_u64(std::uint64_t& h, std::uint64_t v) {
  unsigned char b[8];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));  // endian-free
  fnv(h, b, 8);
}

void fnv_str(std::uint64_t& h, const std::string& s) {
  fnv_u64(h, s.size());
  fnv(h, s.data(), s.size());
}

// Minimal reader for the lines this file writes: objects of strings, numbers, bools, objects.
class LineParser {
 public:
  explicit LineParser(const std::string& s) : s_(s) {}
  bool ok() const { return ok_; }

  void expect(char c) {
    ws();
    if (pos_ < s_.size() && s_[pos_] == c)
      ++pos_;
    else
      ok_ = false;
  }
  bool peek(char c) {
    ws();
    return pos_ < s_.size() && s_[pos_] == c;
  }
  std::string string() {
    expect('"');
    std::string o;
    while (ok_ && pos_ < s_.size() && s_[pos_] != '"') {
      char c = s_[pos_++];
      if (c == '\\') {
        if (pos_ >= s_.size()) {
          ok_ = false;
          break;
        }
        const char n = s_[pos_++];
        if (n == 'n')
          o += '\n';
        else if (n == 't')
          o += '\t';
        else if (n == 'u') {
          if (pos_ + 4 > s_.size()) {
            ok_ = false;
            break;
          }
          o += static_cast<char>(std::strtol(s_.substr(pos_, 4).c_str(), nullptr, 16));
          pos_ += 4;
        } else
          o += n;
      } else {
        o += c;
      }
    }
    expect('"');
    return o;
  }
  double number() {
    ws();
    if (peek('"')) {
      const std::string t = string();
      if (t == "nan") return std::nan("");
      if (t == "inf") return HUGE_VAL;
      if (t == "-inf") return -HUGE_VAL;
      ok_ = false;
      return 0.0;
    }
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end == begin) ok_ = false;
    pos_ += static_cast<std::size_t>(end - begin);
    return v;
  }
  std::uint64_t integer() {
    ws();
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(begin, &end, 10);
    if (end == begin) ok_ = false;
    pos_ += static_cast<std::size_t>(end - begin);
    return v;
  }
  bool boolean() {
    ws();
    if (s_.compare(pos_, 4, "true") == 0) {
      pos_ += 4;
      return true;
    }
    if (s_.compare(pos_, 5, "false") == 0) {
      pos_ += 5;
      return false;
    }
    ok_ = false;
    return false;
  }
  std::map<std::string, double> number_map() {
    std::map<std::string, double> m;
    expect('{');
    if (peek('}')) {
      expect('}');
      return m;
    }
    while (ok_) {
      const std::string k = string();
      expect(':');
      m[k] = number();
      if (peek(','))
        expect(',');
      else
        break;
    }
    expect('}');
    return m;
  }
  bool at_end() {
    ws();
    return pos_ == s_.size();
  }

 private:
  void ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\r')) ++pos_;
  }
  const std::string& s_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

std::string number_map_json(const std::map<std::string, double>& m) {
  std::string o = "{";
  for (const auto& [k, v] : m)
    o += (o.size() > 1 ? "," : "") + ("\"" + json_escape(k) + "\":" + encode_double(v));
  return o + "}";
}

}  // namespace

std::string encode_double(double v) {
  if (std::isnan(v)) return "\"nan\"";
  if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::uint64_t cache_key(const std::string& identity, const EvaluationRequest& r) {
  std::uint64_t h = kFnvOffset;
  fnv_str(h, identity);
  fnv_u64(h, r.specimen_seed);
  for (const auto& [name, v] : r.parameters) {
    fnv_str(h, name);
    fnv_u64(h, std::bit_cast<std::uint64_t>(v));
  }
  return h;
}

EvaluationCache::EvaluationCache(std::string path) : path_(std::move(path)) {
  // Read existing entries; a last line without '\n' is a write cut short by a kill: drop it
  // and truncate so the next append starts on a clean line.
  std::string text;
  {
    std::ifstream in(path_, std::ios::binary);
    if (in) {
      std::ostringstream ss;
      ss << in.rdbuf();
      text = ss.str();
    }
  }
  std::size_t keep = text.size();
  if (!text.empty() && text.back() != '\n') {
    keep = text.rfind('\n');
    keep = keep == std::string::npos ? 0 : keep + 1;
    ++skipped_;
  }
  std::size_t start = 0;
  while (start < keep) {
    const std::size_t nl = text.find('\n', start);
    const std::string line = text.substr(start, nl - start);
    start = nl + 1;
    if (line.empty()) continue;
    LineParser p(line);
    Entry e;
    p.expect('{');
    p.string();  // "key"
    p.expect(':');
    p.string();  // hex key, recomputed below
    p.expect(',');
    p.string();
    p.expect(':');
    e.identity = p.string();
    p.expect(',');
    p.string();
    p.expect(':');
    e.request.specimen_seed = p.integer();
    p.expect(',');
    p.string();
    p.expect(':');
    e.request.parameters = p.number_map();
    p.expect(',');
    p.string();
    p.expect(':');
    e.evaluation.feasible = p.boolean();
    p.expect(',');
    p.string();
    p.expect(':');
    e.evaluation.note = p.string();
    p.expect(',');
    p.string();
    p.expect(':');
    e.evaluation.responses = p.number_map();
    p.expect('}');
    if (!p.ok() || !p.at_end()) {
      ++skipped_;
      continue;
    }
    entries_.emplace(cache_key(e.identity, e.request), std::move(e));
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw EvaluationError("evaluation cache '" + path_ +
                          "': cannot open for append: " + std::strerror(errno));
  if (keep < text.size() && ::ftruncate(fd_, static_cast<off_t>(keep)) != 0) {
    const int err = errno;
    ::close(fd_);
    throw EvaluationError("evaluation cache '" + path_ +
                          "': cannot drop truncated last line: " + std::strerror(err));
  }
}

EvaluationCache::~EvaluationCache() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<Evaluation> EvaluationCache::find(const std::string& identity,
                                                const EvaluationRequest& r) const {
  std::lock_guard lock(mutex_);
  const auto [b, e] = entries_.equal_range(cache_key(identity, r));
  for (auto it = b; it != e; ++it) {
    const Entry& x = it->second;
    // Compare exactly: the hash only narrows the search.
    if (x.identity != identity || x.request.specimen_seed != r.specimen_seed ||
        x.request.parameters.size() != r.parameters.size())
      continue;
    bool same = true;
    for (auto p = x.request.parameters.begin(), q = r.parameters.begin();
         p != x.request.parameters.end(); ++p, ++q)
      if (p->first != q->first ||
          std::bit_cast<std::uint64_t>(p->second) != std::bit_cast<std::uint64_t>(q->second)) {
        same = false;
        break;
      }
    if (same) return x.evaluation;
  }
  return std::nullopt;
}

void EvaluationCache::store(const std::string& identity, const EvaluationRequest& r,
                            const Evaluation& ev) {
  std::lock_guard lock(mutex_);
  const std::uint64_t k = cache_key(identity, r);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(k));
  const std::string line =
      std::string("{\"key\":\"") + hex + "\",\"identity\":\"" + json_escape(identity) +
      "\",\"seed\":" + std::to_string(r.specimen_seed) +
      ",\"parameters\":" + number_map_json(r.parameters) +
      ",\"feasible\":" + (ev.feasible ? "true" : "false") + ",\"note\":\"" + json_escape(ev.note) +
      "\",\"responses\":" + number_map_json(ev.responses) + "}\n";
  // One write per entry: with O_APPEND the line lands whole at the end or (if killed) as a
  // truncated tail that the next open drops.
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t w = ::write(fd_, line.data() + done, line.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw EvaluationError("evaluation cache '" + path_ +
                            "': write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd_) != 0)
    throw EvaluationError("evaluation cache '" + path_ +
                          "': fsync failed: " + std::strerror(errno));
  entries_.emplace(k, Entry{identity, r, ev});
}

}  // namespace creepdem::calibrate
