#include "fdir/agent/laws/ch4_follower_law.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "fdir/scenario/ch4_inputs.h"
#include "supervisor_free/hinf_consensus.h"
#include "supervisor_free/hinf_set_reconfiguration.h"

namespace fdir::agent {

namespace sf = supervisor_free;

Ch4FollowerLaw::Ch4FollowerLaw(const scenario::Scenario& scenario, int vehicle_id) : scenario_(scenario), id_(vehicle_id) {
  model_ = scenario::Ch4Model(scenario);
  const sf::HinfHealthyDesign healthy = scenario::Ch4HealthyDesign(scenario);
  if (!healthy.ok())
    throw std::runtime_error("chapter-4 healthy design: " + std::string(sf::ToString(healthy.status)) + ": " + healthy.reason);
  const double h = scenario.timing.control_period;
  const sf::SampledDataCheck sampled = sf::CheckSampledData(model_, healthy, h);
  if (!sampled.ok())
    throw std::runtime_error(fmt::format("timing.control_period = {} s is too long for the chapter-4 design (sampled loops: xi {:.4f}, "
                                         "auxiliary {:.4f}, boundary layer {:.4f}); the limit is {:.5f} s",
                                         h, sampled.xi_loop_radius, sampled.auxiliary_radius, sampled.layer_radius,
                                         sf::MaxControlPeriod(model_, healthy)));
  const auto it = std::find(healthy.ids.begin(), healthy.ids.end(), vehicle_id);
  if (it == healthy.ids.end()) throw std::runtime_error("vehicle " + std::to_string(vehicle_id) + " is not a follower of the graph");
  law_.gains = healthy.AgentGains(static_cast<int>(it - healthy.ids.begin()));
  P_ = healthy.P;
  zoh_ = sf::DiscretizeZeroOrderHold(model_.A, model_.B, h);
  x_a_ = scenario.VehicleById(vehicle_id).x0;  // x_i^a(0) = x_i(0)
  certificate_ = healthy.certificate.xi_loop_max_real;
  description_ = fmt::format("chapter-4 H-infinity design (gamma {:.5f} = {:.2f} gamma_min, c3 {:.3g}, c_i0 {:.2f}, layer {:.3g}), "
                             "xi loop max Re eig {:.4f}, auxiliary loop {:.4f}, sampled radii {:.5f}/{:.5f}/{:.5f} at h = {} s",
                             healthy.gamma, healthy.gamma / healthy.gamma_search.gamma_min, healthy.c3, law_.gains.c0,
                             law_.gains.layer_width, certificate_, healthy.certificate.auxiliary_loop.margin,
                             sampled.xi_loop_radius, sampled.auxiliary_radius, sampled.layer_radius, h);
}

SharedState Ch4FollowerLaw::Share(const Eigen::VectorXd&, double) const { return {x_a_, std::nullopt}; }

ControlOutput Ch4FollowerLaw::Step(const LawInput& in) {
  const Eigen::VectorXd e_a = sf::AuxiliaryConsensusError(x_a_, in.neighbours, in.x_leader ? &*in.x_leader : nullptr);
  const Eigen::VectorXd u_a = sf::AuxiliaryInput(law_.gains, e_a);
  const Eigen::VectorXd xi = in.x - x_a_;
  ControlOutput out;
  out.e = xi;  // telemetry: the tracking error, the part a fault perturbs (e^a never sees one)
  out.u = law_.Command(xi, u_a);
  out.u_feedback = out.u - (law_.reconfigured ? law_.Command(Eigen::VectorXd::Zero(xi.size()), u_a) : u_a);
  x_a_ = zoh_.Ad * x_a_ + zoh_.Bd * u_a;
  return out;
}

sf::ReconfigurationResult Ch4FollowerLaw::Reconfigure(const fdi::FaultReport& report) {
  sf::ReconfigurationResult result;
  result.status = sf::DesignStatus::kUncertified;
  result.mode_used = sf::ReconfigurationMode::kLocal;
  result.certificate.margin = certificate_;
  const scenario::Ch4Design& d = *scenario_.design.ch4;
  if (!d.reconfigure) {
    result.message = "design.ch4.reconfigure is false: the healthy law stays in force (scenario 1)";
    return result;
  }
  // Oracle FDI: design.ch4.estimates stand for an FDI that reports those severities (scenario 3).
  std::vector<sf::ActuatorFault> faults = report.faults;
  if (scenario_.fdi.mode == scenario::FdiMode::kOracle)
    for (auto& f : faults)
      for (const auto& e : d.estimates) {
        if (e.vehicle != id_ || e.actuator != f.actuator) continue;
        if (e.effectiveness && f.type == sf::FaultType::kLoe) f.effectiveness = *e.effectiveness;
        if (e.value && f.type == sf::FaultType::kStuck) f.stuck_value = *e.value;
      }
  // A certified re-design (plain or for sets) becomes the law in force; a refused one changes nothing.
  auto adopt = [&](const auto& r) {
    result.solve_ms = r.design.solve_ms;
    result.message = r.reason;
    if (!r.applied) return false;
    law_ = r.law;
    certificate_ = r.design.closed_loop_max_real;
    result.status = sf::DesignStatus::kCertified;
    result.certificate.margin = certificate_;
    result.certificate.certified = true;
    result.K = Loop().K;
    return true;
  };
  if (!report.sets.empty()) {
    // The own FDI named sets it cannot separate (thrusters 1 = 3, 2 = 4): a law valid for every
    // open hypothesis, or the law in force (docs/design/ch4.md §11).
    const sf::HinfSetReconfigureResult r =
        sf::ReconfigureHinfAgentForSets(model_, law_, faults, report.sets, scenario::Ch4ReconfigurationOptions(scenario_));
    if (adopt(r)) result.B_eff = r.B_eff;
    return result;
  }
  const sf::HinfReconfigureResult r = sf::ReconfigureHinfAgent(model_, law_, faults, scenario::Ch4ReconfigurationOptions(scenario_));
  if (adopt(r)) result.B_eff = sf::EffectiveInputMatrix(model_.B, r.design.channels);
  return result;
}

runtime::LoopInForce Ch4FollowerLaw::Loop() const {
  if (!law_.reconfigured) return {law_.gains.K1, P_, certificate_};
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(model_.B.cols(), model_.A.rows());
  for (size_t r = 0; r < law_.working.size(); ++r) K.row(law_.working[r]) = law_.K1r.row(static_cast<Eigen::Index>(r));
  return {K, P_, certificate_};
}

}  // namespace fdir::agent
