// Factories of the two backend implementations (one file each), called only by
// CreateParticipant. Options are already validated.
#pragma once

#include <memory>

#include "fdir/transport/participant.h"

namespace fdir::transport::internal {

std::unique_ptr<Participant> CreateFastParticipant(const ParticipantOptions& options);
std::unique_ptr<Participant> CreateCycloneParticipant(const ParticipantOptions& options);

}  // namespace fdir::transport::internal
