// The project's network setup, expressed as a Cyclone DDS 0.10 XML
// configuration for dds_create_domain. Built in code so that no process needs
// CYCLONEDDS_URI.
#pragma once

#include <string>

#include <dds/dds.h>

#include "fdir/transport/participant.h"

namespace fdir::transport::internal {

// Binds to network.interface_address, no multicast, unicast discovery of
// network.peers probing max_participants_per_host participant indices, and no
// tracing. @throws std::invalid_argument on an address that is neither an
// IPv4 literal nor a resolvable host name.
// Cyclone's tracing follows `log` (to stderr); a user's $CYCLONEDDS_URI (files or XML, comma-separated,
// as Cyclone reads it) is appended, so that its settings go over the built-in ones.
std::string MakeCycloneConfig(const NetworkOptions& network, VendorLog log = VendorLog::kOff);

// Participant QoS with the DDS Security properties of Cyclone DDS 0.10 (its builtin plugins, loaded
// from FDIR_CYCLONE_SECURITY_DIR), or nullptr for plain DDS. The caller deletes it.
dds_qos_t* MakeCycloneParticipantQos(const SecurityOptions& security);

}  // namespace fdir::transport::internal
