#include "dem/packing_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <unordered_map>

#include "dem/conventions.hpp"
#include "dem/simulation.hpp"

namespace creepdem::dem {

namespace {
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r')
      cur.push_back(c);
  }
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t\"");
    const auto e = s.find_last_not_of(" \t\"");
    s = b == std::string::npos ? "" : s.substr(b, e - b + 1);
  }
  return out;
}

double parse_number(const std::string& s, const std::string& where, const std::string& col) {
  double v = 0.0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (s.empty() || ec != std::errc() || ptr != e)
    throw InputError(where + ": column '" + col + "' value '" + s + "' is not a number");
  if (!std::isfinite(v))
    throw InputError(where + ": column '" + col + "' value '" + s + "' is not finite");
  return v;
}
}  // namespace

std::vector<Disk> read_packing_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open packing file");
  std::string line;
  std::size_t lineno = 0;
  if (!std::getline(in, line)) throw InputError(path + ":1: empty file (expected header x,y,r)");
  ++lineno;
  const auto header = split_csv(line);
  int cx = -1, cy = -1, cr = -1;
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == "x") cx = static_cast<int>(k);
    if (header[k] == "y") cy = static_cast<int>(k);
    if (header[k] == "r") cr = static_cast<int>(k);
  }
  for (auto [name, idx] : {std::pair{"x", cx}, std::pair{"y", cy}, std::pair{"r", cr}})
    if (idx < 0)
      throw InputError(path + ":1: header '" + line + "' has no column '" + name +
                       "' (expected x,y,r in metres)");
  const std::size_t need = static_cast<std::size_t>(std::max({cx, cy, cr})) + 1;
  std::vector<Disk> disks;
  std::vector<std::size_t> lines;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto f = split_csv(line);
    const std::string where = path + ":" + std::to_string(lineno);
    if (f.size() < need)
      throw InputError(where + ": " + std::to_string(f.size()) + " columns, header has " +
                       std::to_string(header.size()));
    Disk d{parse_number(f[cx], where, "x"), parse_number(f[cy], where, "y"),
           parse_number(f[cr], where, "r")};
    if (!(d.r > 0.0)) throw InputError(where + ": column 'r' value " + f[cr] + " must be > 0");
    disks.push_back(d);
    lines.push_back(lineno);
  }
  if (disks.empty()) throw InputError(path + ": no disks after the header");
  // Duplicate detection on a grid of cell size 2 rmax.
  double rmax = 0.0;
  for (const auto& d : disks) rmax = std::max(rmax, d.r);
  const double h = 2.0 * rmax;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  auto key = [&](std::int64_t a, std::int64_t b) { return a * 73856093LL ^ b * 19349663LL; };
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const auto gx = static_cast<std::int64_t>(std::floor(disks[k].x / h));
    const auto gy = static_cast<std::int64_t>(std::floor(disks[k].y / h));
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        auto it = grid.find(key(gx + dx, gy + dy));
        if (it == grid.end()) continue;
        for (std::size_t q : it->second) {
          const double dist = std::hypot(disks[k].x - disks[q].x, disks[k].y - disks[q].y);
          if (dist < 0.01 * std::min(disks[k].r, disks[q].r))
            throw InputError(path + ":" + std::to_string(lines[k]) +
                             ": disk duplicates the disk of line " + std::to_string(lines[q]) +
                             " (centres " + std::to_string(dist) + " m apart)");
        }
      }
    grid[key(gx, gy)].push_back(k);
  }
  return disks;
}

namespace {
void write_csv(const std::string& path, const Simulation& sim, bool state) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(path + ": cannot write");
    out << (state ? "x,y,r,vx,vy,omega\n" : "x,y,r\n");
    const auto& p = sim.particles();
    char buf[256];
    for (std::size_t i = 0; i < p.size(); ++i) {
      int n = state ? std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                                    p.x[i], p.y[i], p.r[i], p.vx[i], p.vy[i], p.w[i])
                    : std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g\n", p.x[i], p.y[i], p.r[i]);
      out.write(buf, n);
    }
    if (!out) throw InputError(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw InputError(path + ": cannot rename from " + tmp);
}
}  // namespace

void write_packing_csv(const std::string& path, const Simulation& sim) {
  write_csv(path, sim, false);
}
void write_state_csv(const std::string& path, const Simulation& sim) { write_csv(path, sim, true); }

}  // namespace creepdem::dem
