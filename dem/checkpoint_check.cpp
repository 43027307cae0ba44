#include "dem/checkpoint_check.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/conventions.hpp"
#include "dem/flat_joint.hpp"

namespace creepdem::dem {

namespace {

class Checker {
 public:
  explicit Checker(const Archive& a) : a_(a) {}

  const std::vector<double>* reals(const std::string& key) {
    const auto it = a_.reals.find(key);
    if (it == a_.reals.end()) { missing(key, "real"); return nullptr; }
    return &it->second;
  }
  const std::vector<std::int64_t>* ints(const std::string& key) {
    const auto it = a_.ints.find(key);
    if (it == a_.ints.end()) { missing(key, "integer"); return nullptr; }
    return &it->second;
  }
  template <class V>
  bool size(const std::string& key, const V* v, std::size_t expected, const std::string& why) {
    if (v == nullptr) return false;
    if (v->size() == expected) return true;
    errors_.push_back(key + " has " + std::to_string(v->size()) + " values, expected " + std::to_string(expected) + " (" +
                      why + ")");
    return false;
  }
  // v[offset + stride * k] in [0, n) for every k.
  void indices(const std::string& key, const std::vector<std::int64_t>* v, std::int64_t n, const std::string& what,
               std::size_t stride = 1, std::size_t offset = 0) {
    if (v == nullptr) return;
    for (std::size_t k = offset; k < v->size(); k += stride) {
      const std::int64_t q = (*v)[k];
      if (q < 0 || q >= n) {
        error(key + "[" + std::to_string(k) + "] = " + std::to_string(q) + " outside the " + std::to_string(n) + " " + what);
        return;  // one message per array is enough
      }
    }
  }
  void range(const std::string& key, const std::vector<std::int64_t>* v, std::int64_t lo, std::int64_t hi,
             const std::string& what, std::size_t stride = 1, std::size_t offset = 0) {
    if (v == nullptr) return;
    for (std::size_t k = offset; k < v->size(); k += stride) {
      if ((*v)[k] < lo || (*v)[k] > hi) {
        error(key + "[" + std::to_string(k) + "] = " + std::to_string((*v)[k]) + " is not " + what);
        return;
      }
    }
  }
  void finite(const std::string& key, const std::vector<double>* v, bool positive = false) {
    if (v == nullptr) return;
    for (std::size_t k = 0; k < v->size(); ++k) {
      const double x = (*v)[k];
      if (!std::isfinite(x) || (positive && !(x > 0.0))) {
        error(key + "[" + std::to_string(k) + "] = " + format_value(x) + (positive ? " is not finite and > 0" : " is not finite"));
        return;
      }
    }
  }
  void error(std::string m) { errors_.push_back(std::move(m)); }
  [[nodiscard]] const std::vector<std::string>& errors() const { return errors_; }

