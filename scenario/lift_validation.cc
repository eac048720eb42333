#include "scenario/lift_validation.h"

#include "engine/adjust/sorter_geometry_2d.h"

namespace sorter::scenario {

void CheckClearance(Checker& c, const std::string& field, double clearance) {
  c.Real(field, clearance, CC(0, 0.1), "m");
}

void CheckOpeningMargin(Checker& c, const std::string& field, double margin, const v1::Scenario& scenario) {
  const v1::RejectContainer& rc = scenario.sorter().reject_container();
  double lc = engine::RejectContainerPlacement{}.opening_length;
  if (rc.has_opening_length() && OC(0, 1).Contains(rc.opening_length())) lc = rc.opening_length();
  c.Real(field, margin, CO(0, lc / 2), "m (below reject_container.opening_length / 2)");
}

}  // namespace sorter::scenario
