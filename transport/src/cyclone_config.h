// The project's network setup, expressed as a Cyclone DDS 0.10 XML
// configuration for dds_create_domain. Built in code so that no process needs
// CYCLONEDDS_URI.
#pragma once

#include <string>

#include "fdir/transport/participant.h"

namespace fdir::transport::internal {

// Binds to network.interface_address, no multicast, unicast discovery of
// network.peers probing max_participants_per_host participant indices, and no
// tracing. @throws std::invalid_argument on an address that is neither an
// IPv4 literal nor a resolvable host name.
std::string MakeCycloneConfig(const NetworkOptions& network);

}  // namespace fdir::transport::internal
