// SIGINT / SIGTERM handling for the processes: the signal sets a flag and
// wakes the participant's WaitForData so the main loop exits cleanly (DDS
// entities deleted, no stale discovery state left for the others).
#pragma once

#include "fdir/transport/participant.h"

namespace fdir::runtime {

/// Installs the handlers; `participant` (may be null) is woken on a signal.
void InstallShutdownHandlers(transport::Participant* participant);
bool ShutdownRequested();

}  // namespace fdir::runtime
