// Uses the installed headers and libraries: the engine (creepdem::dem) and a study
// (creepdem::study). Prints the particle count of a study and the overlap force of two balls.
#include <cstdio>

#include "creepdem/version.hpp"
#include "dem/contact_models/linear.hpp"
#include "study/genesis.hpp"
#include "study/study_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: app STUDY.toml\n");
    return 2;
  }
  try {
    const auto s = creepdem::study::load_study(argv[1]);
    std::printf("creepdem %s: study '%s', %lld balls, E* %.6g Pa\n", creepdem::kVersion,
                s.name.c_str(),
                static_cast<long long>(creepdem::study::genesis_particle_count(s.sample)),
                s.contacts.linear.effective_modulus);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "app: %s\n", e.what());
    return 1;
  }
  return 0;
}
