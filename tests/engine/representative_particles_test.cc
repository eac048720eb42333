#include "engine/adjust/representative_particles.h"

#include <gtest/gtest.h>

#include "engine/adjust/seed_materials.h"

namespace sorter::engine {
namespace {

TEST(RepresentativeParticles, EnvelopeIsTheSeedsExtremeCombinationsOfMassAndArea) {
  // Seed §5.1.1: six masses, each with the material's maximum and minimum projection area.
  for (const MaterialSpec& m : SeedMaterials()) {
    ASSERT_EQ(m.pairing, RepresentativePairing::kEnvelope) << m.name;
    const auto reps = RepresentativeParticles(m);
    ASSERT_EQ(reps.size(), 6u) << m.name;
    EXPECT_EQ(FlightParticles(reps).size(), 12u);
    EXPECT_DOUBLE_EQ(reps.front().mass, m.mass_min);
    EXPECT_NEAR(reps.back().mass, m.mass_max, 1e-15);
    for (size_t i = 0; i < reps.size(); ++i) {
      EXPECT_EQ(reps[i].projection_area_min, m.projection_area_min);
      EXPECT_EQ(reps[i].projection_area_max, m.projection_area_max);
      if (i > 0) {
        EXPECT_NEAR(reps[i].mass / reps[i - 1].mass, reps[1].mass / reps[0].mass, 1e-12);  // log-spaced
      }
    }
  }
}

TEST(RepresentativeParticles, PhysicalPairingTwelvePerSeedMaterialSpanningTab3) {
  for (MaterialSpec m : SeedMaterials()) {
    m.pairing = RepresentativePairing::kPhysical;
    const auto reps = RepresentativeParticles(m);
    ASSERT_EQ(reps.size(), 6u) << m.name;
    EXPECT_EQ(FlightParticles(reps).size(), 12u);
    EXPECT_DOUBLE_EQ(reps.front().mass, m.mass_min);
    EXPECT_NEAR(reps.back().mass, m.mass_max, 1e-15);
    // The table's area extremes belong to the lightest and the heaviest particle.
    EXPECT_DOUBLE_EQ(reps.front().projection_area_min, m.projection_area_min);
    EXPECT_NEAR(reps.back().projection_area_max, m.projection_area_max, 1e-18);
    for (size_t i = 0; i < reps.size(); ++i) {
      EXPECT_GE(reps[i].projection_area_min, m.projection_area_min);
      EXPECT_LE(reps[i].projection_area_max, m.projection_area_max);
      EXPECT_LT(reps[i].projection_area_min, reps[i].projection_area_max);
      if (i > 0) {
        EXPECT_GT(reps[i].mass, reps[i - 1].mass);
        EXPECT_GE(reps[i].projection_area_max, reps[i - 1].projection_area_max);
      }
    }
    // No unphysical pairing of the heaviest mass with the smallest area.
    EXPECT_GT(reps.back().projection_area_min, 2.0 * m.projection_area_min);
  }
}

TEST(RepresentativeParticles, ExplicitListWins) {
  MaterialSpec m = SeedMaterials()[0];
  m.representatives = {{1e-4, 2e-5, 3e-5}};
  const auto reps = RepresentativeParticles(m);
  ASSERT_EQ(reps.size(), 1u);
  EXPECT_EQ(reps[0].mass, 1e-4);
}

TEST(ParticleVelocity, InterpolatesTheTransportCurveAndClampsAtItsEnds) {
  MaterialSpec m;
  EXPECT_EQ(ParticleVelocity(m, 1.7), 1.7);  // no curve: with the belt
  m.particle_velocity_curve = {{1.0, 1.0}, {2.0, 1.8}, {3.0, 2.2}};
  EXPECT_NEAR(ParticleVelocity(m, 1.5), 1.4, 1e-15);
  EXPECT_NEAR(ParticleVelocity(m, 2.5), 2.0, 1e-15);
  EXPECT_EQ(ParticleVelocity(m, 0.5), 1.0);
  EXPECT_EQ(ParticleVelocity(m, 9.0), 2.2);
}

}  // namespace
}  // namespace sorter::engine
