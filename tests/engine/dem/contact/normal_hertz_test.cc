// The Hertz-Mindlin sub-models (normal_hertz.h, tangential_coulomb.h) against hand values
// and the closed forms of the scaled contact. The integrated collisions are in
// collision_test.cc.
#include "engine/dem/contact/normal_hertz.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/dem/contact/contact_model_registry.h"
#include "engine/dem/contact/tangential_coulomb.h"

namespace sorter::engine {
namespace {

// Elastic scaled contact: x_max = (5/4)^(2/5) from the energy 1/2 x'^2 + 2/5 x^(5/2) = 1/2,
// and T = 2 int_0^x_max dx / sqrt(1 - 4/5 x^(5/2)) = 3.2180654597 (quadrature, 1e-10).
// Tolerance 1e-6: the RK4 step and the end's interpolation are far below it.
TEST(HertzScaledContact, ElasticMatchesTheEnergyIntegral) {
  const HertzScaledContact c = HertzCutContact(0.0);
  EXPECT_NEAR(c.restitution, 1.0, 1e-6);
  EXPECT_NEAR(c.max_overlap, std::pow(1.25, 0.4), 1e-6);
  EXPECT_NEAR(c.duration, 3.2180654597, 1e-6);
}

TEST(HertzScaledContact, CorFallsWithDampingAndTheCorrectedInverseIsExact) {
  double last = 1.0;
  for (double eta : {0.1, 0.3, 1.0, 3.0}) {
    const double e = HertzCutContact(eta).restitution;
    EXPECT_LT(e, last) << "eta " << eta;
    last = e;
  }
  for (double e : {0.05, 0.1, 0.3, 0.5, 0.8, 0.95, 1.0}) {
    EXPECT_NEAR(HertzCutContact(CorrectedHertzDamping(e)).restitution, e, 1e-8) << "e = " << e;
  }
}

// EDEM's manual: beta = ln e / sqrt(ln^2 e + pi^2), eta = -2 sqrt(5/6) beta. By hand for
// e = 0.5: ln 0.5 = -0.693147, sqrt(0.480453 + 9.869604) = 3.217152, beta = -0.215454,
// eta = 2 * 0.912871 * 0.215454 = 0.393363.
TEST(HertzDamping, EdemEtaByHand) {
  EXPECT_NEAR(EdemHertzDamping(0.5), 0.393363, 1e-6);
  EXPECT_NEAR(EdemHertzDamping(1.0), 0.0, 1e-15);
}

// Like materials E = 1e8 Pa, nu = 0.25: E* = E / (2 (1 - nu^2)) = 5.3333e7 Pa,
// G* = E / (4 (2 - nu)(1 + nu)) = 1.142857e7 Pa; a steel (2.1e11, 0.3) wall against it:
// 1/E* = 0.9375/1e8 + 0.91/2.1e11.
TEST(HertzModuli, EffectiveModuliByHand) {
  EXPECT_NEAR(EffectiveYoungModulus(1e8, 0.25, 1e8, 0.25), 1e8 / 1.875, 1.0);
  EXPECT_NEAR(EffectiveShearModulus(1e8, 0.25, 1e8, 0.25), 1e8 / 8.75, 1.0);
  EXPECT_NEAR(EffectiveYoungModulus(1e8, 0.25, 2.1e11, 0.3), 1.0 / (0.9375 / 1e8 + 0.91 / 2.1e11), 1e-3);
}

ContactGeometry Geometry(double delta, double v_n) {
  ContactGeometry g;
  g.n = Eigen::Vector3d::UnitZ();
  g.delta = delta;
  g.v_n = v_n;
  g.v_rel = v_n * g.n;
  g.m_eff = 2e-3;
  g.r_eff = 4e-3;
  g.dt = 1e-5;
  return g;
}

PairCoefficients Prepared(const NormalModel& normal, double e) {
  PairCoefficients c;
  c.params.restitution = e;
  c.params.effective_young_modulus = EffectiveYoungModulus(1e8, 0.25, 1e8, 0.25);
  c.params.effective_shear_modulus = EffectiveShearModulus(1e8, 0.25, 1e8, 0.25);
  c.params.sliding_friction = 0.5;
  EXPECT_TRUE(normal.Prepare(&c).ok());
  return c;
}

// delta = 1e-4 m, R* = 4e-3 m: sqrt(R* delta) = 6.32456e-4 m; S_n = 2 E* a = 67461.92 N/m;
// elastic force 2/3 S_n delta = 4.497462 N; approaching at 0.2 m/s with eta = 0.393364
// (e = 0.5, edem) adds eta sqrt(S_n m*) 0.2 = 0.393364 * 11.61567 * 0.2 = 0.913837 N.
TEST(HertzMindlinNormal, ForceAndStiffnessByHand) {
  const HertzMindlinNormal normal(HertzDamping::kEdem);
  const PairCoefficients c = Prepared(normal, 0.5);
  const NormalResult at_rest = normal.Compute(Geometry(1e-4, 0.0), c);
  EXPECT_NEAR(at_rest.k_n, 67461.92, 0.01);
  EXPECT_NEAR(at_rest.force, 4.497462, 1e-6);
  const NormalResult approaching = normal.Compute(Geometry(1e-4, -0.2), c);
  EXPECT_NEAR(approaching.force - at_rest.force, 0.913837, 1e-5);
  // Separating fast: the damping would pull; the force is cut at zero.
  EXPECT_EQ(normal.Compute(Geometry(1e-4, 5.0), c).force, 0.0);
}

// Mindlin: S_t = 8 G* sqrt(R* delta); for like materials S_t / S_n = 2 (1 - nu)/(2 - nu),
// the ratio of the linear law. One step of sliding-free shear: F_t = -S_t v_t dt - gamma_t v_t.
TEST(MindlinNoSlipTangential, StiffnessRatioAndOneStepByHand) {
  const HertzMindlinNormal normal(HertzDamping::kCorrected);
  const MindlinNoSlipTangential tangential;
  const PairCoefficients c = Prepared(normal, 0.5);
  ContactGeometry g = Geometry(1e-4, 0.0);
  g.v_t = Eigen::Vector3d(1e-3, 0.0, 0.0);
  g.v_rel = g.v_t;
  const NormalResult n = normal.Compute(g, c);
  ContactState state;
  const TangentialResult t = tangential.Compute(g, c, n, &state);
  EXPECT_NEAR(t.k_t / n.k_n, TangentialStiffnessRatio(0.25), 1e-12);
  const double gamma_t = c.hertz_damping * std::sqrt(t.k_t * g.m_eff);
  EXPECT_NEAR(t.force.x(), -t.k_t * 1e-3 * 1e-5 - gamma_t * 1e-3, 1e-12);
  EXPECT_FALSE(t.sliding);
  EXPECT_NEAR(state.xi.x(), 1e-8, 1e-20);
}

TEST(HertzMindlinRegistry, NamesVariantsAndRefusesMindlinWithoutHertz) {
  ContactModelNames names;
  names.normal = "hertz_mindlin";
  names.tangential = "mindlin_no_slip";
  ContactLaw law;
  ASSERT_TRUE(MakeContactLaw(names, &law).ok());
  EXPECT_EQ(law.normal().name(), "hertz_mindlin");
  EXPECT_EQ(NormalModelVariants("hertz_mindlin"), (std::vector<std::string>{"corrected", "edem"}));
  names.normal = "linear_spring_dashpot";
  const EngineError e = MakeContactLaw(names, &law);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("needs the normal model \"hertz_mindlin\""), std::string::npos) << e.message;
}

TEST(HertzMindlinNormal, RefusesAMissingYoungsModulus) {
  const HertzMindlinNormal normal(HertzDamping::kCorrected);
  PairCoefficients c;
  c.params.restitution = 0.5;
  const EngineError e = normal.Prepare(&c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("Young's modulus"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace sorter::engine
