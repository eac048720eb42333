#include "scenario/dem_settings_validation.h"

#include <cmath>
#include <set>
#include <utility>

#include "engine/dem/transport/dem_settings.h"
#include "engine/dem/contact/contact_model_registry.h"
#include "engine/dem/contact/material_pairs.h"

namespace sorter::scenario {
namespace {

constexpr int kMaxPairs = 256;
constexpr int kMaxElasticity = 64;
// The defaults of dem.proto are the engine's (engine/dem/transport/dem_settings.h).
double DefaultContactTime() {  // s, the engine's default
  static const double v = engine::dem::DemSettings{}.contact_time;
  return v;
}
double DefaultTimeStep() {  // s, the engine's default
  static const double v = engine::dem::DemSettings{}.time_step;
  return v;
}
double DefaultMinStepsPerContact() {  // the engine's default
  static const double v = engine::dem::DemSettings{}.min_steps_per_contact;
  return v;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void CheckName(Checker& c, const std::string& path, const std::string& value, const std::vector<std::string>& allowed) {
  if (value.empty()) return;  // default
  for (const std::string& a : allowed) {
    if (a == value) return;
  }
  c.Fail(path, "unknown model \"" + value + "\"; allowed: " + Join(allowed));
}

}  // namespace

void CheckDemSettings(Checker& c, const std::string& p, const v1::DemSettings& d) {
  const v1::ContactModels& m = d.contact_models();
  const std::string mp = Field(p, "contact_models");
  CheckName(c, Field(mp, "normal"), m.normal(), engine::NormalModelNames());
  CheckName(c, Field(mp, "normal_variant"), m.normal_variant(),
            engine::NormalModelVariants(m.normal().empty() ? "linear_spring_dashpot" : m.normal()));
  CheckName(c, Field(mp, "tangential"), m.tangential(), engine::TangentialModelNames());
  CheckName(c, Field(mp, "rolling"), m.rolling(), engine::RollingModelNames());
  const bool hertz = m.normal() == "hertz_mindlin";
  if (m.tangential() == "mindlin_no_slip" && !hertz) {
    c.Fail(Field(mp, "tangential"), "\"mindlin_no_slip\" needs normal \"hertz_mindlin\", got \"" +
                                        (m.normal().empty() ? std::string("linear_spring_dashpot") : m.normal()) + "\"");
  }

  const std::string pp = Field(p, "pairs");
  if (c.MaxSize(pp, d.pairs_size(), kMaxPairs, "pairs")) {
    std::set<std::pair<std::string, std::string>> seen;
    for (int i = 0; i < d.pairs_size(); ++i) {
      const v1::MaterialPair& pair = d.pairs(i);
      const std::string path = Index(pp, i);
      bool names_ok = true;
      for (const auto& [name, value] : {std::pair<const char*, const std::string&>{"a", pair.a()}, {"b", pair.b()}}) {
        if (!IsMaterialName(value)) {
          c.Fail(Field(path, name), "must match [A-Za-z0-9_-]{1,64}, got \"" + value + "\"");
          names_ok = false;
        }
      }
      if (names_ok && !seen.insert(std::minmax(pair.a(), pair.b())).second) {
        c.Fail(path, "pair (" + pair.a() + ", " + pair.b() + ") appears more than once");
      }
      c.Real(Field(path, "restitution"), pair.restitution(), OC(0, 1), "");
      c.Real(Field(path, "sliding_friction"), pair.sliding_friction(), CC(0, 10), "");
      c.Real(Field(path, "rolling_friction"), pair.rolling_friction(), CC(0, 1), "");
    }
  }

  bool steps_ok = true;
  if (d.has_contact_time()) steps_ok &= c.Real(Field(p, "contact_time"), d.contact_time(), CC(1e-6, 1e-1), "s");
  if (d.has_time_step()) steps_ok &= c.Real(Field(p, "time_step"), d.time_step(), CC(1e-8, 1e-3), "s");
  if (d.has_min_steps_per_contact()) {
    steps_ok &= c.Real(Field(p, "min_steps_per_contact"), d.min_steps_per_contact(), CC(5, 10000), "");
  }
  if (d.has_skin()) c.Real(Field(p, "skin"), d.skin(), OC(0, 0.01), "m");
  if (d.has_poisson_ratio()) c.Real(Field(p, "poisson_ratio"), d.poisson_ratio(), CO(0, 0.5), "");
  if (d.has_young_modulus()) c.Real(Field(p, "young_modulus"), d.young_modulus(), CC(1e5, 1e12), "Pa");
  if (d.has_hertz_check_speed()) c.Real(Field(p, "hertz_check_speed"), d.hertz_check_speed(), CC(0.01, 100), "m/s");
  const std::string ep = Field(p, "elasticity");
  if (c.MaxSize(ep, d.elasticity_size(), kMaxElasticity, "materials")) {
    std::set<std::string> seen, known;
    const engine::MaterialPairTable seed = engine::SeedMaterialPairTable();
    for (const engine::MaterialPairEntry& e : seed.entries()) known.insert({e.a, e.b});
    for (const v1::MaterialPair& pair : d.pairs()) known.insert({pair.a(), pair.b()});
    for (int i = 0; i < d.elasticity_size(); ++i) {
      const v1::MaterialElasticity& e = d.elasticity(i);
      const std::string path = Index(ep, i);
      if (!IsMaterialName(e.material())) {
        c.Fail(Field(path, "material"), "must match [A-Za-z0-9_-]{1,64}, got \"" + e.material() + "\"");
      } else if (!seen.insert(e.material()).second) {
        c.Fail(Field(path, "material"), "\"" + e.material() + "\" appears more than once");
      } else if (!known.count(e.material())) {
        c.Fail(Field(path, "material"), "\"" + e.material() + "\" is in no material pair; known: " +
                                            Join(std::vector<std::string>(known.begin(), known.end())));
      }
      c.Real(Field(path, "young_modulus"), e.young_modulus(), CC(1e5, 1e12), "Pa");
      if (e.has_poisson_ratio()) c.Real(Field(path, "poisson_ratio"), e.poisson_ratio(), CO(0, 0.5), "");
    }
  }
  // A Hertz contact's duration depends on the particles and the impact speed: the engine
  // checks the step against the shortest one when it builds the scene (dem_model.h), and
  // the linear law's contact_time does not apply.
  if (steps_ok && !hertz) {
    const double tc = d.has_contact_time() ? d.contact_time() : DefaultContactTime();
    const double dt = d.has_time_step() ? d.time_step() : DefaultTimeStep();
    const double n = d.has_min_steps_per_contact() ? d.min_steps_per_contact() : DefaultMinStepsPerContact();
    if (tc / dt < n) {
      c.Fail(Field(p, "time_step"), "too large for the contact time " + Num(tc) + " s: must be at most " +
                                        Num(tc / n) + " s (min_steps_per_contact " + Num(n) + "), got " + Num(dt));
    }
  }
}

void CheckBox(Checker& c, const std::string& p, const v1::Box& box) {
  const double lo[3] = {box.min().x(), box.min().y(), box.min().z()};
  const double hi[3] = {box.max().x(), box.max().y(), box.max().z()};
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(lo[k])) c.Fail(Field(Field(p, "min"), axis[k]), "must be finite, got " + Num(lo[k]));
    if (!std::isfinite(hi[k])) c.Fail(Field(Field(p, "max"), axis[k]), "must be finite, got " + Num(hi[k]));
    if (std::isfinite(lo[k]) && std::isfinite(hi[k]) && !(lo[k] < hi[k])) {
      c.Fail(Field(Field(p, "max"), axis[k]), "must be greater than min." + std::string(axis[k]) + " (" + Num(lo[k]) +
                                                  "), got " + Num(hi[k]));
    }
  }
}

}  // namespace sorter::scenario
