#include "fdir/agent/vehicle_law.h"

#include <stdexcept>

#include "fdir/agent/laws/ch3_follower_law.h"
#include "fdir/agent/laws/ch4_follower_law.h"
#include "fdir/agent/laws/ch4_leader_law.h"
#include "fdir/agent/laws/ch5_follower_law.h"
#include "fdir/agent/laws/ch6_exo_law.h"
#include "fdir/agent/laws/ch6_regulation_law.h"
#include "fdir/agent/laws/leader_law.h"

namespace fdir::agent {

bool LeaderStateToEveryFollower(const scenario::Scenario& scenario) {
  return scenario.design.method != "ch4_hinf" && scenario.design.method != "ch6_output_regulation";
}

std::unique_ptr<VehicleLaw> MakeVehicleLaw(const scenario::Scenario& scenario, int vehicle_id) {
  const std::string& method = scenario.design.method;
  if (scenario.exo && scenario.exo->id == vehicle_id) return std::make_unique<Ch6ExoLaw>(scenario);
  if (scenario.LeaderId() == vehicle_id) {
    if (method == "ch4_hinf") return std::make_unique<Ch4LeaderLaw>(scenario, vehicle_id);
    return std::make_unique<LeaderLaw>(scenario, vehicle_id);
  }
  if (method == "ch3_cost") return std::make_unique<Ch3FollowerLaw>(scenario, vehicle_id);
  if (method == "ch4_hinf") return std::make_unique<Ch4FollowerLaw>(scenario, vehicle_id);
  if (method == "ch5_switched") return std::make_unique<Ch5FollowerLaw>(scenario, vehicle_id);
  if (method == "ch6_output_regulation") return std::make_unique<Ch6RegulationLaw>(scenario, vehicle_id);
  throw std::invalid_argument("design.method: '" + method +
                              "' has no vehicle law (known: ch3_cost, ch4_hinf, ch5_switched, ch6_output_regulation)");
}

}  // namespace fdir::agent
