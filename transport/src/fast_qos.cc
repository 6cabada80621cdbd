#include "fast_qos.h"

#include <memory>
#include <stdexcept>
#include <string>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "address.h"

namespace fdir::transport::internal {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

// Enough for any burst of the lockstep loop; a writer blocks only beyond it.
constexpr int32_t kMaxSamples = 100000;
// Retransmissions of a lost packet wait for a heartbeat: keep that short.
const Duration_t kHeartbeatPeriod(0, 100'000'000);
// How long Write may block when a reader lags by kMaxSamples samples.
const Duration_t kMaxBlockingTime(1, 0);
// Receive socket buffer. Fast DDS leaves the system default (net.core.rmem_default, 208 KiB here),
// which overflowed: a ring of 32 vehicles lost 39,646 datagrams in one run to the burst of one step's
// commands and states, and a secure team 1618 in its first 20 s (the handshakes' ~10 kB certificate
// messages arrive in bursts while the receive thread verifies signatures); each drop costs a
// retransmission after a heartbeat. With 4 MiB: none in either. (Cyclone asks for 1 MiB by default.)
// Linux caps it at net.core.rmem_max without an error. The send buffer stays at the default.
constexpr uint32_t kReceiveBufferBytes = 4u << 20;

// Port 0: Fast DDS fills in the well-known port of the participant (unicast
// locators) or probes the first maxInitialPeersRange ports (initial peers).
Locator_t UdpLocator(const std::string& host, const char* what) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  const std::string address = ResolveIPv4(host, what);
  if (!IPLocator::setIPv4(locator, address)) {
    throw std::invalid_argument(std::string("invalid ") + what + " '" + host + "'");
  }
  locator.port = 0;
  return locator;
}

template <typename EndpointQos>
void ApplyCommonQos(EndpointQos* qos, int32_t depth) {
  qos->reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos->durability().kind = dds::VOLATILE_DURABILITY_QOS;
  if (depth > 0) {
    qos->history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos->history().depth = depth;
  } else {
    qos->history().kind = dds::KEEP_ALL_HISTORY_QOS;
  }
  qos->resource_limits().max_samples = kMaxSamples;
  qos->resource_limits().max_samples_per_instance = kMaxSamples;
  qos->data_sharing().off();
}

}  // namespace

dds::DomainParticipantQos MakeFastParticipantQos(const dds::DomainParticipantQos& base, const NetworkOptions& network,
                                                 const SecurityOptions& security) {
  dds::DomainParticipantQos qos = base;
  if (security.enabled()) {
    // Fast DDS 2.9 builtin security plugins, configured by participant properties ("file://" + an
    // absolute path: Fast DDS takes what follows "file://" as the path).
    auto& props = qos.properties().properties();
    auto set = [&](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
    set("dds.sec.auth.plugin", "builtin.PKI-DH");
    set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + security.identity_ca);
    set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + security.identity_certificate);
    set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + security.private_key);
    set("dds.sec.access.plugin", "builtin.Access-Permissions");
    set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + security.permissions_ca);
    set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + security.governance);
    set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + security.permissions);
    set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }

  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->maxInitialPeersRange = static_cast<uint32_t>(network.max_participants_per_host);
  udp->receiveBufferSize = kReceiveBufferBytes;
  if (!IsAnyAddress(network.interface_address)) {
    udp->interfaceWhiteList.push_back(ResolveIPv4(network.interface_address, "interface address"));
  }
  qos.transport().user_transports.push_back(udp);
  // Also drops the shared-memory transport, whose segments outlive killed processes.
  qos.transport().use_builtin_transports = false;

  auto& builtin = qos.wire_protocol().builtin;
  for (const std::string& peer : network.peers) {
    builtin.initialPeersList.push_back(UdpLocator(peer, "discovery peer"));
  }
  // Explicit unicast locators keep Fast DDS from adding its default multicast
  // discovery locator. Without peers, multicast is the only way to discover.
  if (!network.peers.empty() && !IsAnyAddress(network.interface_address)) {
    builtin.metatrafficUnicastLocatorList.push_back(
        UdpLocator(network.interface_address, "interface address"));
    qos.wire_protocol().default_unicast_locator_list.push_back(
        UdpLocator(network.interface_address, "interface address"));
  }
  builtin.avoid_builtin_multicast = true;
  return qos;
}

dds::DataWriterQos MakeFastWriterQos(int32_t depth) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  ApplyCommonQos(&qos, depth);
  qos.reliability().max_blocking_time = kMaxBlockingTime;
  qos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;  // send from Write: lowest latency
  qos.reliable_writer_qos().times.heartbeatPeriod = kHeartbeatPeriod;
  return qos;
}

dds::DataReaderQos MakeFastReaderQos(int32_t depth) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  ApplyCommonQos(&qos, depth);
  return qos;
}

}  // namespace fdir::transport::internal
