// Fuzz target: the scenario loader (YAML text -> validated Scenario). Any input must either load or
// be refused with a ScenarioError; another exception, a crash or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fdir/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fdir::scenario::Scenario s = fdir::scenario::ParseScenario(text, "fuzz");
    // What the processes derive from a valid scenario must work too.
    (void)s.VehicleIds();
    (void)s.FollowerIds();
    (void)s.Switches(s.timing.duration);
    (void)s.GraphAt(0.0);
  } catch (const fdir::scenario::ScenarioError&) {
  }
  return 0;
}
