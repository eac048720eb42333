// Rolling resistance: the stabilised constant torque never reverses the spin and injects no
// energy; the elastic-plastic torque saturates at mu_r |F_n| R_r.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/dem/contact/contact_model_registry.h"
#include "engine/dem/contact/rolling_constant_torque.h"
#include "engine/dem/contact/rolling_elastic_plastic.h"

namespace sorter::engine {
namespace {

constexpr double kR = 5e-3;
constexpr double kDt = 1e-5;  // the seed's step
constexpr double kG = 9.81;

struct Trace {
  bool sign_changed = false;
  bool energy_grew = false;
  double final_omega = 0.0;
  int stopped_at = -1;
};

// A sphere resting on a frictionless plane z = 0 under gravity, spinning about y at omega0.
// Velocity Verlet for translation and rotation (the engine's scheme).
Trace SpinDown(double omega0, int steps) {
  ContactModelNames names;
  names.rolling = "constant_torque";
  ContactLaw law;
  EXPECT_TRUE(MakeContactLaw(names, &law).ok());
  ContactPairParams p;
  p.restitution = 0.5;
  p.sliding_friction = 0.0;  // no tangential coupling: the rolling torque alone acts
  p.rolling_friction = 0.1;
  PairCoefficients c;
  EXPECT_TRUE(law.Prepare(p, &c).ok());
  const double m = 2000.0 * 4.0 / 3.0 * 3.141592653589793 * kR * kR * kR;
  const double inertia = 0.4 * m * kR * kR;
  ContactSide s;
  s.radius = kR;
  s.mass = m;
  s.inertia = inertia;
  // Static equilibrium overlap, k_n delta = m g.
  const double delta0 = m * kG / (m * c.k_n_per_mass);
  s.centre = s.com = Eigen::Vector3d(0.0, 0.0, kR - delta0);
  s.omega = Eigen::Vector3d(0.0, omega0, 0.0);
  const ContactWall wall;
  ContactState state;
  const Eigen::Vector3d gravity(0.0, 0.0, -kG * m);
  Eigen::Vector3d force = gravity, torque = Eigen::Vector3d::Zero();
  if (auto f = law.ComputeSphereWall(s, wall, kDt, c, &state)) {
    force += f->force_i;
    torque = f->torque_i;
  }
  auto energy = [&] { return 0.5 * m * s.velocity.squaredNorm() + 0.5 * inertia * s.omega.squaredNorm(); };
  double e_prev = energy();
  Trace t;
  for (int k = 0; k < steps; ++k) {
    s.velocity += 0.5 * kDt / m * force;
    s.omega += 0.5 * kDt / inertia * torque;
    s.centre += kDt * s.velocity;
    s.com = s.centre;
    force = gravity;
    torque.setZero();
    if (auto f = law.ComputeSphereWall(s, wall, kDt, c, &state)) {
      force += f->force_i;
      torque = f->torque_i;
    }
    s.velocity += 0.5 * kDt / m * force;
    s.omega += 0.5 * kDt / inertia * torque;
    if (omega0 > 0.0 ? s.omega.y() < 0.0 : s.omega.y() != 0.0) t.sign_changed = true;
    const double e = energy();
    // Round-off of the translational part at rest is ~1e-16 relative of the spin energy.
    if (e > e_prev * (1.0 + 1e-12) + 1e-20) t.energy_grew = true;
    e_prev = e;
    if (t.stopped_at < 0 && s.omega.y() == 0.0) t.stopped_at = k;
  }
  t.final_omega = s.omega.y();
  return t;
}

TEST(RollingConstantTorque, SpinningSphereStopsAndNeverReverses) {
  // Deceleration mu_r m g R / (0.4 m R^2) = 490 rad/s^2: 1 rad/s stops in ~204 steps.
  const Trace t = SpinDown(1.0, 1000);
  EXPECT_FALSE(t.sign_changed);
  EXPECT_FALSE(t.energy_grew);
  EXPECT_GT(t.stopped_at, 150);
  EXPECT_LT(t.stopped_at, 260);
  EXPECT_EQ(t.final_omega, 0.0);
}

TEST(RollingConstantTorque, SphereAtRestStaysAtRest) {
  const Trace t = SpinDown(0.0, 1000);
  EXPECT_FALSE(t.sign_changed);
  EXPECT_FALSE(t.energy_grew);
  EXPECT_EQ(t.final_omega, 0.0);
}

TEST(RollingConstantTorque, CapBringsSmallSpinToExactlyZero) {
  ContactGeometry g;
  g.omega_rel = Eigen::Vector3d(0.0, 1e-3, 0.0);
  g.r_eff = kR;
  g.inertia_eff = 1e-9;
  g.dt = kDt;
  PairCoefficients c;
  c.params.rolling_friction = 0.1;
  NormalResult n;
  n.force = 1.0;  // full torque 5e-4 N m, far above the stopping torque 1e-7 N m
  ContactState s;
  const Eigen::Vector3d torque = ConstantTorqueRolling().Compute(g, c, n, TangentialResult{}, &s);
  EXPECT_NEAR(torque.y(), -g.inertia_eff * 1e-3 / kDt, 1e-20);
  EXPECT_EQ(g.omega_rel.y() + torque.y() / g.inertia_eff * kDt, 0.0);
}

TEST(RollingElasticPlastic, SpringThenSaturatesAtPlasticLimit) {
  ContactGeometry g;
  g.n = Eigen::Vector3d::UnitZ();
  g.omega_rel = Eigen::Vector3d(0.0, 2.0, 0.5);  // the twist part (z) is ignored
  g.r_eff = kR;
  g.inertia_contact = 1e-8;
  g.dt = kDt;
  PairCoefficients c;
  c.params.rolling_friction = 0.05;
  c.params.rolling_damping_ratio = 0.3;
  NormalResult n;
  n.force = 2.0;
  n.k_n = 1e4;
  TangentialResult tr;
  tr.k_t = 8e3;
  const ElasticPlasticRolling model;
  ContactState s;
  // First step: elastic, spring torque -k_r omega_roll dt, plus damping.
  const double k_r = tr.k_t * kR * kR;
  Eigen::Vector3d t = model.Compute(g, c, n, tr, &s);
  EXPECT_NEAR(s.rolling_torque.y(), -k_r * 2.0 * kDt, 1e-18);
  const double c_r = 0.3 * 2.0 * std::sqrt(g.inertia_contact * k_r);
  EXPECT_NEAR(t.y(), -k_r * 2.0 * kDt - c_r * 2.0, 1e-15);
  EXPECT_EQ(t.z(), 0.0);
  // Keep rolling: the torque saturates at mu_r |F_n| R_r and damping switches off.
  const double m_max = 0.05 * 2.0 * kR;
  for (int k = 0; k < 100000; ++k) t = model.Compute(g, c, n, tr, &s);
  EXPECT_NEAR(t.norm(), m_max, 1e-12 * m_max);
  EXPECT_NEAR(t.y(), -m_max, 1e-12 * m_max);
}

}  // namespace
}  // namespace sorter::engine
