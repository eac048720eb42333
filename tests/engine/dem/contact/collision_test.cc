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
#include <vector>

#include "engine/dem/contact/contact_model_registry.h"
#include "engine/dem/contact/normal_hertz.h"
#include "engine/dem/contact/normal_linear.h"

namespace sorter::engine {
namespace {

constexpr double kTc = 5e-4;       // s, the seed's contact time
constexpr double kRadius = 5e-3;   // m
constexpr double kV0 = 1.0;        // m/s, closing speed

struct Measured {
  double cor = 0.0;
  double duration = 0.0;
  double max_overlap = 0.0;  // m
};

ContactLaw MakeLaw(const char* variant, const char* normal = "linear_spring_dashpot") {
  ContactModelNames names;
  names.normal = normal;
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
// m_j = 0 means a wall. The contact begins `onset` of a step after a whole step. A Hertz
// law takes the pair's E* (Pa); its contact lasts about kTc at 1 m/s for the E* used below.
Measured HeadOn(const ContactLaw& law, double e, double m_i, double m_j, double steps_per_tc,
                double onset, double v0 = kV0, double e_star = 0.0) {
  ContactPairParams p;
  p.restitution = e;
  p.contact_time = kTc;
  p.sliding_friction = 0.0;
  p.effective_young_modulus = e_star;
  PairCoefficients c;
  EXPECT_TRUE(law.Prepare(p, &c).ok());
  const double dt = kTc / steps_per_tc;
  const bool wall = m_j == 0.0;
  // Velocities so that the closing speed is kV0 (centre-of-mass frame for a pair).
  const double vi = wall ? -v0 : -v0 * m_j / (m_i + m_j);
  const double vj = wall ? 0.0 : v0 * m_i / (m_i + m_j);
  const double gap = v0 * dt * (10.0 + onset);
  ContactSide i = Sphere((wall ? kRadius : 2.0 * kRadius) + gap, vi, m_i);
  ContactSide j = Sphere(0.0, vj, wall ? 1.0 : m_j);
  ContactWall w;
  w.normal = Eigen::Vector3d::UnitX();

  ContactState state;
  Eigen::Vector3d fi = Eigen::Vector3d::Zero();
  int force_steps = 0;
  bool touched = false;
  double max_overlap = 0.0;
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
    if (f) max_overlap = std::max(max_overlap, (wall ? kRadius : 2.0 * kRadius) - (i.centre - j.centre).norm());
    if (f && f->normal.force > 0.0) {
      ++force_steps;
      touched = true;
    }
    i.velocity += 0.5 * dt / m_i * fi;
    if (!wall) j.velocity -= 0.5 * dt / m_j * fi;
    if (touched && !f) break;  // separated: no overlap any more
  }
  const double v_sep = i.velocity.x() - (wall ? 0.0 : j.velocity.x());
  return {v_sep / v0, force_steps * dt, max_overlap};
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

// Hertz-Mindlin (normal_hertz.h) against Hertz's theory of the elastic impact (Johnson,
// Contact Mechanics, §11.4): delta_max = (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5) and
// t_c = 2.9433 delta_max / v0, so t_c ~ v0^(-1/5). The pair's E* = 3.5e7 Pa makes the contact
// last about kTc at 1 m/s, so 1000 steps per kTc are >= 630 steps per contact at 10 m/s:
// the same 0.5 % tolerance as the linear law (onset and dashpot lag, both O(dt/t_c)).
constexpr double kEStar = 3.5e7;  // Pa

double HertzMaxOverlap(double m_star, double r_star, double v0) {
  return std::pow(15.0 * m_star * v0 * v0 / (16.0 * kEStar * std::sqrt(r_star)), 0.4);
}

TEST(HertzCollision, ElasticContactTimeAndOverlapFollowHertzAndScaleAsVToTheMinusOneFifth) {
  const ContactLaw law = MakeLaw("corrected", "hertz_mindlin");
  const double mi = Mass(), mj = 2.0 * Mass();
  std::vector<double> log_v, log_t;
  for (double v0 : {0.1, 1.0, 10.0}) {
    for (bool wall : {false, true}) {
      const double m_star = wall ? mi : mi * mj / (mi + mj), r_star = wall ? kRadius : 0.5 * kRadius;
      const Measured r = HeadOn(law, 1.0, mi, wall ? 0.0 : mj, 1000.0, 0.37, v0, kEStar);
      const double d_max = HertzMaxOverlap(m_star, r_star, v0);
      EXPECT_NEAR(r.cor, 1.0, 5e-3) << "v0 " << v0 << (wall ? " wall" : " pair");
      EXPECT_NEAR(r.max_overlap / d_max, 1.0, 5e-3) << "v0 " << v0 << (wall ? " wall" : " pair");
      EXPECT_NEAR(r.duration / (2.9433 * d_max / v0), 1.0, 5e-3) << "v0 " << v0 << (wall ? " wall" : " pair");
      if (!wall) {
        log_v.push_back(std::log(v0));
        log_t.push_back(std::log(r.duration));
      }
    }
  }
  // The exponent from the two decades: -1/5 within 0.005 (a 0.5 % error at each end moves
  // the slope by at most 0.01 / ln 100 = 0.002).
  const double slope = (log_t.back() - log_t.front()) / (log_v.back() - log_v.front());
  EXPECT_NEAR(slope, -0.2, 5e-3);
}

TEST(HertzCollision, CorrectedDampingGivesTheRequestedCorAtEverySpeed) {
  const ContactLaw law = MakeLaw("corrected", "hertz_mindlin");
  for (double e : {0.1, 0.5, 0.9}) {
    for (double v0 : {0.1, 1.0, 10.0}) {
      for (bool wall : {false, true}) {
        const Measured r = HeadOn(law, e, Mass(), wall ? 0.0 : 2.0 * Mass(), 1000.0, 0.5, v0, kEStar);
        EXPECT_NEAR(r.cor / e, 1.0, 5e-3) << "e = " << e << " v0 " << v0 << (wall ? " wall" : " pair");
      }
    }
  }
}

// EDEM's damping does not return the COR it is given once the force is cut at zero; the
// COR it does give is the scaled contact's (normal_hertz.h), and it is the same at every
// speed (Tsuji's delta^1/4 damping). Both checked; the table printed for the docs.
TEST(HertzCollision, EdemDampingGivesTheScaledContactsCorAtEverySpeed) {
  const ContactLaw law = MakeLaw("edem", "hertz_mindlin");
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const double expected = HertzCutContact(EdemHertzDamping(e)).restitution;
    std::printf("[ edem     ] requested e = %.2f gives %.4f\n", e, expected);
    for (double v0 : {0.1, 1.0, 10.0}) {
      const Measured r = HeadOn(law, e, Mass(), 2.0 * Mass(), 1000.0, 0.5, v0, kEStar);
      EXPECT_NEAR(r.cor / expected, 1.0, 5e-3) << "e = " << e << " v0 " << v0;
    }
  }
}

}  // namespace
}  // namespace sorter::engine
