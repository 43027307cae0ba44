#pragma once
// Packing files: CSV with a header naming the columns x, y, r (metres; extra columns ignored),
// and final-state export x,y,r,vx,vy,omega. Errors name the file and line.
#include <string>
#include <vector>

namespace creepdem::dem {

class Simulation;

struct Disk {
  double x, y, r;
};

// Throws InputError "<file>:<line>: ..." for a missing column, a non-numeric or non-finite
// value, a radius <= 0, or a disk duplicating another's centre (overlap > 99 % of the smaller
// radius, which no physical packing has).
[[nodiscard]] std::vector<Disk> read_packing_csv(const std::string& path);
void write_packing_csv(const std::string& path, const Simulation& sim);
void write_state_csv(const std::string& path, const Simulation& sim);

}  // namespace creepdem::dem
