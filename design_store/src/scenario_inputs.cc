#include "design_store/scenario_inputs.h"

#include <filesystem>

#include "fdir/scenario/graph_checks.h"

namespace fdir::design_store {

namespace sf = supervisor_free;

Ch5DesignInputs Ch5InputsOf(const scenario::Scenario& s) {
  if (!s.design.ch5) throw DesignStoreError("design.method: '" + s.design.method + "' has no chapter-5 design (ch5_switched)");
  const std::vector<int> followers = s.FollowerIds();
  if (followers.empty() || !s.LeaderId()) throw DesignStoreError("vehicles: chapter 5 needs a leader and followers");
  const scenario::Model& model = s.ModelOf(followers.front());
  for (int id : followers) {
    const scenario::Model& other = s.ModelOf(id);
    if (other.A != model.A || other.B != model.B)
      throw DesignStoreError("vehicles: chapter 5 assumes identical agents; vehicle " + std::to_string(id) +
                             " has another model than vehicle " + std::to_string(followers.front()));
  }
  const scenario::Ch5Design& ch5 = *s.design.ch5;
  Ch5DesignInputs in;
  in.A = model.A;
  in.B = model.B;
  in.F = ch5.F;
  in.Q = s.design.Q;
  in.Q2 = ch5.Q2;
  in.epsilon2 = ch5.epsilon2;
  in.method = ch5.k2 == scenario::Ch5Design::K2::kConvexHull ? "hull" : "quad";
  in.M = in.method == "hull" ? ch5.M : 1;
  in.graph_names = s.GraphNames();
  if (in.graph_names.empty()) {
    in.graphs.push_back(scenario::GraphOf(s));
  } else {
    for (const std::string& name : in.graph_names) in.graphs.push_back(s.GraphNamed(name));
  }
  // x0 = ebar^a(t0): virtual states start at the real ones, integral states at zero.
  const sf::SwitchingTopology topology = sf::BuildSwitchingTopology(in.graphs, in.graph_names);
  const int n = static_cast<int>(model.A.rows());
  Eigen::VectorXd xbar(n * static_cast<int>(followers.size()));
  for (size_t i = 0; i < followers.size(); ++i) xbar.segment(static_cast<int>(i) * n, n) = s.VehicleById(followers[i]).x0;
  in.x0 = sf::InitialVirtualError(topology, s.topology.GraphIndexAt(0.0), static_cast<int>(ch5.F.rows()), xbar,
                                  s.VehicleById(*s.LeaderId()).x0);
  return in;
}

std::string Ch5DesignPath(const scenario::Scenario& s) {
  if (s.design.ch5 && !s.design.ch5->design_file.empty()) return s.design.ch5->design_file;
  const std::filesystem::path source(s.source.empty() ? s.name + ".yaml" : s.source);
  const std::string method = s.design.ch5 && s.design.ch5->k2 == scenario::Ch5Design::K2::kConvexHull ? "hull" : "quad";
  return (source.parent_path() / (source.stem().string() + "." + method + ".design.json")).string();
}

}  // namespace fdir::design_store
