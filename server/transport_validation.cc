// PLACEHOLDER until the transport run kind lands.
#include "server/transport_validation.h"

namespace sorter::server {

void CheckTransport(Checker& c, const std::string& path, const v1::TransportRun&, const v1::Scenario&) {
  c.Fail(path, "transport runs are not built yet");
}

}  // namespace sorter::server
