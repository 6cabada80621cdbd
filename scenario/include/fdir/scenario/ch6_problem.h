// What the chapter-6 design needs from a scenario (design.method ch6_output_regulation): the team
// in the design library's form, the weights, the options with kappa resolved, and the scenario's
// faults per vehicle. One conversion for fdir_design, the benchmark and the agents' vehicle law.
#pragma once

#include <optional>
#include <vector>

#include "fdir/scenario/scenario.h"
#include "supervisor_free/output_regulation.h"

namespace fdir::scenario {

struct Ch6Problem {
  supervisor_free::RegulationTeam team;
  std::vector<supervisor_free::RegulationWeights> weights;  ///< per vehicle, Laplacian order
  supervisor_free::RegulationOptions options;               ///< kappa resolved
  std::optional<double> kappa_min;                          ///< when design.ch6.kappa is auto
  /// Every fault of the scenario (clear excluded) per vehicle, Laplacian order: the configuration
  /// kappa: auto covers besides the healthy team.
  std::vector<std::vector<supervisor_free::ActuatorFault>> scenario_faults;
  double control_period = 0.0;
};

/// @throws supervisor_free::DesignError with the reason: the scenario is not a chapter-6 one, the
/// team is refused (MakeRegulationTeam), a stuck fault has no value, kappa: auto failed.
Ch6Problem Ch6ProblemOf(const Scenario& s);

}  // namespace fdir::scenario
