#include "fdir/agent/laws/ch4_leader_law.h"

#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "fdir/scenario/ch4_inputs.h"

namespace fdir::agent {

namespace sf = supervisor_free;

Ch4LeaderLaw::Ch4LeaderLaw(const scenario::Scenario& scenario, int vehicle_id) : scenario_(scenario) {
  if (!scenario.reference) throw std::runtime_error("leader.reference: the chapter-4 leader law needs an output reference");
  const sf::HinfModel model = scenario::Ch4Model(scenario);
  const sf::HinfHealthyDesign healthy = scenario::Ch4HealthyDesign(scenario);
  if (!healthy.ok())
    throw std::runtime_error("chapter-4 healthy design (leader " + std::to_string(vehicle_id) +
                             "): " + std::string(sf::ToString(healthy.status)) + ": " + healthy.reason);
  law_ = sf::MakeLeaderLaw(model, healthy.K1);
  // Hurwitz margin of the leader's own loop A + B K_0 (the start-up handshake reports it).
  const Eigen::MatrixXd Acl = model.A + model.B * law_.K0;
  certificate_ = Acl.eigenvalues().real().maxCoeff();
  if (!(certificate_ < 0.0))
    throw std::runtime_error(fmt::format("chapter-4 leader law: A + B K0 is not Hurwitz (max Re eig {:.4g})", certificate_));
  description_ = fmt::format("chapter-4 leader law u0 = K1 x0 + F0 r: max Re eig(A + B K0) {:.4f}, regulator residual {:.2e}",
                             certificate_, law_.regulator_residual);
}

Eigen::VectorXd Ch4LeaderLaw::Command(const Eigen::VectorXd& x, double t) const {
  return law_.K0 * x + law_.F0 * scenario_.reference->Evaluate(t);
}

SharedState Ch4LeaderLaw::Share(const Eigen::VectorXd& x, double t) const { return {x, Command(x, t)}; }

ControlOutput Ch4LeaderLaw::Step(const LawInput& in) {
  ControlOutput out;
  out.u = Command(in.x, in.t);
  // Reference-tracking error x_0 - Pi r: u_0 = K_0 (x_0 - Pi r) + Gamma r.
  out.e = in.x - law_.Pi * scenario_.reference->Evaluate(in.t);
  out.u_feedback = law_.K0 * out.e;
  return out;
}

sf::ReconfigurationResult Ch4LeaderLaw::Reconfigure(const fdi::FaultReport&) {
  throw std::logic_error("the leader does not reconfigure");
}

runtime::LoopInForce Ch4LeaderLaw::Loop() const {
  return {law_.K0, Eigen::MatrixXd::Zero(law_.K0.cols(), law_.K0.cols()), certificate_};
}

}  // namespace fdir::agent
