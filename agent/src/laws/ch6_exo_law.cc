#include "fdir/agent/laws/ch6_exo_law.h"

#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/graph.h"

namespace fdir::agent {

Ch6ExoLaw::Ch6ExoLaw(const scenario::Scenario& scenario) {
  if (!scenario.exo)
    throw std::invalid_argument("Ch6ExoLaw: scenario '" + scenario.name + "' has no exo-system: no top-level exo entry");
  S_ = scenario.exo->S;
  w0_ = scenario.exo->w0;
  const supervisor_free::Graph graph = scenario::GraphOf(scenario);
  for (int id : scenario.FollowerIds())
    if (supervisor_free::LocalRowsOf(graph, id).pinning > 0) pinned_.push_back(id);
  if (pinned_.empty())
    throw std::invalid_argument("Ch6ExoLaw: the exo node " + std::to_string(scenario.exo->id) +
                                " is heard by no vehicle (topology.edges has no edge [" + std::to_string(scenario.exo->id) +
                                ", i])");
  std::string list;
  for (int id : pinned_) list += (list.empty() ? "" : ", ") + std::to_string(id);
  description_ = "exo-system w' = S w (r = " + std::to_string(S_.rows()) + "), shares w(t) = e^{S t} w0 with vehicle(s) " + list;
}

SharedState Ch6ExoLaw::Share(const Eigen::VectorXd&, double t) const {
  // The same expression the pinned vehicles evaluated before the exo-system was on the wire.
  return {(S_ * t).exp() * w0_, std::nullopt};
}

ControlOutput Ch6ExoLaw::Step(const LawInput&) { return {}; }

supervisor_free::ReconfigurationResult Ch6ExoLaw::Reconfigure(const fdi::FaultReport&) {
  throw std::logic_error("the exo-system does not reconfigure");
}

}  // namespace fdir::agent
