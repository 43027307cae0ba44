#pragma once
// Specimen genesis after Potyondy & Cundall (2004), seed section 5.1 steps 1-5 (docs/physics.md
// 3.6): random fill at reduced radii in a box of four frictionless walls, uniform radius
// expansion to the isotropic stress sigma_0, floater elimination, hybrid FJ/LM bonding by the
// gap rule, removal of the lateral walls and stepping to equilibrium. Deterministic from the
// study seed (named dem::Rng streams). Both the unbonded packing and the bonded specimen are
// cached as engine checkpoints (io::write_archive) under a key that hashes every input they
// depend on, so repeated runs and calibration runs that only change bond parameters reuse them.
#include <cstdint>
#include <functional>
#include <string>

#include "dem/archive.hpp"
#include "dem/simulation.hpp"
#include "study/run_record.hpp"
#include "study/study_file.hpp"

namespace creepdem::study {

// Bump when the genesis algorithm changes, so that stale cached samples are not reused.
// 2: forces refreshed without advancing history; 3: the radius search clamps with the packing
// modulus (a packing made before could depend on contacts.linear, which its key does not hold).
inline constexpr int kGenesisAlgorithmVersion = 3;

// Wall indices in every genesis checkpoint after release: the two platens.
inline constexpr std::int32_t kBottomPlaten = 0;
inline constexpr std::int32_t kTopPlaten = 1;
// Largest equilibrium ratio (mean unbalanced force / mean contact force) a released specimen
// may keep after genesis.max_equilibrium_cycles; above it make_sample throws.
inline constexpr double kMaxReleasedEquilibriumRatio = 0.1;

struct GenesisReport {
  GenesisSummary summary;          // what the run record carries
  double radius_scale = 0;         // final radii / drawn radii
  std::int64_t floaters_left = 0;  // away from the boundary, < floater_min_contacts
  double equilibrium_ratio = 0;    // reached after release
  std::int64_t steps = 0;          // engine cycles of the whole genesis
  double seconds = 0;              // wall time (0 when both levels came from the cache)
  bool packing_from_cache = false, sample_from_cache = false;
};

struct Sample {
  dem::Archive checkpoint;  // bonded, released specimen; walls kBottomPlaten, kTopPlaten
  GenesisReport report;
  std::int32_t gage_left = 0, gage_right = 0;  // outermost balls at mid-height
};

struct GenesisOptions {
  std::string cache_dir;                        // empty: no cache
  std::function<void(const std::string&)> log;  // progress lines (may be empty)
};

// An empty simulation with the study's engine settings, contact models and friction law:
// the one constructor call that makes cached checkpoints restorable.
[[nodiscard]] dem::Simulation make_simulation(const Study& s);

// Cache keys (FNV-1a 64 as 16 hex digits) of the unbonded packing and the bonded specimen.
[[nodiscard]] std::string packing_cache_key(const Study& s);
[[nodiscard]] std::string sample_cache_key(const Study& s);

// Builds (or loads from the cache) the specimen. Throws std::runtime_error when a target
// cannot be met (the message says which and by how much).
[[nodiscard]] Sample make_sample(const Study& s, const GenesisOptions& opt = {});

// Number of balls the study asks for (particle_count, or from the porosity at nominal radii).
[[nodiscard]] std::int64_t genesis_particle_count(const SampleSpec& s);

// FNV-1a 64 over bytes (exposed for tests).
[[nodiscard]] std::uint64_t fnv1a64(const std::string& bytes);

}  // namespace creepdem::study
