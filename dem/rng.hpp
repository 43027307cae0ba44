#pragma once
// Deterministic random numbers. std::mt19937_64's sequence is fixed by the standard; the
// std::*_distribution outputs are not, so the transforms here are our own.
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <string_view>

namespace creepdem::dem {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : engine_(seed) {}
  // A named sub-stream: independent of how many numbers other streams consumed.
  Rng(std::uint64_t seed, std::string_view stream) : engine_(mix(seed, stream)) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box-Muller (no cached second value, so the state is the engine alone).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }
  std::uint64_t next_u64() { return engine_(); }

  std::string state() const {
    std::ostringstream os;
    os << engine_;
    return os.str();
  }
  void set_state(const std::string& s) {
    std::istringstream is(s);
    is >> engine_;
  }

 private:
  static std::uint64_t mix(std::uint64_t seed, std::string_view name) {
    std::uint64_t h = 14695981039346656037ULL ^ seed;  // FNV-1a over the name, seeded
    for (char c : name) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
    h ^= h >> 33;  // splitmix finaliser so nearby seeds diverge
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    return h;
  }
  std::mt19937_64 engine_;
};

}  // namespace creepdem::dem
