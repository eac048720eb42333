// The registry maps job-spec names to sub-models; unknown names are user errors that list
// the allowed names.
#include "engine/dem/contact/contact_model_registry.h"

#include <gtest/gtest.h>

#include "engine/dem/contact/normal_linear.h"

namespace sorter::engine {
namespace {

TEST(ContactModelRegistry, KnownNamesGiveModels) {
  std::unique_ptr<NormalModel> n;
  ASSERT_TRUE(MakeNormalModel("linear_spring_dashpot", "uncorrected", &n).ok());
  EXPECT_EQ(n->name(), "linear_spring_dashpot");
  EXPECT_EQ(static_cast<const LinearSpringDashpotNormal&>(*n).convention(), NormalConvention::kUncorrected);
  ASSERT_TRUE(MakeNormalModel("linear_spring_dashpot", "", &n).ok());
  EXPECT_EQ(static_cast<const LinearSpringDashpotNormal&>(*n).convention(), NormalConvention::kCorrected);
  std::unique_ptr<TangentialModel> t;
  ASSERT_TRUE(MakeTangentialModel("coulomb_spring", &t).ok());
  EXPECT_EQ(t->name(), "coulomb_spring");
  for (const char* name : {"constant_torque", "elastic_plastic", "none"}) {
    std::unique_ptr<RollingModel> r;
    ASSERT_TRUE(MakeRollingModel(name, &r).ok()) << name;
    EXPECT_EQ(r->name(), name);
  }
}

TEST(ContactModelRegistry, DefaultLawIsCorrectedSeedModel) {
  ContactLaw law;
  ASSERT_TRUE(MakeContactLaw(DefaultContactModelNames(), &law).ok());
  EXPECT_EQ(law.normal().name(), "linear_spring_dashpot");
  EXPECT_EQ(static_cast<const LinearSpringDashpotNormal&>(law.normal()).convention(),
            NormalConvention::kCorrected);
  EXPECT_EQ(law.tangential().name(), "coulomb_spring");
  EXPECT_EQ(law.rolling().name(), "constant_torque");
}

TEST(ContactModelRegistry, UnknownNameListsAllowedNames) {
  std::unique_ptr<RollingModel> r;
  const EngineError e = MakeRollingModel("hertz_rolling", &r);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_EQ(r, nullptr);
  for (const char* name : {"hertz_rolling", "constant_torque", "elastic_plastic", "none"}) {
    EXPECT_NE(e.message.find(name), std::string::npos) << e.message;
  }
  std::unique_ptr<NormalModel> n;
  const EngineError en = MakeNormalModel("hertz", "", &n);
  EXPECT_EQ(en.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(en.message.find("linear_spring_dashpot"), std::string::npos) << en.message;
  std::unique_ptr<TangentialModel> t;
  const EngineError et = MakeTangentialModel("mindlin", &t);
  EXPECT_NE(et.message.find("coulomb_spring"), std::string::npos) << et.message;
}

TEST(ContactModelRegistry, UnknownVariantListsAllowedVariants) {
  std::unique_ptr<NormalModel> n;
  const EngineError e = MakeNormalModel("linear_spring_dashpot", "halfway", &n);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("corrected"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("uncorrected"), std::string::npos) << e.message;
}

TEST(ContactModelRegistry, PrepareRejectsBadParameters) {
  ContactLaw law;
  ASSERT_TRUE(MakeContactLaw(DefaultContactModelNames(), &law).ok());
  ContactPairParams p;
  p.restitution = 0.0;
  PairCoefficients c;
  const EngineError e = law.Prepare(p, &c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("restitution"), std::string::npos);
}

TEST(ContactLaw, ForcesAndTorquesAreEqualAndOpposite) {
  ContactLaw law;
  ASSERT_TRUE(MakeContactLaw(DefaultContactModelNames(), &law).ok());
  ContactPairParams p;
  p.rolling_friction = 0.02;
  PairCoefficients c;
  ASSERT_TRUE(law.Prepare(p, &c).ok());
  ContactSide i, j;
  i.radius = 5e-3;
  j.radius = 4e-3;
  i.mass = 1e-3;
  j.mass = 2e-3;
  i.inertia = 1e-8;
  j.inertia = 2e-8;
  i.centre = Eigen::Vector3d(0.0, 0.0, 8.9e-3);
  i.com = i.centre + Eigen::Vector3d(1e-3, 0.0, 0.0);  // a clump: com off the sphere centre
  i.velocity = Eigen::Vector3d(0.1, 0.0, -0.2);
  i.omega = Eigen::Vector3d(1.0, 2.0, 3.0);
  ContactState s;
  const std::optional<ContactForces> f = law.ComputeSphereSphere(i, j, 1e-5, c, &s);
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE((f->force_i + f->force_j).isZero(1e-15));
  // Total angular momentum change about the origin vanishes.
  const Eigen::Vector3d l = i.com.cross(f->force_i) + f->torque_i + j.com.cross(f->force_j) + f->torque_j;
  EXPECT_TRUE(l.isZero(1e-15)) << l.transpose();
}

}  // namespace
}  // namespace sorter::engine
