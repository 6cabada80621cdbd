// Process-wide registry of the Cyclone domains this library created.
//
// Cyclone allows one dds_create_domain per domain id and process, yet a
// process (a test, say) may hold several participants in one domain. The
// first participant creates the domain with its configuration; later ones
// share it if their configuration is identical; the last one deletes it.
#pragma once

#include <string>

namespace fdir::transport::internal {

// @throws std::runtime_error when Cyclone refuses the domain or a different
// configuration was already applied to it in this process.
void AcquireCycloneDomain(int domain_id, const std::string& config);
void ReleaseCycloneDomain(int domain_id);

}  // namespace fdir::transport::internal
