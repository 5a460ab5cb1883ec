// Quality flags: thresholds, and string names that are stored and must round-trip.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/quality_flags.h"

namespace rheo::analysis {
namespace {

TEST(QualityFlags, Thresholds) {
  SteadyStateEstimate ok, flat;
  flat.no_plateau = true;
  EXPECT_TRUE(quality_flags(ok, 0.005, 0.01, 0.05).empty());
  EXPECT_EQ(quality_flags(flat, std::nullopt, 0.01, 0.05), QualityFlags{QualityFlag::kNoPlateau});
  EXPECT_EQ(quality_flags(ok, 0.011, 0.01, 0.05), QualityFlags{QualityFlag::kSoftContacts});
  EXPECT_EQ(quality_flags(ok, 0.01, 0.01, 0.05), QualityFlags{});  // strictly above 1 %
  EXPECT_EQ(quality_flags(ok, std::nullopt, 0.2, 0.05), QualityFlags{QualityFlag::kInertia});
  EXPECT_EQ(quality_flags(ok, std::nullopt, 0.01, 0.12),
            QualityFlags{QualityFlag::kFewParticles});
  EXPECT_TRUE(quality_flags(ok, NAN, NAN, NAN).empty());  // unknown raises nothing
  SteadyStateEstimate uncertain, both;
  uncertain.error_uncertain = true;
  both.no_plateau = both.error_uncertain = true;
  EXPECT_EQ(quality_flags(uncertain, std::nullopt, 0.01, 0.05),
            QualityFlags{QualityFlag::kErrorUncertain});
  EXPECT_EQ(quality_flags(both, std::nullopt, 0.01, 0.05),
            (QualityFlags{QualityFlag::kNoPlateau, QualityFlag::kErrorUncertain}));
  EXPECT_EQ(quality_flags(flat, 0.02, 0.5, 0.2).size(), 4u);
  QualityThresholds strict;
  strict.max_stokes_number = 0.001;
  EXPECT_EQ(quality_flags(ok, std::nullopt, 0.01, 0.05, strict),
            QualityFlags{QualityFlag::kInertia});
}

TEST(QualityFlags, StableNamesRoundTrip) {
  // These strings are in databases: changing one is a schema change.
  EXPECT_EQ(to_string(QualityFlag::kNoPlateau), "no_plateau");
  EXPECT_EQ(to_string(QualityFlag::kSoftContacts), "soft_contacts");
  EXPECT_EQ(to_string(QualityFlag::kInertia), "inertia");
  EXPECT_EQ(to_string(QualityFlag::kFewParticles), "few_particles");
  const QualityFlags all = {QualityFlag::kFewParticles, QualityFlag::kNoPlateau,
                            QualityFlag::kInertia, QualityFlag::kSoftContacts};
  EXPECT_EQ(to_string(all), "no_plateau,soft_contacts,inertia,few_particles");
  EXPECT_EQ(parse_quality_flags(to_string(all)), all);
  EXPECT_EQ(parse_quality_flags(" inertia , no_plateau"),
            (QualityFlags{QualityFlag::kInertia, QualityFlag::kNoPlateau}));
  EXPECT_TRUE(parse_quality_flags("").empty());
  EXPECT_EQ(to_string(QualityFlags{}), "");
  EXPECT_THROW(parse_quality_flags("no_plateau,wobbly"), std::invalid_argument);
  EXPECT_FALSE(parse_quality_flag("NO_PLATEAU").has_value());
  EXPECT_EQ(to_string(QualityFlag::kErrorUncertain), "error_uncertain");
  EXPECT_EQ(to_string(QualityFlags{QualityFlag::kInertia, QualityFlag::kErrorUncertain,
                                   QualityFlag::kNoPlateau}),
            "no_plateau,error_uncertain,inertia");
  EXPECT_EQ(parse_quality_flags("error_uncertain"), QualityFlags{QualityFlag::kErrorUncertain});
}

TEST(QualityFlags, OnlyErrorUncertainStaysInTheFits) {
  EXPECT_FALSE(excludes_from_fits(QualityFlag::kErrorUncertain));
  for (QualityFlag f : {QualityFlag::kNoPlateau, QualityFlag::kSoftContacts,
                        QualityFlag::kInertia, QualityFlag::kFewParticles})
    EXPECT_TRUE(excludes_from_fits(f)) << to_string(f);
  EXPECT_EQ(fit_exclusion_flags({QualityFlag::kErrorUncertain, QualityFlag::kInertia}),
            QualityFlags{QualityFlag::kInertia});
  EXPECT_TRUE(fit_exclusion_flags({QualityFlag::kErrorUncertain}).empty());
}

}  // namespace
}  // namespace rheo::analysis
