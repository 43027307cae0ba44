#pragma once
// Deterministic random numbers for the virtual lab and synthetic tests. std::mt19937_64's
// sequence is fixed by the standard; the std::*_distribution outputs are not, so the uniform
// and normal transforms are written here: uniform from the top 53 bits, normal by the
// Box-Muller transform (Box & Muller 1958), both portable bit-for-bit across standard libraries.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace creepdem::models {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in (0, 1): never 0, so log() in Box-Muller is finite.
  [[nodiscard]] double uniform() {
    return (static_cast<double>(engine_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  [[nodiscard]] double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double a = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace creepdem::models
