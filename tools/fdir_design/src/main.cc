// fdir_design: prints the healthy team design or one vehicle's reconfiguration after actuator
// faults (see design_request.h for the command line, design_report.h for the output).
#include <iostream>
#include <string>
#include <vector>

#include "fdir/design_tool/design_report.h"

int main(int argc, char** argv) {
  return fdir::design_tool::RunDesignTool(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
}
