#include "fdir/agent/laws/ch6_regulation_law.h"

#include <fmt/format.h>
#include <stdexcept>

#include "supervisor_free/design_error.h"

namespace fdir::agent {

namespace sf = supervisor_free;

Ch6RegulationLaw::Ch6RegulationLaw(const scenario::Scenario& scenario, int vehicle_id)
    : problem_(scenario::Ch6ProblemOf(scenario)), id_(vehicle_id) {
  const auto it = std::find(problem_.team.ids.begin(), problem_.team.ids.end(), vehicle_id);
  if (it == problem_.team.ids.end())
    throw sf::DesignError("Ch6RegulationLaw: vehicle " + std::to_string(vehicle_id) + " is not in the team");
  index_ = static_cast<int>(it - problem_.team.ids.begin());
  // Every vehicle computes the same fault-free designs from the same scenario (deterministic);
  // it applies its own and keeps its neighbours' for its local certificates.
  team_ = sf::DesignTeamRegulation(problem_.team,
                                   std::vector<std::vector<sf::ActuatorFault>>(static_cast<size_t>(problem_.team.size())),
                                   problem_.weights, problem_.options);
  if (!team_.ok()) throw sf::DesignError("Ch6RegulationLaw: healthy design: " + team_.reason);
  sampled_ = sf::DiscretizeRegulationController(team_.controllers[static_cast<size_t>(index_)], problem_.control_period);
  if (sampled_.status != sf::RegulationStatus::kOk) throw sf::DesignError("Ch6RegulationLaw: " + sampled_.reason);
  const std::vector<int> members = sf::LocalMembers(problem_.team, index_);
  const sf::RegulationCertificate local = sf::CertifyRegulation(problem_.team, team_.designs, members);
  // A period the sampled loop of the vehicle and its neighbours cannot take is refused before the
  // run (run_scenario checks the whole team the same way; an agent started by hand checks here).
  std::vector<sf::TruePlantInput> assumed;
  for (int i = 0; i < problem_.team.size(); ++i)
    assumed.push_back(sf::PlantAssumedBy(problem_.team.vehicles[static_cast<size_t>(i)], team_.designs[static_cast<size_t>(i)]));
  const sf::SampledLoopCheck period =
      sf::CheckControlPeriod(problem_.team, team_.controllers, assumed, members, problem_.control_period);
  if (!period.certified()) throw sf::DesignError("Ch6RegulationLaw: timing.control_period: " + period.reason);
  certificate_ = local.margin;
  xc_ = Eigen::VectorXd::Zero(sampled_.Phi.rows());
  description_ = fmt::format("chapter-6 internal-model controller (P1 + P2, kappa {:.4g}, mu_i {:.4g}), local max Re eig "
                             "{:.4f}, team {:.4f}, stiffness {:.1f} 1/s, exact over h = {} s",
                             problem_.options.kappa, design().mu, certificate_, team_.certificate.margin,
                             sampled_.stiffness, problem_.control_period);
}

SharedState Ch6RegulationLaw::Share(const Eigen::VectorXd& x, double) const {
  const Eigen::MatrixXd& C = problem_.team.vehicles[static_cast<size_t>(index_)].C;
  Eigen::VectorXd shared(2 * C.rows());
  shared << C * x, sampled_.Chat * xc_;
  return {shared, std::nullopt};
}

ControlOutput Ch6RegulationLaw::Step(const LawInput& in) {
  const sf::RegulationTeam& team = problem_.team;
  const Eigen::Index m = team.m();
  const Eigen::VectorXd y = team.vehicles[static_cast<size_t>(index_)].C * in.x;
  Eigen::VectorXd e = team.LL(index_, index_) * y, s = Eigen::VectorXd::Zero(m);
  for (const Eigen::VectorXd& nb : in.neighbours) {
    if (nb.size() != 2 * m)
      throw std::invalid_argument("Ch6RegulationLaw: a neighbour shared " + std::to_string(nb.size()) +
                                  " numbers, expected [y; yhat] of 2 m = " + std::to_string(2 * m));
    e -= nb.head(m);  // g_ij = 1: LL_ij = -1
    s += nb.tail(m);
  }
  if (team.pinning(index_) != 0.0) {
    // v = R w from the exo state that arrived (Ch6ExoLaw), never evaluated here.
    if (!in.x_leader)
      throw std::runtime_error("Ch6RegulationLaw: vehicle " + std::to_string(id_) + " is pinned but no exo state w arrived for t = " +
                               std::to_string(in.t) + " s: it cannot form its regulation error (is the exo-system running?)");
    if (in.x_leader->size() != team.r())
      throw std::invalid_argument("Ch6RegulationLaw: vehicle " + std::to_string(id_) + ": the exo state has " +
                                  std::to_string(in.x_leader->size()) + " numbers, expected r = " + std::to_string(team.r()));
    e -= team.exo.R * *in.x_leader;
    ++exo_samples_;
  }
  ControlOutput out;
  out.e = e;
  out.u_feedback = sampled_.Cc * xc_;
  out.u = sf::StepRegulationController(sampled_, xc_, e, s);
  return out;
}

sf::ReconfigurationResult Ch6RegulationLaw::Reconfigure(const fdi::FaultReport& report) {
  std::vector<sf::ActuatorFault> faults;
  for (const sf::ActuatorFault& f : report.faults)
    if (f.type != sf::FaultType::kNone) faults.push_back(f);
  const sf::RegulationReconfiguration r =
      sf::ReconfigureRegulationVehicle(problem_.team, team_, index_, faults, problem_.weights[static_cast<size_t>(index_)],
                                       problem_.options, problem_.control_period);
  sf::ReconfigurationResult result;
  result.solve_ms = r.solve_us / 1000.0;
  result.message = r.reason;
  result.certificate.margin = r.certificate.margin;
  result.certificate.certified = r.ok();
  result.status = r.ok() ? sf::DesignStatus::kCertified : sf::DesignStatus::kUncertified;
  if (!r.ok()) return result;
  const sf::SampledRegulationController next = sf::DiscretizeRegulationController(r.controller, problem_.control_period);
  if (next.status != sf::RegulationStatus::kOk) {
    result.status = sf::DesignStatus::kUncertified;
    result.message = next.reason;
    return result;
  }
  // The controller state keeps its value (its size n_i + r does not change).
  team_.designs[static_cast<size_t>(index_)] = r.design;
  team_.controllers[static_cast<size_t>(index_)] = r.controller;
  sampled_ = next;
  certificate_ = r.certificate.margin;
  result.K = sampled_.Cc;
  result.P = r.design.P;
  return result;
}

runtime::LoopInForce Ch6RegulationLaw::Loop() const { return {sampled_.Cc, design().P, certificate_}; }

}  // namespace fdir::agent
