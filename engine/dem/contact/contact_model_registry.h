// The one table that maps the model names of a job spec to sub-model factories (STYLE.md 6;
// LAMMPS gran_sub_mod_register). Adding a model = one file plus one row here.
//
//   normal:     "linear_spring_dashpot"  variants "corrected" (default), "uncorrected"
//               "hertz_mindlin"          variants "corrected" (default), "edem"
//   tangential: "coulomb_spring", "mindlin_no_slip" (with hertz_mindlin only)
//   rolling:    "constant_torque" (seed), "elastic_plastic", "none"
//
// An unknown name is a user error (it comes from the job spec): InvalidConfig, and the
// message lists the allowed names.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/dem/contact/contact_law.h"

namespace sorter::engine {

// The names a job spec picks a contact law by. Defaults reproduce the seed's model with the
// corrected normal coefficients.
struct ContactModelNames {
  std::string normal = "linear_spring_dashpot";  // default "linear_spring_dashpot"
  // default "corrected": the measured COR equals the requested one (normal_linear.h);
  // "uncorrected" = the seed's textbook formulas.
  std::string normal_variant = "corrected";
  std::string tangential = "coulomb_spring";     // default "coulomb_spring"
  std::string rolling = "constant_torque";       // default "constant_torque" (seed)
};

inline ContactModelNames DefaultContactModelNames() { return ContactModelNames{}; }

std::vector<std::string> NormalModelNames();
std::vector<std::string> NormalModelVariants(std::string_view normal_name);
std::vector<std::string> TangentialModelNames();
std::vector<std::string> RollingModelNames();

EngineError MakeNormalModel(std::string_view name, std::string_view variant,
                            std::unique_ptr<NormalModel>* out);
EngineError MakeTangentialModel(std::string_view name, std::unique_ptr<TangentialModel>* out);
EngineError MakeRollingModel(std::string_view name, std::unique_ptr<RollingModel>* out);

// All three; on error *out is left unchanged.
EngineError MakeContactLaw(const ContactModelNames& names, ContactLaw* out);

}  // namespace sorter::engine
