// Validation of the transport run kind (scenario.run.transport): every field's range, named by path.
#pragma once

#include <string>

#include "server/validation_checker.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::server {

void CheckTransport(Checker& c, const std::string& path, const v1::TransportRun& run, const v1::Scenario& scenario);

}  // namespace sorter::server
