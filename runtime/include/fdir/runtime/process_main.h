// The common body of every process main: parse flags, set up logging, load the
// scenario, create the DDS participant, install signal handling, run, and turn
// every error into a message on stderr and an exit status (2: usage or input).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fdir/runtime/process_options.h"

namespace fdir::runtime {

struct ProcessContext {
  const ProcessOptions& options;
  const scenario::Scenario& scenario;
  transport::Participant& participant;
};

/// @param name process name for logs and errors, @param usage its usage line,
/// @param body the process loop; its return value is the exit status.
int RunProcessMain(int argc, char** argv, const std::string& name, const std::string& usage,
                   const std::vector<std::string>& extra_flags, const std::vector<std::string>& required,
                   const std::function<int(const ProcessContext&)>& body);

}  // namespace fdir::runtime
