#include "cyclone_config.h"

#include <sstream>
#include <stdexcept>

namespace fdir::transport::internal {
namespace {

// Addresses go into XML attributes verbatim: allow host names and IPs only.
const std::string& CheckedAddress(const std::string& address, const char* what) {
  if (address.empty() || address.find_first_of("<>&\"' \t\n") != std::string::npos) {
    throw std::invalid_argument(std::string("invalid ") + what + " '" + address + "'");
  }
  return address;
}

bool IsAnyAddress(const std::string& address) { return address.empty() || address == "0.0.0.0"; }

}  // namespace

std::string MakeCycloneConfig(const NetworkOptions& network) {
  std::ostringstream xml;
  xml << "<CycloneDDS><Domain id=\"any\"><General>";
  if (!IsAnyAddress(network.interface_address)) {
    xml << "<Interfaces><NetworkInterface address=\""
        << CheckedAddress(network.interface_address, "interface address")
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
      xml << "<Peer address=\"" << CheckedAddress(peer, "discovery peer") << "\"/>";
    }
    xml << "</Peers>";
  }
  xml << "</Discovery><Tracing><Verbosity>none</Verbosity></Tracing></Domain></CycloneDDS>";
  return xml.str();
}

}  // namespace fdir::transport::internal
