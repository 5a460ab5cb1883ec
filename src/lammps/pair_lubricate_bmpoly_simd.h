/* ----------------------------------------------------------------------
   pair_style lubricate/bmpoly with vector loops: PairLubricateBmpolyAvx2 (four close pairs
   or atoms per register, on CPUs with AVX2 and FMA) and PairLubricateBmpolyAvx512 (eight,
   with AVX-512 F, DQ and VL). They override the reference style's loops over the close
   pairs, the close list's filter and the drag, doing whole groups of lanes and leaving the
   rest to the reference loops, with the same numbers bit for bit.
   create_pair_lubricate_bmpoly picks the variant for the CPU (the one dispatch).
------------------------------------------------------------------------- */

#ifndef RHEO_PAIR_LUBRICATE_BMPOLY_SIMD_H
#define RHEO_PAIR_LUBRICATE_BMPOLY_SIMD_H

#include <vector>

#include "lammps/pair_lubricate_bmpoly.h"

namespace LAMMPS_NS {

// The style's creator (registered by rheo::register_styles): the variant for this CPU.
Pair *create_pair_lubricate_bmpoly(LAMMPS *lmp);

#if defined(RHEO_LUBRICATION_LANES)
class PairLubricateBmpolyAvx2 : public PairLubricateBmpoly {
 public:
  explicit PairLubricateBmpolyAvx2(LAMMPS *);
  void init_style() override;

 protected:
  int close_pairs_in_lanes(int c0) override;
  int filter_in_lanes(int &nclose, const double *reach_sq) override;
  int drag_in_lanes(int i0, const DragFlow &flow, bool measure_displacement,
                    rheo::lubrication::Vec3 &largest_sq) override;

  // type_prefactors_ and type_reach_sq_ as the groups of one type pair read them: for
  // type pair k the ten prefactors and then reach_sq, each repeated splat_width times,
  // from type_splat_[(k * splat_fields + field) * splat_width] (a load of as many lanes,
  // which the products take as a memory operand, instead of a load and a broadcast).
  static constexpr int splat_fields = 11, splat_width = 8;
  std::vector<double> type_splat_;

  // What the close-pair loops read and write, taken once per call rather than from the
  // members in every group: with no energy or virial to tally (tally = false) the loops
  // call nothing, and these stay in registers.
  struct CloseArrays {
    const Candidate *close;
    const rheo::lubrication::PairPrefactors *prefactors;
    const double *reach_sq;
    const double *splat;    // type_splat_
    const double *x, *v, *omega;
    double *f, *torque;
    rheo::lubrication::Settings settings;
  };
  CloseArrays close_arrays() const;
  // One group of close pairs in three parts: the geometry (square root, 1/r), false if no
  // lane is within reach; the resistances (1/h, log), zero for lanes out of reach; then
  // the loads. close_pairs_in_blocks runs each of the first two over a block of groups
  // before the next, so that the dependency chains of different groups overlap.
  template <class R> struct CloseStage {
    rheo::lubrication::PairResistanceT<R> resistance;
    rheo::lubrication::Vec3T<R> n;
    R gap;
    R within;    // all bits set in the lanes within reach
  };
  template <class R, bool one_type_pair>
  bool close_pair_geometry(const CloseArrays &a, int c, CloseStage<R> &s) const;
  template <class R, bool one_type_pair>
  void close_pair_resistances(const CloseArrays &a, int c, CloseStage<R> &s) const;
  // tally: energy (contact statistics) or virial asked for on this step.
  template <class R, bool tally>
  void close_pair_apply(const CloseArrays &a, int c, const CloseStage<R> &s);
  template <class R, bool tally> int close_pairs_in_blocks(int c0, int nclose);
  // The drag for consecutive atoms as whole rows, Lanes<R>::count at a time; returns the end.
  template <class R, bool measure_displacement, bool xy_shear>
  int drag_rows(int i0, const DragFlow &flow, rheo::lubrication::Vec3 &largest_sq);

  // The loops compiled for AVX2 and FMA.
  int close_pairs_avx2(int c0, int nclose);
  int filter_avx2(int &nclose, const double *reach_sq);
  template <bool measure_displacement>
  int drag_avx2(int i0, const DragFlow &flow, rheo::lubrication::Vec3 &largest_sq);
};
#endif

#if defined(RHEO_LUBRICATION_LANES8)
// Eight lanes first, then PairLubricateBmpolyAvx2's four (the close list is padded to
// whole groups of eight; the drag's last atoms), then the reference loops.
class PairLubricateBmpolyAvx512 : public PairLubricateBmpolyAvx2 {
 public:
  explicit PairLubricateBmpolyAvx512(LAMMPS *);

 protected:
  int close_pairs_in_lanes(int c0) override;
  int drag_in_lanes(int i0, const DragFlow &flow, bool measure_displacement,
                    rheo::lubrication::Vec3 &largest_sq) override;

  // The loops compiled for AVX-512 F, DQ and VL.
  int close_pairs_avx512(int c0, int nclose);
  template <bool measure_displacement>
  int drag_avx512(int i0, const DragFlow &flow, rheo::lubrication::Vec3 &largest_sq);
};
#endif

}    // namespace LAMMPS_NS

#endif
