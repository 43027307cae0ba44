#include "dem/checkpoint_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/contact_models/flat_joint.hpp"
#include "dem/conventions.hpp"

namespace creepdem::dem {

namespace {

class Checker {
 public:
  explicit Checker(const Archive& a) : a_(a) {}

  const std::vector<double>* reals(const std::string& key) {
    const auto it = a_.reals.find(key);
    if (it == a_.reals.end()) {
      missing(key, "real");
      return nullptr;
    }
    return &it->second;
  }
  const std::vector<std::int64_t>* ints(const std::string& key) {
    const auto it = a_.ints.find(key);
    if (it == a_.ints.end()) {
      missing(key, "integer");
      return nullptr;
    }
    return &it->second;
  }
  template <class V>
  bool size(const std::string& key, const V* v, std::size_t expected, const std::string& why) {
    if (v == nullptr) return false;
    if (v->size() == expected) return true;
    errors_.push_back(key + " has " + std::to_string(v->size()) + " values, expected " +
                      std::to_string(expected) + " (" + why + ")");
    return false;
  }
  // v[offset + stride * k] in [0, n) for every k.
  void indices(const std::string& key, const std::vector<std::int64_t>* v, std::int64_t n,
               const std::string& what, std::size_t stride = 1, std::size_t offset = 0) {
    if (v == nullptr) return;
    for (std::size_t k = offset; k < v->size(); k += stride) {
      const std::int64_t q = (*v)[k];
      if (q < 0 || q >= n) {
        error(key + "[" + std::to_string(k) + "] = " + std::to_string(q) + " outside the " +
              std::to_string(n) + " " + what);
        return;  // one message per array is enough
      }
    }
  }
  void range(const std::string& key, const std::vector<std::int64_t>* v, std::int64_t lo,
             std::int64_t hi, const std::string& what, std::size_t stride = 1,
             std::size_t offset = 0) {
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
        error(key + "[" + std::to_string(k) + "] = " + format_value(x) +
              (positive ? " is not finite and > 0" : " is not finite"));
        return;
      }
    }
  }
  void error(std::string m) { errors_.push_back(std::move(m)); }
  [[nodiscard]] const std::vector<std::string>& errors() const { return errors_; }

 private:
  void missing(const std::string& key, const char* kind) {
    errors_.push_back(std::string("missing ") + kind + " array " + key);
  }
  const Archive& a_;
  std::vector<std::string> errors_;
};

}  // namespace

