// Validation of sorter.v1.DemSettings (dem.proto), shared by every DEM run kind.
#pragma once

#include <string>

#include "scenario/validation_checker.h"
#include "sorter/v1/dem.pb.h"

namespace sorter::scenario {

// Ranges of every field, model names against the engine's registry, unique pairs, and
// the step against the contact time: contact_time / time_step >= min_steps_per_contact,
// the message naming the largest allowed step.
void CheckDemSettings(Checker& c, const std::string& path, const v1::DemSettings& dem);

// A Vector3 with finite components; a Box with min < max on every axis.
void CheckBox(Checker& c, const std::string& path, const v1::Box& box);

}  // namespace sorter::scenario
