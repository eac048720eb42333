// Integrated head-on collisions (PHYSICS.md §3, STYLE.md 13): two spheres, or a sphere and a
// wall, driven through the whole ContactLaw with velocity Verlet (the LAMMPS-style scheme
// the engine uses: half kick, drift, force, half kick). Measured COR = separation speed /
// approach speed, measured duration = number of steps with a positive normal force times dt.
//
// Tolerance 0.5 %: at 1000 steps per contact the onset within a step moves the duration by
// at most one step (0.1 %) and the half-step lag of the velocity in the dashpot is an
// O(dt/t_c) error of the same order; 0.5 % leaves margin over both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/dem/contact/contact_model_registry.h"
#include "engine/dem/contact/normal_linear.h"

namespace sorter::engine {
namespace {

constexpr double kTc = 5e-4;       // s, the seed's contact time
constexpr double kRadius = 5e-3;   // m
constexpr double kV0 = 1.0;        // m/s, closing speed

struct Measured {
  double cor = 0.0;
  double duration = 0.0;
};

ContactLaw MakeLaw(const char* variant) {
  ContactModelNames names;
  names.normal_variant = variant;
  names.rolling = "none";
  ContactLaw law;
  EXPECT_TRUE(MakeContactLaw(names, &law).ok());
  return law;
}

ContactSide Sphere(double x, double v, double m) {
  ContactSide s;
  s.centre = s.com = Eigen::Vector3d(x, 0.0, 0.0);
  s.velocity = Eigen::Vector3d(v, 0.0, 0.0);
  s.radius = kRadius;
  s.mass = m;
  s.inertia = 0.4 * m * kRadius * kRadius;
  return s;
}

// Head-on along x: i comes from +x towards j (or towards a wall at x = 0 with normal +x).
// m_j = 0 means a wall. The contact begins `onset` of a step after a whole step.
Measured HeadOn(const ContactLaw& law, double e, double m_i, double m_j, double steps_per_tc,
                double onset) {
  ContactPairParams p;
  p.restitution = e;
  p.contact_time = kTc;
  p.sliding_friction = 0.0;
  PairCoefficients c;
  EXPECT_TRUE(law.Prepare(p, &c).ok());
  const double dt = kTc / steps_per_tc;
  const bool wall = m_j == 0.0;
  // Velocities so that the closing speed is kV0 (centre-of-mass frame for a pair).
  const double vi = wall ? -kV0 : -kV0 * m_j / (m_i + m_j);
  const double vj = wall ? 0.0 : kV0 * m_i / (m_i + m_j);
  const double gap = kV0 * dt * (10.0 + onset);
  ContactSide i = Sphere((wall ? kRadius : 2.0 * kRadius) + gap, vi, m_i);
  ContactSide j = Sphere(0.0, vj, wall ? 1.0 : m_j);
  ContactWall w;
  w.normal = Eigen::Vector3d::UnitX();

  ContactState state;
  Eigen::Vector3d fi = Eigen::Vector3d::Zero();
  int force_steps = 0;
  bool touched = false;
  for (int step = 0; step < 100 * static_cast<int>(steps_per_tc); ++step) {
    i.velocity += 0.5 * dt / m_i * fi;
    if (!wall) j.velocity -= 0.5 * dt / m_j * fi;
    i.centre += dt * i.velocity;
    j.centre += dt * j.velocity;
    i.com = i.centre;
    j.com = j.centre;
    const std::optional<ContactForces> f =
        wall ? law.ComputeSphereWall(i, w, dt, c, &state) : law.ComputeSphereSphere(i, j, dt, c, &state);
    fi = f ? f->force_i : Eigen::Vector3d::Zero();
    if (f && f->normal.force > 0.0) {
      ++force_steps;
      touched = true;
    }
    i.velocity += 0.5 * dt / m_i * fi;
    if (!wall) j.velocity -= 0.5 * dt / m_j * fi;
    if (touched && !f) break;  // separated: no overlap any more
  }
  const double v_sep = i.velocity.x() - (wall ? 0.0 : j.velocity.x());
  return {v_sep / kV0, force_steps * dt};
}

double Mass(double density = 2000.0) { return density * 4.0 / 3.0 * 3.141592653589793 * kRadius * kRadius * kRadius; }

class CorrectedCollision : public ::testing::TestWithParam<double> {};

TEST_P(CorrectedCollision, PairMeasuresTheRequestedCorAndContactTime) {
  const double e = GetParam();
  const ContactLaw law = MakeLaw("corrected");
  // Unequal masses, so m* != m/2 is exercised.
  for (double onset : {0.0, 0.37, 0.81}) {
    const Measured r = HeadOn(law, e, Mass(), 2.0 * Mass(), 1000.0, onset);
    EXPECT_NEAR(r.cor / e, 1.0, 5e-3) << "e = " << e << " onset " << onset;
    EXPECT_NEAR(r.duration / kTc, 1.0, 5e-3) << "e = " << e << " onset " << onset;
  }
}

TEST_P(CorrectedCollision, WallMeasuresTheRequestedCorAndContactTime) {
  const double e = GetParam();
  const ContactLaw law = MakeLaw("corrected");
  const Measured r = HeadOn(law, e, Mass(), 0.0, 1000.0, 0.5);
  EXPECT_NEAR(r.cor / e, 1.0, 5e-3) << "e = " << e;
  EXPECT_NEAR(r.duration / kTc, 1.0, 5e-3) << "e = " << e;
}

INSTANTIATE_TEST_SUITE_P(Cor, CorrectedCollision, ::testing::Values(0.1, 0.5, 0.9));

class UncorrectedCollision : public ::testing::TestWithParam<double> {};

TEST_P(UncorrectedCollision, PairAndWallMatchTheCutClosedForm) {
  const double e = GetParam();
  const ContactLaw law = MakeLaw("uncorrected");
  const double mi = Mass(), mj = 3.0 * Mass();
  for (double m_eff : {mi * mj / (mi + mj), mi}) {
    const bool wall = m_eff == mi;
    const NormalSpringDashpot s = UncorrectedCoefficients(e, kTc, m_eff);
    const CutContact exact = ExactCutContact(s.k, s.gamma, m_eff);
    const Measured r = HeadOn(law, e, mi, wall ? 0.0 : mj, 1000.0, 0.5);
    EXPECT_NEAR(r.cor / exact.restitution, 1.0, 5e-3) << "e = " << e << (wall ? " wall" : " pair");
    EXPECT_NEAR(r.duration / exact.duration, 1.0, 5e-3) << "e = " << e << (wall ? " wall" : " pair");
  }
}

INSTANTIATE_TEST_SUITE_P(Cor, UncorrectedCollision, ::testing::Values(0.1, 0.3, 0.5, 0.9));

TEST(UncorrectedCollisionSeed, TargetPoint3MeasuresAboutPoint4) {
  const Measured r = HeadOn(MakeLaw("uncorrected"), 0.3, Mass(), Mass(), 1000.0, 0.0);
  EXPECT_NEAR(r.cor, 0.40, 0.01);
}

// Report, not a tight check: at the seed's 50 steps per contact the measured COR depends
// on where within a step the contact begins. Loose bound: within 10 % of the target.
TEST(CollisionAtSeedStep, SpreadOverOnsetFraction) {
  for (const char* variant : {"corrected", "uncorrected"}) {
    const ContactLaw law = MakeLaw(variant);
    for (double e : {0.1, 0.2, 0.5, 0.9}) {
      double lo = 1e9, hi = -1e9;
      for (int k = 0; k < 20; ++k) {
        const Measured r = HeadOn(law, e, Mass(), Mass(), 50.0, k / 20.0);
        lo = std::min(lo, r.cor);
        hi = std::max(hi, r.cor);
      }
      const NormalSpringDashpot s = std::string(variant) == "corrected"
                                        ? CorrectedCoefficients(e, kTc, 0.5 * Mass())
                                        : UncorrectedCoefficients(e, kTc, 0.5 * Mass());
      const double exact = ExactCutContact(s.k, s.gamma, 0.5 * Mass()).restitution;
      std::printf("[ spread   ] %-11s e=%.2f exact %.4f  50 steps/contact: %.4f .. %.4f\n", variant,
                  e, exact, lo, hi);
      EXPECT_GT(lo, 0.9 * exact);
      EXPECT_LT(hi, 1.1 * exact);
    }
  }
}

}  // namespace
}  // namespace sorter::engine
