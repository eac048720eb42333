// Validation of the transport run kind (scenario.run.transport): every field's range, named by path.
#pragma once

#include <string>
#include <vector>

#include "scenario/validation_checker.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

// Limits of a transport study (also the sizes in transport.proto).
inline constexpr int kMaxTransportBeltVelocities = 50;
inline constexpr int kMaxTransportMassFlows = 20;
inline constexpr int kMaxTransportFeeds = 16;
// Output bounds: rows of the time series and the histogram, and cells of the occupancy
// raster, so that no accepted scenario makes a result file or a raster of gigabytes.
inline constexpr double kMaxTransportTimeRows = 2e6;
inline constexpr double kMaxTransportHistogramRows = 1e6;
inline constexpr double kMaxOccupancyCells = 1e7;

// The built-in clump library names (engine/dem/transport/builtin_clump_libraries.h; the
// server does not link the DEM library, tests/server checks that the two lists agree).
const std::vector<std::string>& BuiltinClumpLibraryNamesForValidation();

// The DEM-only parts of the sorter: belt.side_wall_height and the chute. `sorter_path` is
// the path of Scenario.sorter (e.g. "spec.scenario.sorter"). CheckTransport calls it; a
// scenario-wide CheckSorter may call it instead (then drop the call in CheckTransport).
void CheckChute(Checker& c, const std::string& sorter_path, const v1::Sorter& sorter);

// `path` is the path of the TransportRun, "<scenario path>.transport".
void CheckTransport(Checker& c, const std::string& path, const v1::TransportRun& run, const v1::Scenario& scenario);

}  // namespace sorter::scenario
