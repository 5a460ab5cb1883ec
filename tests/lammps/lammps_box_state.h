#pragma once
// Everything a box fix can change, read from a LAMMPS instance, and the largest relative
// difference of two such states: for tests that compare a fix's run with another's
// (tests/lammps/test_fix_rheo_control*.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "atom.h"
#include "domain.h"
#include "lammps.h"

namespace rheo::test {

struct BoxState {
  std::vector<double> box;    // boxlo, boxhi, xy, xz, yz, h_rate, h_ratelo
  std::map<int, std::array<double, 9>> atoms;    // x, v, omega by atom id
};

inline BoxState box_state_of(LAMMPS_NS::LAMMPS* lmp) {
  BoxState s;
  auto* d = lmp->domain;
  for (int k = 0; k < 3; k++) s.box.push_back(d->boxlo[k]);
  for (int k = 0; k < 3; k++) s.box.push_back(d->boxhi[k]);
  s.box.insert(s.box.end(), {d->xy, d->xz, d->yz});
  for (int k = 0; k < 6; k++) s.box.push_back(d->h_rate[k]);
  for (int k = 0; k < 3; k++) s.box.push_back(d->h_ratelo[k]);
  auto* a = lmp->atom;
  for (int i = 0; i < a->nlocal; i++)
    s.atoms[a->tag[i]] = {a->x[i][0], a->x[i][1], a->x[i][2], a->v[i][0], a->v[i][1],
                          a->v[i][2], a->omega[i][0], a->omega[i][1], a->omega[i][2]};
  return s;
}

// Largest difference relative to the largest magnitude of its kind (box lengths and rates
// against max(1, |value|); positions, velocities, spins against their largest).
inline double max_relative_difference(const BoxState& a, const BoxState& b) {
  double m = 0;
  for (size_t k = 0; k < a.box.size(); k++)
    m = std::max(m, std::abs(a.box[k] - b.box[k]) / std::max(1.0, std::abs(a.box[k])));
  for (int group = 0; group < 3; group++) {
    double scale = 0, diff = 0;
    for (const auto& [id, v] : a.atoms)
      for (int k = 3 * group; k < 3 * group + 3; k++) {
        scale = std::max(scale, std::abs(v[k]));
        diff = std::max(diff, std::abs(v[k] - b.atoms.at(id)[k]));
      }
    if (scale > 0) m = std::max(m, diff / scale);
  }
  return m;
}

}  // namespace rheo::test
