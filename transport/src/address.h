// Address handling shared by both backends, so that NetworkOptions mean the
// same on Fast DDS (which takes IPv4 literals only) and Cyclone DDS.
#pragma once

#include <string>

namespace fdir::transport::internal {

// "" or "0.0.0.0": let the vendor choose interfaces (multi-host runs).
bool IsAnyAddress(const std::string& address);

// An IPv4 literal, or a host name resolved (IPv4) through the system
// resolver, as a dotted quad. `what` names the option in the error.
// @throws std::invalid_argument when it is neither.
std::string ResolveIPv4(const std::string& host, const char* what);

}  // namespace fdir::transport::internal