 private:
  void missing(const std::string& key, const char* kind) { errors_.push_back(std::string("missing ") + kind + " array " + key); }
  const Archive& a_;
  std::vector<std::string> errors_;
};

}  // namespace

void check_archive_indices(const Archive& a) {
  Checker c(a);
  const auto* x = c.reals("particles/x");
  const std::size_t n = x ? x->size() : 0;
  const auto np = static_cast<std::int64_t>(n);
  for (const char* k : {"particles/y", "particles/vx", "particles/vy", "particles/omega", "particles/theta",
                        "particles/r", "particles/mass", "particles/inertia", "particles/inv_mass",
                        "particles/inv_inertia", "particles/fx", "particles/fy", "particles/torque",
                        "particles/damping_work", "particles/ext_fx", "particles/ext_fy", "particles/ext_torque"})
    c.size(k, c.reals(k), n, "one per particle");
  c.size("particles/fixity", c.ints("particles/fixity"), n, "one per particle");
  for (const char* k : {"particles/x", "particles/y", "particles/vx", "particles/vy", "particles/omega"}) c.finite(k, c.reals(k));
  c.finite("particles/r", c.reals("particles/r"), true);
  c.finite("particles/mass", c.reals("particles/mass"), true);
  for (const char* k : {"clock/time", "clock/dt", "clock/skin"}) {
    const auto* v = c.reals(k);
    if (c.size(k, v, 1, "a scalar")) c.finite(k, v, std::string(k) != "clock/time");
  }
  for (const char* k : {"clock/steps", "clock/rebuilds"}) {
    const auto* v = c.ints(k);
    if (c.size(k, v, 1, "a scalar")) c.range(k, v, 0, INT64_MAX, ">= 0");
  }
  if (const auto* v = c.ints("clock/stage"); c.size("clock/stage", v, 1, "a scalar"))
    c.range("clock/stage", v, 0, INT32_MAX, "a stage number >= 0");
  if (const auto* v = c.ints("clock/flags"); c.size("clock/flags", v, 3, "neighbours, forces, fixed dt"))
    c.range("clock/flags", v, 0, 1, "0 or 1");

  // Walls: 18 reals and 2 integers each.
  const auto* wi = c.ints("walls/motion_contacts");
  const std::size_t nw = wi ? wi->size() / 2 : 0;
  if (wi && wi->size() % 2 != 0) c.error("walls/motion_contacts has an odd number of values");
  c.size("walls/state", c.reals("walls/state"), 18 * nw, "18 per wall");
  c.finite("walls/state", c.reals("walls/state"));
  c.range("walls/motion_contacts", wi, 0, 2, "a wall motion (0 fixed, 1 velocity, 2 servo)", 2, 0);
  c.range("walls/motion_contacts", wi, 0, INT32_MAX, "a contact count >= 0", 2, 1);

  // Ball-ball pairs.
  const auto* pi = c.ints("pairs/i");
  const std::size_t npairs = pi ? pi->size() : 0;
  c.size("pairs/j", c.ints("pairs/j"), npairs, "one per pair");
  for (const char* k : {"pairs/kn", "pairs/ks", "pairs/fs", "pairs/slip_work", "pairs/fn_out", "pairs/fs_out"})
    c.size(k, c.reals(k), npairs, "one per pair");
  c.indices("pairs/i", pi, np, "particles");
  c.indices("pairs/j", c.ints("pairs/j"), np, "particles");

  // Ball-wall contacts.
  const auto* ww = c.ints("wall_contacts/wall");
  const std::size_t nwc = ww ? ww->size() : 0;
  c.size("wall_contacts/ball", c.ints("wall_contacts/ball"), nwc, "one per wall contact");
  for (const char* k : {"wall_contacts/kn", "wall_contacts/ks", "wall_contacts/fs", "wall_contacts/slip_work",
                        "wall_contacts/fn_out", "wall_contacts/fs_out"})
    c.size(k, c.reals(k), nwc, "one per wall contact");
  c.indices("wall_contacts/wall", ww, static_cast<std::int64_t>(nw), "walls");
  c.indices("wall_contacts/ball", c.ints("wall_contacts/ball"), np, "particles");

  // Flat joints: 8 + 2 Nmax reals and 2 + Nmax integers each.
  const auto* fi = c.ints("flat_joints/i");
  const std::size_t nfj = fi ? fi->size() : 0;
  constexpr std::size_t nr = 8 + 2 * kMaxFlatJointElements, ni = 2 + kMaxFlatJointElements;
  c.size("flat_joints/j", c.ints("flat_joints/j"), nfj, "one per flat joint");
  c.size("flat_joints/state", c.reals("flat_joints/state"), nr * nfj, std::to_string(nr) + " per flat joint");
  for (const char* k : {"flat_joints/fn_out", "flat_joints/fs_out", "flat_joints/m_out"})
    c.size(k, c.reals(k), nfj, "one per flat joint");
  c.indices("flat_joints/i", fi, np, "particles");
  c.indices("flat_joints/j", c.ints("flat_joints/j"), np, "particles");
  if (const auto* fl = c.ints("flat_joints/flags"); c.size("flat_joints/flags", fl, ni * nfj, std::to_string(ni) + " per flat joint")) {
    c.range("flat_joints/flags", fl, 1, kMaxFlatJointElements, "an element count in [1, " + std::to_string(kMaxFlatJointElements) + "]", ni, 0);
    c.range("flat_joints/flags", fl, 0, 2, "a flat-joint type (0 bonded, 1 gapped, 2 slit)", ni, 1);
    for (std::size_t e = 0; e < static_cast<std::size_t>(kMaxFlatJointElements); ++e)
      c.range("flat_joints/flags", fl, 0, 1, "a bond flag (0 or 1)", ni, 2 + e);
  }

  // Crack log: 5 reals and 5 integers each.
  if (const auto* ci = c.ints("cracks/ints")) {
    if (ci->size() % 5 != 0) c.error("cracks/ints has " + std::to_string(ci->size()) + " values, not a multiple of 5");
    c.size("cracks/reals", c.reals("cracks/reals"), ci->size(), "5 per crack");
    c.indices("cracks/ints", ci, np, "particles", 5, 0);
    c.indices("cracks/ints", ci, np, "particles", 5, 1);
    c.range("cracks/ints", ci, 0, kMaxFlatJointElements - 1, "a flat-joint element index", 5, 2);
    c.range("cracks/ints", ci, 0, 1, "a crack mode (0 tension, 1 shear)", 5, 3);
  }
  if (const auto* cc = c.ints("cracks/counts"); c.size("cracks/counts", cc, 2, "tension and shear"))
    c.range("cracks/counts", cc, 0, INT64_MAX, ">= 0");

  // Measurement circles: 9 reals each, members by offsets.
  const auto* off = c.ints("circles/member_offsets");
  const auto* mem = c.ints("circles/members");
  if (off && mem) {
    if (off->empty() || off->front() != 0 || static_cast<std::size_t>(off->back()) != mem->size()) {
      c.error("circles/member_offsets must start at 0 and end at the " + std::to_string(mem->size()) + " circle members");
    } else {
      for (std::size_t k = 1; k < off->size(); ++k)
        if ((*off)[k] < (*off)[k - 1]) { c.error("circles/member_offsets decrease at [" + std::to_string(k) + "]"); break; }
      c.size("circles/state", c.reals("circles/state"), 9 * (off->size() - 1), "9 per circle");
    }
    c.indices("circles/members", mem, np, "particles");
  }
  throw_if_invalid("checkpoint", c.errors());
}

}  // namespace creepdem::dem