void check_archive_indices(const Archive& a) {
  Checker c(a);
  const auto* x = c.reals("particles/x");
  const std::size_t n = x ? x->size() : 0;
  const auto np = static_cast<std::int64_t>(n);
  for (const char* k :
       {"particles/y", "particles/vx", "particles/vy", "particles/omega", "particles/theta",
        "particles/r", "particles/mass", "particles/inertia", "particles/inv_mass",
        "particles/inv_inertia", "particles/fx", "particles/fy", "particles/torque",
        "particles/damping_work", "particles/ext_fx", "particles/ext_fy", "particles/ext_torque"})
    c.size(k, c.reals(k), n, "one per particle");
  c.size("particles/fixity", c.ints("particles/fixity"), n, "one per particle");
  for (const char* k :
       {"particles/x", "particles/y", "particles/vx", "particles/vy", "particles/omega"})
    c.finite(k, c.reals(k));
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
  if (const auto* v = c.ints("clock/flags");
      c.size("clock/flags", v, 3, "neighbours, forces, fixed dt"))
    c.range("clock/flags", v, 0, 1, "0 or 1");

  // Walls: one array per field of kWallFields (dem/simulation.hpp), walls/count of each.
  std::int64_t nw = 0;
  if (const auto* v = c.ints("walls/count"); c.size("walls/count", v, 1, "a scalar")) {
    c.range("walls/count", v, 0, INT32_MAX, ">= 0");
    nw = std::max<std::int64_t>(0, v->front());
  }
  if (const auto* v = c.ints("walls/motion");
      c.size("walls/motion", v, static_cast<std::size_t>(nw), "one per wall"))
    c.range("walls/motion", v, 0, 2, "a wall motion (0 fixed, 1 velocity, 2 servo)");
  if (const auto* v = c.ints("walls/active_contacts");
      c.size("walls/active_contacts", v, static_cast<std::size_t>(nw), "one per wall"))
    c.range("walls/active_contacts", v, 0, INT32_MAX, "a contact count >= 0");
  for (const char* k : {"walls/x0", "walls/y0", "walls/x1", "walls/y1", "walls/vx", "walls/vy",
                        "walls/servo_target", "walls/stress", "walls/ref_x0", "walls/ref_y0"}) {
    const auto* v = c.reals(k);
    if (c.size(k, v, static_cast<std::size_t>(nw), "one per wall")) c.finite(k, v);
  }

  // Contact sets (dem/contact_set.hpp): every <set>/i with its <set>/j holds ball indices; the
  // state fields' sizes are checked when they are read, their enumerations here.
  for (const auto& [key, first] : a.ints) {
    if (key.size() < 3 || key.compare(key.size() - 2, 2, "/i") != 0) continue;
    const std::string set = key.substr(0, key.size() - 2);
    if (set == "wall_contacts" || a.ints.count(set + "/j") == 0) continue;
    const std::size_t n_set = first.size();
    const auto* second = c.ints(set + "/j");
    c.size(set + "/j", second, n_set, "one per contact of " + set);
    c.indices(key, &first, np, "particles");
    c.indices(set + "/j", second, np, "particles");
    for (const char* out : {"/fn_out", "/fs_out"})
      c.size(set + out, c.reals(set + out), n_set, "one per contact of " + set);
    if (const auto it = a.ints.find(set + "/num_elements"); it != a.ints.end())
      c.range(it->first, &it->second, 1, kMaxFlatJointElements,
              "an element count in [1, " + std::to_string(kMaxFlatJointElements) + "]");
    if (const auto it = a.ints.find(set + "/type"); it != a.ints.end())
      c.range(it->first, &it->second, 0, 2, "a flat-joint type (0 bonded, 1 gapped, 2 slit)");
    if (const auto it = a.ints.find(set + "/bonded"); it != a.ints.end())
      c.range(it->first, &it->second, 0, 1, "a bond flag (0 or 1)");
  }

  // Ball-wall contacts.
  const auto* ww = c.ints("wall_contacts/wall");
  const std::size_t nwc = ww ? ww->size() : 0;
  c.size("wall_contacts/ball", c.ints("wall_contacts/ball"), nwc, "one per wall contact");
  for (const char* k : {"wall_contacts/kn", "wall_contacts/ks", "wall_contacts/fs",
                        "wall_contacts/slip_work", "wall_contacts/fn_out", "wall_contacts/fs_out"})
    c.size(k, c.reals(k), nwc, "one per wall contact");
  c.indices("wall_contacts/wall", ww, nw, "walls");
  c.indices("wall_contacts/ball", c.ints("wall_contacts/ball"), np, "particles");

  // Crack log: one array per field of kCrackFields.
  if (const auto* t = c.reals("cracks/time")) {
    const std::size_t ncr = t->size();
    for (const char* k :
         {"cracks/ball1", "cracks/ball2", "cracks/element", "cracks/mode", "cracks/stage"})
      c.size(k, c.ints(k), ncr, "one per crack");
    c.indices("cracks/ball1", c.ints("cracks/ball1"), np, "particles");
    c.indices("cracks/ball2", c.ints("cracks/ball2"), np, "particles");
    c.range("cracks/element", c.ints("cracks/element"), 0, kMaxFlatJointElements - 1,
            "a bond part index");
    c.range("cracks/mode", c.ints("cracks/mode"), 0, 1, "a crack mode (0 tension, 1 shear)");
  }
  if (const auto* cc = c.ints("cracks/counts"); c.size("cracks/counts", cc, 2, "tension and shear"))
    c.range("cracks/counts", cc, 0, INT64_MAX, ">= 0");

  // Measurement circles: one array per field of kCircleFields, members by offsets.
  const auto* off = c.ints("circles/member_offsets");
  const auto* mem = c.ints("circles/members");
  if (off && mem) {
    if (off->empty() || off->front() != 0 || static_cast<std::size_t>(off->back()) != mem->size()) {
      c.error("circles/member_offsets must start at 0 and end at the " +
              std::to_string(mem->size()) + " circle members");
    } else {
      for (std::size_t k = 1; k < off->size(); ++k)
        if ((*off)[k] < (*off)[k - 1]) {
          c.error("circles/member_offsets decrease at [" + std::to_string(k) + "]");
          break;
        }
      for (const char* k : {"circles/cx", "circles/cy", "circles/radius"})
        c.size(k, c.reals(k), off->size() - 1, "one per circle");
    }
    c.indices("circles/members", mem, np, "particles");
  }
  throw_if_invalid("checkpoint", c.errors());
}

}  // namespace creepdem::dem
