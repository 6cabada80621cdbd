#include "cyclone_config.h"

#include <sstream>

#include "address.h"

namespace fdir::transport::internal {

std::string MakeCycloneConfig(const NetworkOptions& network) {
  std::ostringstream xml;
  xml << "<CycloneDDS><Domain id=\"any\"><General>";
  if (!IsAnyAddress(network.interface_address)) {
    xml << "<Interfaces><NetworkInterface address=\""
        << ResolveIPv4(network.interface_address, "interface address")
        << "\"/></Interfaces>";
  }
  // Without peers, multicast is the only way to discover anyone.
  xml << "<AllowMulticast>" << (network.peers.empty() ? "default" : "false") << "</AllowMulticast>";
  xml << "</General><Discovery>"
      << "<ParticipantIndex>auto</ParticipantIndex>"
      << "<MaxAutoParticipantIndex>" << network.max_participants_per_host
      << "</MaxAutoParticipantIndex>";
  if (!network.peers.empty()) {
    xml << "<Peers>";
    for (const std::string& peer : network.peers) {
      xml << "<Peer address=\"" << ResolveIPv4(peer, "discovery peer") << "\"/>";
    }
    xml << "</Peers>";
  }
  xml << "</Discovery>";
  // Writer-history watermarks stay at Cyclone's defaults: raising them to let
  // keep-all writers buffer for a dead reader tripled the lockstep step time.
  // The lockstep stream topics are keep-last instead (message_types.h), so a
  // dead reader cannot stall them.
  // Keep-all writers keep every sample a matched reader has not acknowledged.
  // Cyclone's default writer-history watermark (30 kB, adapting up to 500 kB)
  // makes a writer block, then fail, a few hundred samples after one reader
  // hangs or dies, long before its lease expires. Buffer instead, as Fast
  // DDS does up to its max_samples.
  xml << "<Tracing><Verbosity>none</Verbosity></Tracing></Domain></CycloneDDS>";
  return xml.str();
}

}  // namespace fdir::transport::internal
