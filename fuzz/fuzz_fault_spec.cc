// Fuzz target: fdir_design's command line: a --fault SPEC (ParseFaultSpec), then the whole argument
// list (bytes split at NUL) through ParseDesignArgs and ValidateRequest against the default scenario.
// Anything must parse or be refused with a runtime::UsageError (RequestError, or a number flag's
// error from the shared parser: both reach the user as exit 2 with the field named).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fdir/design_tool/design_request.h"
#include "fdir/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fdir::scenario::Scenario scenario =
      fdir::scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)fdir::design_tool::ParseFaultSpec(text);
  } catch (const fdir::runtime::UsageError&) {
  }
  std::vector<std::string> args;
  size_t start = 0;
  for (size_t i = 0; i <= text.size(); ++i)
    if (i == text.size() || text[i] == '\0') {
      args.push_back(text.substr(start, i - start));
      start = i + 1;
    }
  try {
    const fdir::design_tool::DesignRequest request = fdir::design_tool::ParseDesignArgs(args);
    fdir::design_tool::ValidateRequest(request, scenario);
  } catch (const fdir::runtime::UsageError&) {
  }
  return 0;
}
