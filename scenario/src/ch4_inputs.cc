#include "fdir/scenario/ch4_inputs.h"

#include <cmath>
#include <map>

#include "fdir/scenario/graph_checks.h"

namespace fdir::scenario {

namespace sf = supervisor_free;

sf::HinfModel Ch4Model(const Scenario& s) {
  const Model& m = s.ModelOf(s.vehicles.front().id);
  return {m.A, m.B, m.C, m.Bw};
}

sf::HinfHealthyOptions Ch4HealthyOptions(const Scenario& s) {
  const Ch4Design& d = *s.design.ch4;
  sf::HinfHealthyOptions o;
  o.coupling = d.coupling == Ch4Design::Coupling::kSdp ? sf::CouplingMethod::kSdp : sf::CouplingMethod::kClosedForm;
  o.c3_target = d.c3;
  o.epsilon_Q = d.epsilon_Q;
  o.gamma = d.gamma;
  o.gamma_factor = d.gamma_factor;
  o.u0_bound = d.u0_bound;
  o.delta0 = d.delta0;
  o.layer_epsilon = d.layer_epsilon;
  return o;
}

sf::HinfReconfigurationOptions Ch4ReconfigurationOptions(const Scenario& s) {
  const Ch4Design& d = *s.design.ch4;
  sf::HinfReconfigurationOptions o;
  o.regularise = d.regularise;
  o.sigma_u = d.sigma_u;
  o.gain_bound = d.gain_bound;
  o.x_lower = d.x_lower;
  return o;
}

sf::HinfHealthyDesign Ch4HealthyDesign(const Scenario& s) {
  const sf::HinfModel model = Ch4Model(s);
  const sf::Graph graph = GraphOf(s);
  sf::HinfHealthyOptions o = Ch4HealthyOptions(s);
  if (o.u0_bound > 0.0) return sf::DesignHinfHealthy(model, graph, o);
  o.u0_bound = 1.0;
  const sf::HinfHealthyDesign first = sf::DesignHinfHealthy(model, graph, o);
  if (!first.ok() || !s.reference || !s.LeaderId()) return first;
  const sf::LeaderLaw law = sf::MakeLeaderLaw(model, first.K1);
  o.u0_bound = sf::LeaderInputBound(model, law, s.VehicleById(*s.LeaderId()).x0, s.reference->t, s.reference->y,
                                    s.timing.control_period, s.timing.duration, s.design.ch4->u0_margin);
  if (!(o.u0_bound > 0.0)) o.u0_bound = 1e-9;  // a leader at rest: any positive bound is valid
  return sf::DesignHinfHealthy(model, graph, o);
}

namespace {

sf::ActuatorFault ToActuatorFault(const Fault& f) {
  sf::ActuatorFault a;
  a.actuator = f.actuator;
  a.type = f.type;
  if (f.type == sf::FaultType::kLoe) a.effectiveness = f.effectiveness;
  if (f.type == sf::FaultType::kStuck) a.stuck_value = f.value ? *f.value : std::nan("");
  return a;
}

}  // namespace

std::vector<sf::ActuatorFault> Ch4TrueFaults(const Scenario& s, int vehicle, double t) {
  std::map<int, sf::ActuatorFault> in_force;
  for (const Fault& f : s.faults) {  // file order; faults at the same time apply in that order
    if (f.vehicle != vehicle || f.t > t) continue;
    if (f.type == sf::FaultType::kNone) in_force.erase(f.actuator);
    else in_force[f.actuator] = ToActuatorFault(f);
  }
  std::vector<sf::ActuatorFault> out;
  for (const auto& [k, f] : in_force) out.push_back(f);
  return out;
}

std::vector<sf::ActuatorFault> Ch4ReportedFaults(const Scenario& s, int vehicle, double t) {
  std::vector<sf::ActuatorFault> out = Ch4TrueFaults(s, vehicle, t);
  if (!s.design.ch4) return out;
  for (auto& f : out)
    for (const auto& e : s.design.ch4->estimates) {
      if (e.vehicle != vehicle || e.actuator != f.actuator) continue;
      if (e.effectiveness && f.type == sf::FaultType::kLoe) f.effectiveness = *e.effectiveness;
      if (e.value && f.type == sf::FaultType::kStuck) f.stuck_value = *e.value;
    }
  return out;
}

}  // namespace fdir::scenario
