/* ----------------------------------------------------------------------
   pair_style cohesion: a short-range adhesion between two spheres, a constant attractive
   force along the line of centres while their surface gap is below a range (docs/physics.md,
   "Adhesion: pair_style cohesion"). Meant to be overlaid on the contacts and lubrication:

     pair_style hybrid/overlay granular lubricate/bmpoly ... cohesion a
     pair_coeff * * cohesion F_a h_a

     a   = reference radius (> 0): F_a is the force between two spheres of radius a
     F_a = force scale (>= 0), h_a = range, a surface gap (> 0)

   Between spheres i, j of radii a_i, a_j at centre distance r, gap h = r - a_i - a_j:
     F = F_a * 2 a_i a_j / ((a_i + a_j) a)   attractive, for h < h_a (touching pairs, h < 0,
                                             included); zero for h >= h_a
   i.e. F_a scaled by the pair's reduced radius (Derjaguin: the force of two spheres at
   contact is 2 pi a_ij W, W the adhesion energy per area), the repulsion model's
   convention. Energy E = F (h - h_a) for h < h_a (continuous, zero at h_a). Types I != J
   not given mix geometrically. Cutoff per type pair: the largest radii of the two types
   plus h_a (pair granular's cutoff plus the range).

   `compute ID all pair cohesion` gives, on energy steps (summed over ranks):
     [1] cohesive bonds (pairs with h < h_a).
   Coefficients and a are written to restart files (pair_style cohesion alone: hybrid
   restart files keep no sub-style coefficients).
------------------------------------------------------------------------- */

#ifndef RHEO_PAIR_COHESION_H
#define RHEO_PAIR_COHESION_H

#include "pair.h"

namespace LAMMPS_NS {

class PairCohesion : public Pair {
 public:
  explicit PairCohesion(class LAMMPS *);
  ~PairCohesion() override;
  static Pair *creator(class LAMMPS *lmp) { return new PairCohesion(lmp); }

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;

 protected:
  enum Coefficient { F_A, H_A, NCOEFF };
  double ***coeffs = nullptr;    // [I][J][Coefficient]
  double *maxrad = nullptr;      // per type, largest radius over all atoms (for the cutoff)
  double a_ref = 0.0;            // reference radius of the force scale

  void allocate();
  double largest_range() const;
};

}    // namespace LAMMPS_NS

#endif
