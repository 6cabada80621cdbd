#include "cyclone_domain.h"

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>

#include <dds/dds.h>

namespace fdir::transport::internal {
namespace {

struct DomainEntry {
  dds_entity_t handle = 0;
  std::string config;
  int users = 0;
};

std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
}

std::map<int, DomainEntry>& Registry() {
  static std::map<int, DomainEntry> registry;
  return registry;
}

}  // namespace

void AcquireCycloneDomain(int domain_id, const std::string& config) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  const std::string where = "cyclone participant on domain " + std::to_string(domain_id) + ": ";
  auto& registry = Registry();
  auto found = registry.find(domain_id);
  if (found != registry.end()) {
    if (found->second.config != config) {
      throw std::runtime_error(where +
                               "this process already uses the domain with other network options");
    }
    ++found->second.users;
    return;
  }
  const dds_entity_t handle = dds_create_domain(static_cast<dds_domainid_t>(domain_id), config.c_str());
  if (handle < 0) {
    // Cyclone prints why it refused a configuration on stderr, whatever the verbosity.
    const char* user = std::getenv("CYCLONEDDS_URI");
    throw std::runtime_error(where + "dds_create_domain failed: " + dds_strretcode(handle) +
                             (user != nullptr && *user != '\0'
                                  ? std::string(" (the configuration of CYCLONEDDS_URI='") + user + "' is refused: Cyclone's reason is above)"
                                  : std::string()));
  }
  registry.emplace(domain_id, DomainEntry{handle, config, 1});
}

void ReleaseCycloneDomain(int domain_id) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  auto& registry = Registry();
  auto found = registry.find(domain_id);
  if (found == registry.end() || --found->second.users > 0) return;
  dds_delete(found->second.handle);
  registry.erase(found);
}

}  // namespace fdir::transport::internal
