#include "engine/dem/contact/contact_model_registry.h"

#include <array>

#include "engine/dem/contact/normal_hertz.h"
#include "engine/dem/contact/normal_linear.h"
#include "engine/dem/contact/rolling_constant_torque.h"
#include "engine/dem/contact/rolling_elastic_plastic.h"
#include "engine/dem/contact/tangential_coulomb.h"

namespace sorter::engine {
namespace {

// No rolling resistance: spheres roll freely (the "none" row).
class NoRolling final : public RollingModel {
 public:
  std::string_view name() const override { return "none"; }
  Eigen::Vector3d Compute(const ContactGeometry&, const PairCoefficients&, const NormalResult&,
                          const TangentialResult&, ContactState*) const override {
    return Eigen::Vector3d::Zero();
  }
};

struct NormalRow {
  std::string_view name;
  std::string_view variant;  // the first row of a name is its default variant
  std::unique_ptr<NormalModel> (*make)();
};
struct TangentialRow {
  std::string_view name;
  std::unique_ptr<TangentialModel> (*make)();
};
struct RollingRow {
  std::string_view name;
  std::unique_ptr<RollingModel> (*make)();
};

// The registry table.
const std::array<NormalRow, 4> kNormal = {{
    {"linear_spring_dashpot", "corrected",
     []() -> std::unique_ptr<NormalModel> {
       return std::make_unique<LinearSpringDashpotNormal>(NormalConvention::kCorrected);
     }},
    {"linear_spring_dashpot", "uncorrected",
     []() -> std::unique_ptr<NormalModel> {
       return std::make_unique<LinearSpringDashpotNormal>(NormalConvention::kUncorrected);
     }},
    {"hertz_mindlin", "corrected",
     []() -> std::unique_ptr<NormalModel> { return std::make_unique<HertzMindlinNormal>(HertzDamping::kCorrected); }},
    {"hertz_mindlin", "edem",
     []() -> std::unique_ptr<NormalModel> { return std::make_unique<HertzMindlinNormal>(HertzDamping::kEdem); }},
}};
const std::array<TangentialRow, 2> kTangential = {{
    {"coulomb_spring",
     []() -> std::unique_ptr<TangentialModel> { return std::make_unique<CoulombSpringTangential>(); }},
    {"mindlin_no_slip",
     []() -> std::unique_ptr<TangentialModel> { return std::make_unique<MindlinNoSlipTangential>(); }},
}};
const std::array<RollingRow, 3> kRolling = {{
    {"constant_torque",
     []() -> std::unique_ptr<RollingModel> { return std::make_unique<ConstantTorqueRolling>(); }},
    {"elastic_plastic",
     []() -> std::unique_ptr<RollingModel> { return std::make_unique<ElasticPlasticRolling>(); }},
    {"none", []() -> std::unique_ptr<RollingModel> { return std::make_unique<NoRolling>(); }},
}};

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "\"" : ", \"") + n + "\"";
  return s;
}

template <typename Rows>
std::vector<std::string> UniqueNames(const Rows& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) {
    if (out.empty() || out.back() != r.name) out.emplace_back(r.name);
  }
  return out;
}

template <typename Rows, typename Ptr>
EngineError MakeFromRows(const Rows& rows, std::string_view kind, std::string_view name, Ptr* out) {
  for (const auto& r : rows) {
    if (r.name == name) {
      *out = r.make();
      return EngineError::Ok();
    }
  }
  return EngineError::Invalid("unknown " + std::string(kind) + " contact model \"" +
                              std::string(name) + "\"; allowed: " + Join(UniqueNames(rows)));
}

}  // namespace

std::vector<std::string> NormalModelNames() { return UniqueNames(kNormal); }
std::vector<std::string> TangentialModelNames() { return UniqueNames(kTangential); }
std::vector<std::string> RollingModelNames() { return UniqueNames(kRolling); }

std::vector<std::string> NormalModelVariants(std::string_view normal_name) {
  std::vector<std::string> out;
  for (const NormalRow& r : kNormal) {
    if (r.name == normal_name) out.emplace_back(r.variant);
  }
  return out;
}

EngineError MakeNormalModel(std::string_view name, std::string_view variant,
                            std::unique_ptr<NormalModel>* out) {
  bool known_name = false;
  for (const NormalRow& r : kNormal) {
    if (r.name != name) continue;
    known_name = true;
    // An empty variant picks the name's first (default) row.
    if (variant.empty() || r.variant == variant) {
      *out = r.make();
      return EngineError::Ok();
    }
  }
  if (!known_name) {
    return EngineError::Invalid("unknown normal contact model \"" + std::string(name) +
                                "\"; allowed: " + Join(NormalModelNames()));
  }
  return EngineError::Invalid("unknown variant \"" + std::string(variant) + "\" of normal contact model \"" +
                              std::string(name) + "\"; allowed: " + Join(NormalModelVariants(name)));
}

EngineError MakeTangentialModel(std::string_view name, std::unique_ptr<TangentialModel>* out) {
  return MakeFromRows(kTangential, "tangential", name, out);
}

EngineError MakeRollingModel(std::string_view name, std::unique_ptr<RollingModel>* out) {
  return MakeFromRows(kRolling, "rolling", name, out);
}

EngineError MakeContactLaw(const ContactModelNames& names, ContactLaw* out) {
  std::unique_ptr<NormalModel> normal;
  std::unique_ptr<TangentialModel> tangential;
  std::unique_ptr<RollingModel> rolling;
  if (EngineError e = MakeNormalModel(names.normal, names.normal_variant, &normal); !e.ok()) return e;
  if (EngineError e = MakeTangentialModel(names.tangential, &tangential); !e.ok()) return e;
  // Mindlin's damping and stiffness come from the Hertz contact radius and eta.
  if (tangential->name() == "mindlin_no_slip" && normal->name() != "hertz_mindlin") {
    return EngineError::Invalid("tangential contact model \"mindlin_no_slip\" needs the normal model "
                                "\"hertz_mindlin\", got \"" + names.normal + "\"");
  }
  if (EngineError e = MakeRollingModel(names.rolling, &rolling); !e.ok()) return e;
  *out = ContactLaw(std::move(normal), std::move(tangential), std::move(rolling));
  return EngineError::Ok();
}

}  // namespace sorter::engine
