// sorter.v1.DemSettings <-> engine::dem::DemSettings, shared by every DEM run kind.
#pragma once

#include <string>

#include "engine/dem/transport/dem_settings.h"
#include "sorter/v1/dem.pb.h"

namespace sorter::scenario {

// Absent fields take the engine defaults; given pairs are added to (or replace entries of)
// the seed's Tab. 1. False with a message naming the field for what the engine refuses.
bool ToDemSettings(const v1::DemSettings& in, engine::dem::DemSettings* out, std::string* error);

// The effective settings as a message: every default spelled out, the whole pair table.
v1::DemSettings FromDemSettings(const engine::dem::DemSettings& settings);

}  // namespace sorter::scenario
