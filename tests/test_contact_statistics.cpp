// Contact statistics of a shear run from the contact columns of its log.
#include <gtest/gtest.h>

#include "run/log_parser.h"
#include "run/run_summary.h"

namespace rheo {
namespace {

LammpsSettings settings_with(std::int64_t n_large, std::int64_t n_small) {
  LammpsSettings s;
  s.n_large = n_large;
  s.n_small = n_small;
  return s;
}

TEST(ContactStatistics, SecondHalfOfTheRunWeightedByContacts) {
  // Rows 3 and 4 are the second half: overlaps 0.03 + 0.05 over 10 + 10 pairs.
  const char* log =
      "Step Time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6] c_contacts[1] "
      "c_contacts[2]\n"
      "0 0 1 1 1 -1 0 0 0.5 1\n"
      "10 1 1 1 1 -1 0 0 0.5 1\n"
      "20 2 1 1 1 -1 0 0 0.03 10\n"
      "30 3 1 1 1 -1 0 0 0.05 10\n"
      "Loop time of 1 on 1 procs for 30 steps with 200 atoms\n";
  const auto stats = contact_statistics(parse_lammps_log(log), settings_with(100, 100));
  ASSERT_TRUE(stats.mean_overlap_over_a && stats.contact_number);
  EXPECT_DOUBLE_EQ(*stats.mean_overlap_over_a, 0.08 / 20);
  EXPECT_DOUBLE_EQ(*stats.contact_number, 2 * 10.0 / 200);  // Z = 2 pairs / N
}

TEST(ContactStatistics, NoContactsMeansZeroOverlap) {
  const char* log =
      "Step Time c_contacts[1] c_contacts[2]\n0 0 0 0\n10 1 0 0\n"
      "Loop time of 1 on 1 procs for 10 steps with 20 atoms\n";
  const auto stats = contact_statistics(parse_lammps_log(log), settings_with(10, 10));
  EXPECT_DOUBLE_EQ(stats.mean_overlap_over_a.value(), 0.0);
  EXPECT_DOUBLE_EQ(stats.contact_number.value(), 0.0);
}

TEST(ContactStatistics, AbsentWithoutTheColumns) {
  const char* log = "Step Time c_str[1]\n0 0 1\n10 1 1\n"
                    "Loop time of 1 on 1 procs for 10 steps with 20 atoms\n";
  const auto stats = contact_statistics(parse_lammps_log(log), settings_with(10, 10));
  EXPECT_FALSE(stats.mean_overlap_over_a);
  EXPECT_FALSE(stats.contact_number);
}

}  // namespace
}  // namespace rheo
