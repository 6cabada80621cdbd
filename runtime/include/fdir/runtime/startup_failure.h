// A process that cannot start (a design that fails, a stale design file, a
// model it cannot use) says so at once, with its reason, instead of leaving
// the team to wait for timing.start_timeout: agents, the switcher and the
// monitor tell the plant (ParticipantStatus kFailed with the reason), which
// aborts the run for everyone; the plant itself tells everyone (RunStatus
// kAborted). The launcher prints the reason from the process's log.
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>

#include "fdir/transport/participant.h"

namespace fdir::runtime {

/// Thrown by a process body that could not start; RunProcessMain prints it and exits 1
/// (an internal failure, not bad input).
class StartupFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Publishes ParticipantStatus{id, kFailed, reason} every 100 ms until the plant aborts the run
/// (RunStatus kAborted), at most for `match_timeout`: a reader matched on one side only drops a
/// single sample (a CI run waited for start_timeout that way), then waits for the acknowledgments.
void ReportStartupFailure(transport::Participant& participant, int32_t id, const std::string& reason,
                          std::chrono::milliseconds match_timeout = std::chrono::seconds(5));

/// Publishes RunStatus kAborted (the plant could not start) every 100 ms for `match_timeout`.
void ReportPlantFailure(transport::Participant& participant, std::chrono::milliseconds match_timeout = std::chrono::seconds(2));

}  // namespace fdir::runtime
