// Shared helpers of the transport tests: the DDS domain of every test (each
// test its own, so tests running in parallel never hear each other) and
// waits with deadlines.
#pragma once

#include <chrono>
#include <memory>
#include <ostream>
#include <string>
#include <thread>

#include "fdir/transport/participant.h"
#include "message_samples.h"

namespace fdir::transport::testing {

// Domain ids 150..199 belong to these tests.
namespace domains {
inline constexpr int kRoundTrip = 150;       // + pair index (4 pairs)
inline constexpr int kBurst = 154;           // + pair index
inline constexpr int kCrossProcess = 158;    // + pair index
inline constexpr int kDataBetweenCalls = 162;  // + backend index (2 backends)
inline constexpr int kLockstepPingPong = 164;  // + pair index
inline constexpr int kWriterThread = 168;    // + backend index
inline constexpr int kWake = 170;            // + backend index
inline constexpr int kTimeout = 172;         // + backend index
inline constexpr int kSharedDomain = 174;
inline constexpr int kDiscoveryCheck = 175;  // ctest run of transport_discovery_check (in CMakeLists.txt)
inline constexpr int kHostNamePeers = 176;   // + backend index
inline constexpr int kUnreadSamples = 178;   // + backend index
inline constexpr int kRunFilter = 180;       // + pair index (4 pairs)
inline constexpr int kBatch = 184;           // + pair index (4 pairs)
inline constexpr int kWaitForSamples = 188;  // + backend index
// 190..197: by-hand runs (40-participant discovery check, latency).
// 198..199: runtime_operator_request_test (tests/unit/runtime), + backend index.
}  // namespace domains

inline int BackendIndex(Backend backend) { return backend == Backend::kFastDds ? 0 : 1; }

inline std::unique_ptr<Participant> MakeParticipant(Backend backend, int domain_id) {
  ParticipantOptions options;
  options.backend = backend;
  options.domain_id = domain_id;
  options.run_id = kSampleRun;
  return CreateParticipant(options);
}

// Discovery on loopback takes well under a second; allow for a loaded machine.
inline constexpr std::chrono::seconds kMatchTimeout{20};

// Polls (test code only) until the writer sees `readers` readers and the reader
// sees `writers` writers.
template <typename W, typename R>
bool WaitForMatch(const W& writer, const R& reader, int readers = 1, int writers = 1,
                  std::chrono::milliseconds timeout = kMatchTimeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (writer.MatchedReaders() < readers || reader.MatchedWriters() < writers) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// Waits (event driven) until `reader` yields a sample or `timeout` passes.
template <typename T>
bool ReceiveOne(Participant& participant, Reader<T>& reader, T* sample,
                std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!reader.Take(sample)) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return false;
    participant.WaitForData(left);
  }
  return true;
}

inline std::string PairName(Backend writer, Backend reader) {
  return BackendName(writer) + "_to_" + BackendName(reader);
}

// The four backend combinations every interoperability test covers.
struct BackendPair {
  Backend first;   // the writer (or the side driving the exchange)
  Backend second;  // the reader (or the echoing side)
  int index;       // added to the test's base domain id
};
inline constexpr BackendPair kAllPairs[] = {
    {Backend::kFastDds, Backend::kFastDds, 0},
    {Backend::kCyclone, Backend::kCyclone, 1},
    {Backend::kFastDds, Backend::kCyclone, 2},
    {Backend::kCyclone, Backend::kFastDds, 3},
};
// Readable parameter values in gtest and ctest output.
inline void PrintTo(const BackendPair& pair, std::ostream* os) {
  *os << PairName(pair.first, pair.second);
}

}  // namespace fdir::transport::testing
