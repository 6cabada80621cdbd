#include "fdir/scenario/ch6_problem.h"

#include <string>

#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/design_error.h"

namespace fdir::scenario {
namespace {

namespace sf = supervisor_free;

sf::ActuatorFault ToActuatorFault(const Fault& f) {
  sf::ActuatorFault a;
  a.actuator = f.actuator;
  switch (f.type) {
    case sf::FaultType::kLoe:
      a.type = sf::FaultType::kLoe;
      a.effectiveness = f.effectiveness;
      break;
    case sf::FaultType::kOutage: a.type = sf::FaultType::kOutage; break;
    case sf::FaultType::kStuck:
      if (!f.value)
        throw sf::DesignError("Ch6ProblemOf: the stuck fault of vehicle " + std::to_string(f.vehicle) + " actuator " +
                              std::to_string(f.actuator) +
                              " has no value: the chapter-6 design compensates a known stuck command");
      a.type = sf::FaultType::kStuck;
      a.stuck_value = *f.value;
      break;
    case sf::FaultType::kNone: break;  // "clear": skipped by the caller
  }
  return a;
}

}  // namespace

Ch6Problem Ch6ProblemOf(const Scenario& s) {
  if (!s.design.ch6 || !s.exo)
    throw sf::DesignError("Ch6ProblemOf: scenario '" + s.name + "' is not a ch6_output_regulation scenario");
  const Ch6Design& c = *s.design.ch6;
  Ch6Problem p;
  p.control_period = s.timing.control_period;
  std::vector<sf::RegulatedVehicle> vehicles;
  const sf::Graph graph = GraphOf(s);
  for (int id : sf::FollowerIds(graph)) {
    const Model& m = s.ModelOf(id);
    vehicles.push_back({m.A, m.B, m.C});
  }
  const sf::RegulationTeamResult team = sf::MakeRegulationTeam(graph, vehicles, {s.exo->S, s.exo->R});
  if (team.status != sf::RegulationStatus::kOk) throw sf::DesignError("Ch6ProblemOf: " + team.reason);
  p.team = team.team;
  for (int id : p.team.ids) p.weights.push_back({s.design.Q, c.R.at(id), c.q});
  p.options.eta1 = c.eta1;
  p.options.cost_scale = c.cost_scale;
  p.options.Bc2 = c.Bc2;
  p.options.observer_form = c.thesis_observer_lmi ? sf::ObserverLmiForm::kThesis : sf::ObserverLmiForm::kCorrected;
  p.scenario_faults.resize(static_cast<size_t>(p.team.size()));
  for (const Fault& f : s.faults) {
    if (f.type == sf::FaultType::kNone) continue;  // clear
    const int index = sf::FollowerIndex(graph, f.vehicle);
    p.scenario_faults[static_cast<size_t>(index)].push_back(ToActuatorFault(f));
  }
  if (c.kappa) {
    p.options.kappa = *c.kappa;
  } else {
    const sf::KappaChoice k = sf::ChooseObserverScale(p.team, {p.scenario_faults}, p.weights, p.options, c.kappa_factor);
    if (k.status != sf::RegulationStatus::kOk) throw sf::DesignError("Ch6ProblemOf: design.ch6.kappa: auto failed: " + k.reason);
    p.options.kappa = k.kappa;
    p.kappa_min = k.kappa_min;
  }
  return p;
}

}  // namespace fdir::scenario
