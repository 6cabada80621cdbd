#include "cyclone_config.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "address.h"

#include <dds/dds.h>

namespace fdir::transport::internal {

std::string MakeCycloneConfig(const NetworkOptions& network, VendorLog log) {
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
  // A reliable writer deleted with samples unacknowledged (its reader's process died, and stays
  // matched until its lease runs out) postpones its deletion by this much (Cyclone: 1 s). Every
  // process waits for the acknowledgements it needs before it ends (WaitForAcknowledgments), so
  // the linger only ever waits for the dead: a process that saw the plant die exits at once.
  // WriteBatch: a write stays in its writer's send buffer until flushed, so that TryWriteBatch sends
  // a burst in one datagram per reader; every other write flushes at once (cyclone_participant.cc),
  // so that nothing else waits. Off in a user's CYCLONEDDS_URI, a batch is sent sample by sample.
  // SocketReceiveBufferSize: ask for 4 MiB, as Fast DDS's (fast_qos.cc), and accept what Linux grants
  // (net.core.rmem_max caps it). Cyclone's default 1 MiB overflowed at 64 vehicles (20,069 receive-buffer
  // drops in a 100 s ring of 63 followers, each a retransmission after a heartbeat).
  xml << "<Internal><WriterLingerDuration>100 ms</WriterLingerDuration><WriteBatch>true</WriteBatch>"
      << "<SocketReceiveBufferSize max=\"4 MiB\"/></Internal>";
  // Writer-history watermarks stay at Cyclone's defaults: raising them to let
  // keep-all writers buffer for a dead reader tripled the lockstep step time.
  // The lockstep stream topics are keep-last instead (message_types.h), so a
  // dead reader cannot stall them.
  // Keep-all writers keep every sample a matched reader has not acknowledged.
  // Cyclone's default writer-history watermark (30 kB, adapting up to 500 kB)
  // makes a writer block, then fail, a few hundred samples after one reader
  // hangs or dies, long before its lease expires. Buffer instead, as Fast
  // DDS does up to its max_samples.
  // Diagnosis (e.g. of a secure handshake): FDIR_CYCLONE_TRACE=DIR writes Cyclone's finest trace
  // to DIR/cdds.<pid>.log. Only a folder name of safe characters is taken into the XML.
  const char* trace = std::getenv("FDIR_CYCLONE_TRACE");
  if (trace != nullptr && *trace != '\0' &&
      std::all_of(trace, trace + std::strlen(trace), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '/' || c == '_' || c == '-' || c == '.'; })) {
    xml << "<Tracing><Verbosity>finest</Verbosity><OutputFile>" << trace << "/cdds.${CYCLONEDDS_PID}.log</OutputFile></Tracing>";
  } else {
    // Cyclone's "info" says nothing at start-up; "config" adds the configuration in force to it.
    const char* verbosity = log == VendorLog::kInfo      ? "config"
                            : log == VendorLog::kWarning ? "warning"
                            : log == VendorLog::kError   ? "severe"
                                                         : "none";
    xml << "<Tracing><Verbosity>" << verbosity << "</Verbosity><OutputFile>stderr</OutputFile></Tracing>";
  }
  xml << "</Domain></CycloneDDS>";
  std::string config = xml.str();
  // The user's own configuration, as Cyclone would read it without us: later entries win.
  if (const char* user = std::getenv("CYCLONEDDS_URI"); user != nullptr && *user != '\0') config += std::string(",") + user;
  return config;
}

dds_qos_t* MakeCycloneParticipantQos(const SecurityOptions& security) {
  if (!security.enabled()) return nullptr;
  dds_qos_t* qos = dds_create_qos();
  auto set = [&](const std::string& name, const std::string& value) { dds_qset_prop(qos, name.c_str(), value.c_str()); };
  const std::string dir = FDIR_CYCLONE_SECURITY_DIR;
  set("dds.sec.auth.library.path", dir + "/libdds_security_auth.so");
  set("dds.sec.auth.library.init", "init_authentication");
  set("dds.sec.auth.library.finalize", "finalize_authentication");
  set("dds.sec.crypto.library.path", dir + "/libdds_security_crypto.so");
  set("dds.sec.crypto.library.init", "init_crypto");
  set("dds.sec.crypto.library.finalize", "finalize_crypto");
  set("dds.sec.access.library.path", dir + "/libdds_security_ac.so");
  set("dds.sec.access.library.init", "init_access_control");
  set("dds.sec.access.library.finalize", "finalize_access_control");
  set("dds.sec.auth.identity_ca", "file:" + security.identity_ca);
  set("dds.sec.auth.identity_certificate", "file:" + security.identity_certificate);
  set("dds.sec.auth.private_key", "file:" + security.private_key);
  set("dds.sec.access.permissions_ca", "file:" + security.permissions_ca);
  set("dds.sec.access.governance", "file:" + security.governance);
  set("dds.sec.access.permissions", "file:" + security.permissions);
  return qos;
}

}  // namespace fdir::transport::internal
