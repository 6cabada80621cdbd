// YAML -> Scenario with strict validation. Every check throws ScenarioError
// with the field path (e.g. "vehicles[2].x0") and the offending value, so a
// typo or a wrong dimension is caught before any process of a run starts.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/graph_in_force.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/hinf_consensus.h"

namespace fdir::scenario {
namespace {

std::string Where(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

// A number as the error messages write it (shortest round-trip form).
std::string Number(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  std::string text = out.str();
  std::ostringstream shorter;
  shorter << std::setprecision(6) << value;
  return std::stod(shorter.str()) == value ? shorter.str() : text;
}

std::string Show(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  std::string text = out.c_str();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

// Rejects keys outside `allowed` and requires those in `required`.
void CheckKeys(const YAML::Node& map, const std::string& field, const std::set<std::string>& allowed,
               const std::set<std::string>& required) {
  if (!map.IsMap()) throw ScenarioError(field, "expected a mapping, got '" + Show(map) + "'" + Where(map));
  for (const auto& item : map) {
    const std::string key = item.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ScenarioError(field.empty() ? key : field + "." + key,
                          "unknown field" + Where(item.first) + " (allowed here: " + list + ")");
    }
  }
  for (const auto& key : required)
    if (!map[key]) throw ScenarioError(field.empty() ? key : field + "." + key, "required field is missing");
}


double ReadNumber(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) throw ScenarioError(field, "expected a number, got '" + Show(node) + "'" + Where(node));
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value))
    throw ScenarioError(field, "expected a number, got '" + node.Scalar() + "'" + Where(node));
  if (!std::isfinite(value)) throw ScenarioError(field, "must be finite, got '" + node.Scalar() + "'" + Where(node));
  if (std::fabs(value) > kMaxScenarioMagnitude)
    throw ScenarioError(field, "magnitude at most " + Number(kMaxScenarioMagnitude) + ", got '" + node.Scalar() + "'" + Where(node));
  return value;
}

// Number `value` must lie in [lo, hi]; the error names the field, the limits and the value.
void CheckRange(double value, double lo, double hi, const std::string& field, const std::string& why = "") {
  if (value >= lo && value <= hi) return;
  throw ScenarioError(field, "must be in [" + Number(lo) + ", " + Number(hi) + "]" + (why.empty() ? "" : " (" + why + ")") +
                                 ", got " + Number(value));
}

// Maps anywhere in the document with a key given twice (yaml-cpp keeps the first silently).
void CheckNoDuplicateKeys(const YAML::Node& node, const std::string& field) {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) CheckNoDuplicateKeys(node[i], field + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& item : node) {
    const std::string key = item.first.IsScalar() ? item.first.Scalar() : Show(item.first);
    const std::string here = field.empty() ? key : field + "." + key;
    if (!seen.insert(key).second) throw ScenarioError(here, "duplicate key" + Where(item.first) + ": each key may appear once");
    CheckNoDuplicateKeys(item.second, here);
  }
}

int ReadInt(const YAML::Node& node, const std::string& field) {
  const double value = ReadNumber(node, field);
  if (value != std::floor(value) || std::fabs(value) > 1e9)
    throw ScenarioError(field, "expected an integer, got '" + node.Scalar() + "'" + Where(node));
  return static_cast<int>(value);
}

std::string ReadString(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) throw ScenarioError(field, "expected a string, got '" + Show(node) + "'" + Where(node));
  return node.Scalar();
}

bool ReadBool(const YAML::Node& node, const std::string& field) {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value))
    throw ScenarioError(field, "expected true or false, got '" + Show(node) + "'" + Where(node));
  return value;
}

Eigen::VectorXd ReadVector(const YAML::Node& node, const std::string& field) {
  if (!node.IsSequence()) throw ScenarioError(field, "expected a list of numbers, got '" + Show(node) + "'" + Where(node));
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (size_t i = 0; i < node.size(); ++i)
    v(static_cast<Eigen::Index>(i)) = ReadNumber(node[i], field + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::MatrixXd ReadMatrix(const YAML::Node& node, const std::string& field) {
  if (!node.IsSequence() || node.size() == 0)
    throw ScenarioError(field, "expected a matrix as a list of rows, got '" + Show(node) + "'" + Where(node));
  const size_t rows = node.size();
  size_t cols = 0;
  Eigen::MatrixXd M;
  for (size_t i = 0; i < rows; ++i) {
    const std::string row_field = field + "[" + std::to_string(i) + "]";
    const Eigen::VectorXd row = ReadVector(node[i], row_field);
    if (i == 0) {
      cols = static_cast<size_t>(row.size());
      if (cols == 0) throw ScenarioError(row_field, "a matrix row must not be empty");
      M.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    } else if (static_cast<size_t>(row.size()) != cols) {
      throw ScenarioError(row_field, "has " + std::to_string(row.size()) + " entries, row 0 has " +
                                         std::to_string(cols) + Where(node[i]));
    }
    M.row(static_cast<Eigen::Index>(i)) = row.transpose();
  }
  return M;
}

// "identity", a positive number s (meaning s*I) or a full matrix of size `dim`.
Eigen::MatrixXd ReadWeight(const YAML::Node& node, const std::string& field, int dim, bool must_be_diagonal) {
  Eigen::MatrixXd W;
  if (node.IsScalar() && node.Scalar() == "identity") {
    W = Eigen::MatrixXd::Identity(dim, dim);
  } else if (node.IsScalar()) {
    const double s = ReadNumber(node, field);
    if (s <= 0) throw ScenarioError(field, "a scalar weight must be > 0, got " + node.Scalar());
    W = s * Eigen::MatrixXd::Identity(dim, dim);
  } else {
    W = ReadMatrix(node, field);
    if (W.rows() != dim || W.cols() != dim)
      throw ScenarioError(field, "must be " + std::to_string(dim) + " x " + std::to_string(dim) + ", got " +
                                     std::to_string(W.rows()) + " x " + std::to_string(W.cols()));
  }
  if ((W - W.transpose()).norm() > 1e-12 * (1.0 + W.norm())) throw ScenarioError(field, "must be symmetric");
  if (must_be_diagonal && !W.isDiagonal(0.0))
    throw ScenarioError(field, "must be diagonal (the channel-wise fault designs need a diagonal R)");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(W);
  if (eig.eigenvalues().minCoeff() <= 0)
    throw ScenarioError(field, "must be positive definite (smallest eigenvalue " +
                                   std::to_string(eig.eigenvalues().minCoeff()) + ")");
  return W;
}

void ParseTiming(const YAML::Node& node, Timing* timing) {
  CheckKeys(node, "timing", {"control_period", "duration", "mode", "warp", "max_warp", "lost_timeout", "start_timeout",
                            "plant_timeout"},
            {"control_period", "duration"});
  timing->control_period = ReadNumber(node["control_period"], "timing.control_period");
  if (timing->control_period <= 0) throw ScenarioError("timing.control_period", "must be > 0");
  timing->duration = ReadNumber(node["duration"], "timing.duration");
  if (timing->duration <= 0) throw ScenarioError("timing.duration", "must be > 0");
  if (timing->duration / timing->control_period > 1e8)
    throw ScenarioError("timing.duration", "more than 1e8 control steps");
  if (node["mode"]) timing->mode = ParseTimeMode(ReadString(node["mode"], "timing.mode"));
  if (node["warp"]) {
    timing->warp = ReadNumber(node["warp"], "timing.warp");
    if (timing->warp <= 0) throw ScenarioError("timing.warp", "must be > 0, got " + node["warp"].Scalar());
  }
  if (node["max_warp"]) {
    timing->max_warp = ReadNumber(node["max_warp"], "timing.max_warp");
    if (!(timing->max_warp > 0))
      throw ScenarioError("timing.max_warp", "must be > 0, got " + node["max_warp"].Scalar());
  }
  if (node["lost_timeout"]) {
    timing->lost_timeout = ReadNumber(node["lost_timeout"], "timing.lost_timeout");
    if (timing->lost_timeout <= 0) throw ScenarioError("timing.lost_timeout", "must be > 0");
  }
  if (node["plant_timeout"]) timing->plant_timeout = ReadNumber(node["plant_timeout"], "timing.plant_timeout");
  if (node["start_timeout"]) {
    timing->start_timeout = ReadNumber(node["start_timeout"], "timing.start_timeout");
    if (timing->start_timeout <= 0) throw ScenarioError("timing.start_timeout", "must be > 0");
  }
  CheckTiming(*timing, "timing.");
}

void ParseModels(const YAML::Node& node, std::map<std::string, Model>* models) {
  if (!node.IsMap() || node.size() == 0) throw ScenarioError("models", "expected a mapping of named models");
  for (const auto& item : node) {
    const std::string name = item.first.as<std::string>();
    const std::string field = "models." + name;
    CheckKeys(item.second, field, {"A", "B", "C", "Bw", "u_max"}, {"A", "B"});
    Model model;
    model.name = name;
    model.A = ReadMatrix(item.second["A"], field + ".A");
    if (model.A.rows() != model.A.cols())
      throw ScenarioError(field + ".A", "must be square (n x n), got " + std::to_string(model.A.rows()) + " x " +
                                            std::to_string(model.A.cols()));
    const int n = model.n();
    if (n > 12) throw ScenarioError(field + ".A", "at most 12 states are supported, got " + std::to_string(n));
    model.B = ReadMatrix(item.second["B"], field + ".B");
    if (model.B.rows() != n)
      throw ScenarioError(field + ".B", "must have n = " + std::to_string(n) + " rows, got " +
                                            std::to_string(model.B.rows()));
    if (model.m() > 6) throw ScenarioError(field + ".B", "at most 6 inputs are supported, got " + std::to_string(model.m()));
    if (item.second["C"]) {
      model.C = ReadMatrix(item.second["C"], field + ".C");
      if (model.C.cols() != n)
        throw ScenarioError(field + ".C", "must have n = " + std::to_string(n) + " columns, got " +
                                              std::to_string(model.C.cols()));
    } else {
      model.C = Eigen::MatrixXd::Identity(n, n);
    }
    model.Bw = Eigen::MatrixXd::Zero(n, 0);
    if (item.second["Bw"]) {
      model.Bw = ReadMatrix(item.second["Bw"], field + ".Bw");
      if (model.Bw.rows() != n)
        throw ScenarioError(field + ".Bw", "must have n = " + std::to_string(n) + " rows, got " + std::to_string(model.Bw.rows()));
    }
    if (item.second["u_max"]) {
      model.u_max = ReadVector(item.second["u_max"], field + ".u_max");
      if (model.u_max.size() != model.m())
        throw ScenarioError(field + ".u_max", "must have m = " + std::to_string(model.m()) + " entries, got " +
                                                  std::to_string(model.u_max.size()));
      for (Eigen::Index k = 0; k < model.u_max.size(); ++k)
        if (!(model.u_max(k) > 0) || !std::isfinite(model.u_max(k)))
          throw ScenarioError(field + ".u_max[" + std::to_string(k) + "]",
                              "must be a finite limit > 0, got " + std::to_string(model.u_max(k)));
    }
    (*models)[name] = model;
  }
}

const char* const kCh6Method = "ch6_output_regulation";

// design.method as written (before design is parsed): the vehicles' dimension check depends on it.
std::string PeekMethod(const YAML::Node& root) {
  const YAML::Node design = root["design"];
  if (design && design.IsMap() && design["method"] && design["method"].IsScalar()) return design["method"].Scalar();
  return "ch3_cost";
}

void ParseVehicles(const YAML::Node& node, Scenario* s, bool heterogeneous_allowed) {
  if (!node.IsSequence() || node.size() == 0) throw ScenarioError("vehicles", "expected a non-empty list of vehicles");
  std::set<int> ids;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string field = "vehicles[" + std::to_string(i) + "]";
    CheckKeys(node[i], field, {"id", "role", "model", "x0"}, {"id", "model", "x0"});
    Vehicle v;
    v.id = ReadInt(node[i]["id"], field + ".id");
    if (v.id < 0 || v.id > 63) throw ScenarioError(field + ".id", "must be in 0..63, got " + std::to_string(v.id));
    if (!ids.insert(v.id).second) throw ScenarioError(field + ".id", "duplicate vehicle id " + std::to_string(v.id));
    if (node[i]["role"]) {
      const std::string role = ReadString(node[i]["role"], field + ".role");
      if (role == "leader") v.role = Role::kLeader;
      else if (role == "follower") v.role = Role::kFollower;
      else throw ScenarioError(field + ".role", "'" + role + "' is not a role (expected leader or follower)");
    }
    v.model = ReadString(node[i]["model"], field + ".model");
    if (!s->models.count(v.model)) throw ScenarioError(field + ".model", "no model named '" + v.model + "' in models");
    v.x0 = ReadVector(node[i]["x0"], field + ".x0");
    const int n = s->models.at(v.model).n();
    if (v.x0.size() != n)
      throw ScenarioError(field + ".x0", "expected " + std::to_string(n) + " numbers (model '" + v.model +
                                             "' has n = " + std::to_string(n) + "), got " + std::to_string(v.x0.size()));
    for (Eigen::Index k = 0; k < v.x0.size(); ++k)
      CheckRange(v.x0(k), -kMaxInitialState, kMaxInitialState, field + ".x0[" + std::to_string(k) + "]", "initial states are bounded");
    s->vehicles.push_back(v);
  }
  std::sort(s->vehicles.begin(), s->vehicles.end(), [](const Vehicle& a, const Vehicle& b) { return a.id < b.id; });
  int leaders = 0;
  for (const auto& v : s->vehicles) leaders += v.role == Role::kLeader;
  if (leaders > 1) throw ScenarioError("vehicles", "at most one vehicle may have role leader, found " + std::to_string(leaders));
  // The consensus designs assume identical agents (thesis Assumption 3.1); chapter 6 does not.
  if (heterogeneous_allowed) return;
  const Model& first = s->models.at(s->vehicles.front().model);
  for (const auto& v : s->vehicles) {
    const Model& m = s->models.at(v.model);
    if (m.n() != first.n() || m.m() != first.m())
      throw ScenarioError("vehicles", "vehicle " + std::to_string(v.id) + " uses model '" + v.model +
                                          "' whose dimensions differ from model '" + first.name +
                                          "' (only design.method " + kCh6Method + " takes vehicles of different dimensions)");
  }
}

void ParseLeader(const YAML::Node& node, Scenario* s) {
  CheckKeys(node, "leader", {"reference"}, {"reference"});
  CheckKeys(node["reference"], "leader.reference", {"points"}, {"points"});
  const YAML::Node points = node["reference"]["points"];
  if (!points.IsSequence() || points.size() == 0)
    throw ScenarioError("leader.reference.points", "expected a non-empty list of [t, y...] points");
  const int p = s->ModelOf(*s->LeaderId()).p();
  Reference ref;
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string field = "leader.reference.points[" + std::to_string(i) + "]";
    const Eigen::VectorXd row = ReadVector(points[i], field);
    if (row.size() != p + 1)
      throw ScenarioError(field, "expected [t, y_1..y_" + std::to_string(p) + "] (" + std::to_string(p + 1) +
                                     " numbers: the leader's model has " + std::to_string(p) + " outputs), got " +
                                     std::to_string(row.size()));
    if (!ref.t.empty() && row(0) <= ref.t.back())
      throw ScenarioError(field, "times must increase, " + std::to_string(row(0)) + " follows " + std::to_string(ref.t.back()));
    ref.t.push_back(row(0));
    ref.y.push_back(row.tail(p));
  }
  s->reference = ref;
}

// A list of [from, to] pairs between existing vehicles; no self-loops, no
// duplicates, and (directed) nothing into the leader.
EdgeList ParseEdges(const YAML::Node& edges, const std::string& field, const Scenario& s) {
  if (!edges.IsSequence()) throw ScenarioError(field, "expected a list of [from, to] pairs");
  EdgeList out;
  std::set<std::pair<int, int>> seen;
  const auto leader = s.RootId();  // the leader vehicle or the exo node: it listens to no one
  const bool directed = s.topology.directed;
  for (size_t i = 0; i < edges.size(); ++i) {
    const std::string item = field + "[" + std::to_string(i) + "]";
    if (!edges[i].IsSequence() || edges[i].size() != 2) throw ScenarioError(item, "expected [from, to], got '" + Show(edges[i]) + "'");
    const int from = ReadInt(edges[i][0], item + "[0]");
    const int to = ReadInt(edges[i][1], item + "[1]");
    for (int id : {from, to})
      if (!s.HasVehicle(id) && !(s.exo && id == s.exo->id))
        throw ScenarioError(item, "names vehicle " + std::to_string(id) + ", which is not in vehicles");
    if (from == to) throw ScenarioError(item, "a self-loop [" + std::to_string(from) + ", " + std::to_string(to) + "] is not allowed");
    if (leader && to == *leader && (directed || s.exo))
      throw ScenarioError(item, std::string(s.exo ? "the exo node " : "the leader (vehicle ") + std::to_string(*leader) +
                                    (s.exo ? "" : ")") + " listens to no one: an edge into it is an error");
    std::pair<int, int> key = directed ? std::make_pair(from, to) : std::make_pair(std::min(from, to), std::max(from, to));
    if (!seen.insert(key).second) throw ScenarioError(item, "duplicate edge [" + std::to_string(from) + ", " + std::to_string(to) + "]");
    out.emplace_back(from, to);
  }
  return out;
}

// Graphs go on the wire (GraphState): a short name and at most kMaxGraphEdges edges.
constexpr size_t kMaxGraphNameLength = 31;
constexpr size_t kMaxGraphEdges = 128;
constexpr size_t kMaxSwitches = 10000;

void ParseGraphs(const YAML::Node& node, Scenario* s) {
  if (!node.IsMap() || node.size() == 0) throw ScenarioError("topology.graphs", "expected a mapping of named graphs");
  for (const auto& item : node) {
    NamedGraph g;
    g.name = item.first.as<std::string>();
    const std::string field = "topology.graphs." + g.name;
    if (g.name.empty() || g.name.size() > kMaxGraphNameLength ||
        g.name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") != std::string::npos)
      throw ScenarioError(field, "a graph name is 1.." + std::to_string(kMaxGraphNameLength) +
                                     " characters of letters, digits, '_', '.', '-'");
    CheckKeys(item.second, field, {"edges", "unchecked"}, {"edges"});
    g.edges = ParseEdges(item.second["edges"], field + ".edges", *s);
    if (g.edges.size() > kMaxGraphEdges)
      throw ScenarioError(field + ".edges", "at most " + std::to_string(kMaxGraphEdges) + " edges per graph, got " +
                                                std::to_string(g.edges.size()));
    if (item.second["unchecked"]) g.unchecked = ReadBool(item.second["unchecked"], field + ".unchecked");
    if (!g.unchecked) {
      const std::string problem = TopologyProblem(g.edges, s->topology.directed, s->VehicleIds(), s->RootId());
      if (!problem.empty()) throw ScenarioError(field + ".edges", problem);
    }
    s->topology.graphs.push_back(g);
  }
}

void ParseSchedule(const YAML::Node& node, Scenario* s) {
  Topology& topo = s->topology;
  const double h = s->timing.control_period;
  if (!node.IsSequence() || node.size() == 0)
    throw ScenarioError("topology.schedule", "expected a non-empty list of [t, graph] entries");
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string field = "topology.schedule[" + std::to_string(i) + "]";
    if (!node[i].IsSequence() || node[i].size() != 2) throw ScenarioError(field, "expected [t, graph], got '" + Show(node[i]) + "'");
    GraphSwitch entry;
    entry.t = ReadNumber(node[i][0], field + "[0]");
    const std::string name = ReadString(node[i][1], field + "[1]");
    const auto index = topo.GraphIndex(name);
    if (!index) {
      std::string known;
      for (const auto& g : topo.graphs) known += (known.empty() ? "" : ", ") + g.name;
      throw ScenarioError(field + "[1]", "unknown graph '" + name + "' (topology.graphs has: " + known + ")");
    }
    if (topo.graphs[static_cast<size_t>(*index)].unchecked)
      throw ScenarioError(field + "[1]", "graph '" + name + "' is unchecked (no spanning-tree check) and cannot be scheduled");
    entry.graph = *index;
    if (i == 0 && entry.t != 0.0) throw ScenarioError(field + "[0]", "the schedule starts at t = 0, got " + node[i][0].Scalar());
    // Vehicles subscribe to the next graph's in-neighbours kSubscriptionLead ahead of a switch: a
    // closer switch would leave them no time to match (docs/architecture.md).
    const double min_gap = static_cast<double>(SubscriptionLeadSteps(h)) * h;
    if (i > 0 && entry.t <= topo.schedule.back().t)
      throw ScenarioError(field + "[0]", "times must increase: " + node[i][0].Scalar() + " follows " +
                                             std::to_string(topo.schedule.back().t));
    if (i > 0 && entry.t - topo.schedule.back().t < min_gap - 1e-9)
      throw ScenarioError(field + "[0]", "a switch must follow the previous one by at least the subscription lead time (" +
                                             std::to_string(min_gap) + " s, time to subscribe to the new in-neighbours): " +
                                             node[i][0].Scalar() + " follows " + std::to_string(topo.schedule.back().t));
    topo.schedule.push_back(entry);
  }
}

void ParseTopology(const YAML::Node& node, Scenario* s) {
  CheckKeys(node, "topology", {"directed", "edges", "graphs", "schedule", "period"}, {});
  Topology& topo = s->topology;
  if (node["directed"]) topo.directed = ReadBool(node["directed"], "topology.directed");
  if (node["edges"] && node["graphs"])
    throw ScenarioError("topology.graphs", "topology takes either edges (one graph) or graphs (switching), not both");
  if (!node["edges"] && !node["graphs"]) throw ScenarioError("topology.edges", "required field is missing (or give graphs and a schedule)");
  if (node["edges"]) {
    for (const char* key : {"schedule", "period"})
      if (node[key]) throw ScenarioError(std::string("topology.") + key, std::string("only a switching topology (topology.graphs) takes a ") + key);
    topo.edges = ParseEdges(node["edges"], "topology.edges", *s);
    std::string problem = TopologyProblem(topo, s->VehicleIds(), s->RootId());
    const std::string leader_text = "the leader (vehicle " + std::to_string(s->RootId().value_or(-1)) + ")";
    if (s->exo && problem.find(leader_text) != std::string::npos)
      problem.replace(problem.find(leader_text), leader_text.size(), "the exo node " + std::to_string(s->exo->id));
    if (!problem.empty()) throw ScenarioError("topology", problem);
    return;
  }
  if (!node["schedule"]) throw ScenarioError("topology.schedule", "required with topology.graphs: a list of [t, graph]");
  ParseGraphs(node["graphs"], s);
  ParseSchedule(node["schedule"], s);
  if (node["period"]) {
    topo.period = ReadNumber(node["period"], "topology.period");
    if (*topo.period - topo.schedule.back().t <
        static_cast<double>(SubscriptionLeadSteps(s->timing.control_period)) * s->timing.control_period - 1e-9)
      throw ScenarioError("topology.period", "must exceed the last schedule time " + std::to_string(topo.schedule.back().t) +
                                                 " by at least the subscription lead time (" + std::to_string(kSubscriptionLead) + " s), got " + node["period"].Scalar());
  }
  const size_t switches = topo.Switches(s->timing.duration).size();
  if (switches > kMaxSwitches)
    throw ScenarioError(node["period"] ? "topology.period" : "topology.schedule",
                        std::to_string(switches) + " graph switches within timing.duration; at most " + std::to_string(kMaxSwitches));
  // Code that knows one graph sees the graph in force at t = 0.
  topo.edges = topo.graphs[static_cast<size_t>(topo.schedule.front().graph)].edges;
}

void ParseCh5(const YAML::Node& node, Scenario* s) {
  CheckKeys(node, "design.ch5", {"k2", "M", "F", "epsilon1", "epsilon2", "Q2", "design_file"}, {"F"});
  const Model& model = s->models.at(s->vehicles.front().model);
  Ch5Design d;
  if (node["k2"]) {
    const std::string k2 = ReadString(node["k2"], "design.ch5.k2");
    if (k2 == "quad") d.k2 = Ch5Design::K2::kQuadratic;
    else if (k2 == "hull") d.k2 = Ch5Design::K2::kConvexHull;
    else throw ScenarioError("design.ch5.k2", "'" + k2 + "' is not a K_2 design (expected quad or hull)");
  }
  if (node["M"]) {
    d.M = ReadInt(node["M"], "design.ch5.M");
    if (d.M < 1 || d.M > 8) throw ScenarioError("design.ch5.M", "must be in 1..8, got " + std::to_string(d.M));
  }
  d.F = ReadMatrix(node["F"], "design.ch5.F");
  if (d.F.cols() != model.n())
    throw ScenarioError("design.ch5.F", "must have n = " + std::to_string(model.n()) + " columns, got " + std::to_string(d.F.cols()));
  if (d.F.rows() > model.m())
    throw ScenarioError("design.ch5.F", "has " + std::to_string(d.F.rows()) + " rows; at most m = " + std::to_string(model.m()) +
                                            " integrated outputs keep the augmented agent stabilisable (ch5.md §1.3)");
  if (Eigen::FullPivLU<Eigen::MatrixXd>(d.F).rank() < d.F.rows()) throw ScenarioError("design.ch5.F", "must have full row rank");
  for (const char* key : {"epsilon1", "epsilon2"}) {
    if (!node[key]) continue;
    const std::string field = std::string("design.ch5.") + key;
    const double value = ReadNumber(node[key], field);
    if (value <= 0) throw ScenarioError(field, "must be > 0, got " + node[key].Scalar());
    (std::string(key) == "epsilon1" ? d.epsilon1 : d.epsilon2) = value;
  }
  const int p = static_cast<int>(d.F.rows());
  d.Q2 = node["Q2"] ? ReadWeight(node["Q2"], "design.ch5.Q2", p, false) : Eigen::MatrixXd::Identity(p, p);
  if (node["design_file"]) {
    d.design_file = CheckRelativeInside(ReadString(node["design_file"], "design.ch5.design_file"), "design.ch5.design_file");
  }
  s->design.ch5 = d;
}

// Top-level exo (method ch6_output_regulation): S, R, w0 and the node id that pins vehicles.
void ParseExo(const YAML::Node& node, Scenario* s) {
  CheckKeys(node, "exo", {"id", "S", "R", "w0"}, {"S", "R", "w0"});
  Exo exo;
  if (node["id"]) {
    exo.id = ReadInt(node["id"], "exo.id");
    if (exo.id < 0 || exo.id > 63) throw ScenarioError("exo.id", "must be in 0..63, got " + std::to_string(exo.id));
  }
  if (s->HasVehicle(exo.id))
    throw ScenarioError("exo.id", "is " + std::to_string(exo.id) + ", the id of a vehicle: the exo node needs its own id");
  exo.S = ReadMatrix(node["S"], "exo.S");
  if (exo.S.rows() != exo.S.cols())
    throw ScenarioError("exo.S", "must be square (r x r), got " + std::to_string(exo.S.rows()) + " x " + std::to_string(exo.S.cols()));
  const int r = static_cast<int>(exo.S.rows());
  if (r > 6) throw ScenarioError("exo.S", "at most 6 exo states are supported, got " + std::to_string(r));
  Eigen::EigenSolver<Eigen::MatrixXd> eig(exo.S, false);
  for (Eigen::Index k = 0; k < r; ++k)
    if (eig.eigenvalues()(k).real() < -1e-9)
      throw ScenarioError("exo.S", "has an eigenvalue with negative real part (" + std::to_string(eig.eigenvalues()(k).real()) +
                                       "): the thesis' Assumption 6.1 wants none");
  exo.R = ReadMatrix(node["R"], "exo.R");
  if (exo.R.cols() != r)
    throw ScenarioError("exo.R", "must have r = " + std::to_string(r) + " columns (exo.S is " + std::to_string(r) + " x " +
                                     std::to_string(r) + "), got " + std::to_string(exo.R.cols()));
  for (const auto& v : s->vehicles) {
    const Model& model = s->models.at(v.model);
    if (model.p() != exo.R.rows())
      throw ScenarioError("models." + model.name + ".C",
                          "has " + std::to_string(model.p()) + " outputs, but v = R w has " + std::to_string(exo.R.rows()) +
                              " (exo.R): every vehicle exchanges an output of the exo-system's dimension");
  }
  exo.w0 = ReadVector(node["w0"], "exo.w0");
  if (exo.w0.size() != r)
    throw ScenarioError("exo.w0", "expected r = " + std::to_string(r) + " numbers, got " + std::to_string(exo.w0.size()));
  s->exo = exo;
}

// design.* of method ch6_output_regulation: Q is the m x m output weight, R the input weight of
// each vehicle (identity or a number: s I_{p_i}; a matrix only when every vehicle has p inputs).
void ParseCh6Design(const YAML::Node& node, Scenario* s) {
  if (node["ch5"]) throw ScenarioError("design.ch5", "only method ch5_switched takes ch5 design data");
  if (node["reconfiguration"])
    throw ScenarioError("design.reconfiguration", std::string("method ") + kCh6Method + " has one reconfiguration (P1 + P2): drop this field");
  if (!s->exo) throw ScenarioError("exo", std::string("required with method ") + kCh6Method + " (S, R, w0)");
  if (s->topology.Switching())
    throw ScenarioError("topology.graphs", std::string("method ") + kCh6Method + " takes one graph (topology.edges), not a switching topology");
  const int m = static_cast<int>(s->exo->R.rows()), r = static_cast<int>(s->exo->S.rows());
  s->design.Q = node["Q"] ? ReadWeight(node["Q"], "design.Q", m, false) : Eigen::MatrixXd::Identity(m, m);
  Ch6Design d;
  std::set<int> inputs;
  for (const auto& v : s->vehicles) inputs.insert(s->models.at(v.model).m());
  if (node["R"] && !node["R"].IsScalar() && inputs.size() > 1)
    throw ScenarioError("design.R", "the vehicles have different numbers of inputs: give identity or a number (R = s I_p per vehicle)");
  for (const auto& v : s->vehicles) {
    const int p = s->models.at(v.model).m();
    d.R[v.id] = node["R"] ? ReadWeight(node["R"], "design.R", p, true) : Eigen::MatrixXd::Identity(p, p);
  }
  s->design.R = d.R.begin()->second;
  if (node["ch6"]) {
    const YAML::Node c = node["ch6"];
    CheckKeys(c, "design.ch6", {"q", "eta1", "cost_scale", "kappa", "kappa_factor", "Bc2", "observer_lmi"}, {});
    for (const char* key : {"q", "eta1"}) {
      if (!c[key]) continue;
      const std::string field = std::string("design.ch6.") + key;
      const double value = ReadNumber(c[key], field);
      if (!(value > 0)) throw ScenarioError(field, "must be > 0, got " + c[key].Scalar());
      (std::string(key) == "q" ? d.q : d.eta1) = value;
    }
    if (c["cost_scale"]) {
      d.cost_scale = ReadNumber(c["cost_scale"], "design.ch6.cost_scale");
      if (!(d.cost_scale > 0 && d.cost_scale <= 1))
        throw ScenarioError("design.ch6.cost_scale", "must be in (0, 1], got " + c["cost_scale"].Scalar());
    }
    if (c["kappa"] && !(c["kappa"].IsScalar() && c["kappa"].Scalar() == "auto")) {
      d.kappa = ReadNumber(c["kappa"], "design.ch6.kappa");
      if (!(*d.kappa > 0)) throw ScenarioError("design.ch6.kappa", "must be > 0 or auto, got " + c["kappa"].Scalar());
    }
    if (c["kappa_factor"]) {
      if (d.kappa) throw ScenarioError("design.ch6.kappa_factor", "only used with kappa: auto");
      d.kappa_factor = ReadNumber(c["kappa_factor"], "design.ch6.kappa_factor");
      if (!(d.kappa_factor >= 1)) throw ScenarioError("design.ch6.kappa_factor", "must be >= 1, got " + c["kappa_factor"].Scalar());
    }
    if (c["Bc2"]) {
      d.Bc2 = ReadMatrix(c["Bc2"], "design.ch6.Bc2");
      if (d.Bc2.rows() != r || d.Bc2.cols() != m)
        throw ScenarioError("design.ch6.Bc2", "must be r x m = " + std::to_string(r) + " x " + std::to_string(m) + ", got " +
                                                  std::to_string(d.Bc2.rows()) + " x " + std::to_string(d.Bc2.cols()));
      Eigen::MatrixXd K(r, r * m);
      Eigen::MatrixXd blk = d.Bc2;
      for (int k = 0; k < r; ++k, blk = s->exo->S * blk) K.middleCols(k * m, m) = blk;
      if (Eigen::FullPivLU<Eigen::MatrixXd>(K).rank() < r)
        throw ScenarioError("design.ch6.Bc2", "(exo.S, Bc2) is not controllable: the internal model cannot be driven by e_i");
    }
    if (c["observer_lmi"]) {
      const std::string form = ReadString(c["observer_lmi"], "design.ch6.observer_lmi");
      if (form == "thesis") d.thesis_observer_lmi = true;
      else if (form != "corrected")
        throw ScenarioError("design.ch6.observer_lmi", "'" + form + "' is not an observer LMI form (expected corrected or thesis)");
    }
  }
  s->design.ch6 = d;
}

// design.ch4 (method ch4_hinf): the chapter-4 parameters, and the model checks the method needs
// (a disturbance input Bw not in Im B, identical agents, a leader; C is the output a
// reconfigured agent matches). Estimates are checked against the
// faults in CheckCh4Estimates, once those are read.
void ParseCh4(const YAML::Node& node, Scenario* s) {
  CheckKeys(node, "design.ch4", {"coupling", "c3", "epsilon_Q", "gamma", "gamma_factor", "u0_bound", "u0_margin", "delta0",
                                 "layer_epsilon", "reconfigure", "lmi", "envelope", "estimates"}, {});
  if (!s->LeaderId()) throw ScenarioError("design.method", "ch4_hinf is a leader-follower design: a vehicle needs role leader");
  const Model& model = s->models.at(s->vehicles.front().model);
  for (const auto& v : s->vehicles)
    if (v.model != model.name)
      throw ScenarioError("vehicles", "ch4_hinf needs identical agents: vehicle " + std::to_string(v.id) + " uses model '" + v.model +
                                          "', vehicle " + std::to_string(s->vehicles.front().id) + " uses '" + model.name + "'");
  const std::string mfield = "models." + model.name;
  if (model.Bw.cols() == 0) throw ScenarioError(mfield + ".Bw", "required with method ch4_hinf (the disturbance the design attenuates)");
  const std::string problem = supervisor_free::HinfModelProblem({model.A, model.B, model.C, model.Bw});
  if (!problem.empty()) throw ScenarioError(problem.find("Bw") != std::string::npos ? mfield + ".Bw" : mfield, problem);
  Ch4Design d;
  if (node["coupling"]) {
    const std::string c = ReadString(node["coupling"], "design.ch4.coupling");
    if (c == "closed_form") d.coupling = Ch4Design::Coupling::kClosedForm;
    else if (c == "sdp") d.coupling = Ch4Design::Coupling::kSdp;
    else throw ScenarioError("design.ch4.coupling", "'" + c + "' is not an H2 method (expected closed_form or sdp)");
  }
  auto positive = [&](const char* key, double* out, bool allow_zero = false) {
    if (!node[key]) return;
    const std::string field = std::string("design.ch4.") + key;
    const double value = ReadNumber(node[key], field);
    if (allow_zero ? value < 0 : !(value > 0)) throw ScenarioError(field, std::string("must be ") + (allow_zero ? ">= 0" : "> 0") + ", got " + node[key].Scalar());
    *out = value;
  };
  positive("c3", &d.c3);
  positive("epsilon_Q", &d.epsilon_Q);
  positive("gamma", &d.gamma);
  positive("u0_bound", &d.u0_bound);
  positive("delta0", &d.delta0);
  positive("layer_epsilon", &d.layer_epsilon, true);
  if (node["gamma_factor"]) {
    d.gamma_factor = ReadNumber(node["gamma_factor"], "design.ch4.gamma_factor");
    if (!(d.gamma_factor > 1.0)) throw ScenarioError("design.ch4.gamma_factor", "must be > 1 (gamma_min itself is the boundary), got " + node["gamma_factor"].Scalar());
  }
  if (node["u0_margin"]) {
    d.u0_margin = ReadNumber(node["u0_margin"], "design.ch4.u0_margin");
    if (!(d.u0_margin >= 1.0)) throw ScenarioError("design.ch4.u0_margin", "must be >= 1, got " + node["u0_margin"].Scalar());
  }
  if (node["reconfigure"]) d.reconfigure = ReadBool(node["reconfigure"], "design.ch4.reconfigure");
  if (node["lmi"]) {
    const YAML::Node lmi = node["lmi"];
    CheckKeys(lmi, "design.ch4.lmi", {"regularise", "sigma_u", "gain_bound", "x_lower"}, {});
    if (lmi["regularise"]) d.regularise = ReadBool(lmi["regularise"], "design.ch4.lmi.regularise");
    for (auto [key, out] : {std::pair<const char*, double*>{"sigma_u", &d.sigma_u}, {"gain_bound", &d.gain_bound}, {"x_lower", &d.x_lower}}) {
      if (!lmi[key]) continue;
      const std::string field = std::string("design.ch4.lmi.") + key;
      if (!d.regularise) throw ScenarioError(field, "only the regularised LMI (regularise: true) takes " + std::string(key));
      *out = ReadNumber(lmi[key], field);
      if (!(*out > 0)) throw ScenarioError(field, "must be > 0, got " + lmi[key].Scalar());
    }
  }
  if (node["envelope"]) {
    d.envelope = ReadVector(node["envelope"], "design.ch4.envelope");
    if (d.envelope.size() != model.n())
      throw ScenarioError("design.ch4.envelope", "expected n = " + std::to_string(model.n()) + " numbers, got " + std::to_string(d.envelope.size()));
    if (!(d.envelope.minCoeff() > 0)) throw ScenarioError("design.ch4.envelope", "every entry must be > 0");
  }
  if (node["estimates"]) {
    const YAML::Node list = node["estimates"];
    if (!list.IsSequence()) throw ScenarioError("design.ch4.estimates", "expected a list of {vehicle, actuator, effectiveness | value}");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string field = "design.ch4.estimates[" + std::to_string(i) + "]";
      CheckKeys(list[i], field, {"vehicle", "actuator", "effectiveness", "value"}, {"vehicle", "actuator"});
      Ch4Design::Estimate e;
      e.vehicle = ReadInt(list[i]["vehicle"], field + ".vehicle");
      e.actuator = ReadInt(list[i]["actuator"], field + ".actuator");
      if (list[i]["effectiveness"] && list[i]["value"]) throw ScenarioError(field, "give effectiveness (loe) or value (stuck), not both");
      if (!list[i]["effectiveness"] && !list[i]["value"]) throw ScenarioError(field, "needs effectiveness (loe) or value (stuck)");
      if (list[i]["effectiveness"]) {
        e.effectiveness = ReadNumber(list[i]["effectiveness"], field + ".effectiveness");
        if (!(*e.effectiveness > 0 && *e.effectiveness <= 1))
          throw ScenarioError(field + ".effectiveness", "must be in (0, 1], got " + list[i]["effectiveness"].Scalar());
      }
      if (list[i]["value"]) e.value = ReadNumber(list[i]["value"], field + ".value");
      d.estimates.push_back(e);
    }
  }
  s->design.ch4 = d;
}

// Each design.ch4.estimates entry names a fault of the scenario of the matching type.
void CheckCh4Estimates(const Scenario& s) {
  if (!s.design.ch4) return;
  const auto& list = s.design.ch4->estimates;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string field = "design.ch4.estimates[" + std::to_string(i) + "]";
    const auto& e = list[i];
    const Fault* match = nullptr;
    for (const auto& f : s.faults)
      if (f.vehicle == e.vehicle && f.actuator == e.actuator && f.type != FaultType::kNone) match = &f;
    if (!match)
      throw ScenarioError(field, "no fault of vehicle " + std::to_string(e.vehicle) + " actuator " + std::to_string(e.actuator) + " in faults");
    if (e.effectiveness && match->type != FaultType::kLoe)
      throw ScenarioError(field + ".effectiveness", "the fault it estimates is " + std::string(supervisor_free::ToString(match->type)) + ", not loe");
    if (e.value && match->type != FaultType::kStuck)
      throw ScenarioError(field + ".value", "the fault it estimates is " + std::string(supervisor_free::ToString(match->type)) + ", not stuck");
    for (size_t j = 0; j < i; ++j)
      if (list[j].vehicle == e.vehicle && list[j].actuator == e.actuator)
        throw ScenarioError(field, "a second estimate for vehicle " + std::to_string(e.vehicle) + " actuator " + std::to_string(e.actuator));
  }
}

void ParseDesign(const YAML::Node& node, Scenario* s) {
  CheckKeys(node, "design", {"method", "Q", "R", "reconfiguration", "ch4", "ch5", "ch6", "team_certificate"}, {});
  if (node["reconfiguration"]) {
    const std::string mode = ReadString(node["reconfiguration"], "design.reconfiguration");
    if (mode == "local") s->design.reconfiguration = ReconfigurationMode::kLocal;
    else if (mode == "thesis") s->design.reconfiguration = ReconfigurationMode::kThesis;
    else throw ScenarioError("design.reconfiguration", "'" + mode + "' is not a reconfiguration mode (expected local or thesis)");
  }
  if (node["method"]) s->design.method = ReadString(node["method"], "design.method");
  static const std::set<std::string> kKnown = {"ch3_cost", "ch4_hinf", "ch5_switched", "ch6_output_regulation"};
  if (!kKnown.count(s->design.method))
    throw ScenarioError("design.method", "'" + s->design.method + "' is not a design method (expected ch3_cost, ch4_hinf, ch5_switched or ch6_output_regulation)");
  if (s->design.method != "ch3_cost" && s->design.method != "ch4_hinf" && s->design.method != "ch5_switched" &&
      s->design.method != kCh6Method)
    throw ScenarioError("design.method", "'" + s->design.method + "' is not implemented in this version (available: ch3_cost, ch4_hinf, ch5_switched, ch6_output_regulation)");
  if (s->design.method == kCh6Method) return ParseCh6Design(node, s);
  if (node["ch6"]) throw ScenarioError("design.ch6", std::string("only method ") + kCh6Method + " takes ch6 design data");
  const Model& model = s->models.at(s->vehicles.front().model);
  s->design.Q = node["Q"] ? ReadWeight(node["Q"], "design.Q", model.n(), false) : Eigen::MatrixXd::Identity(model.n(), model.n());
  s->design.R = node["R"] ? ReadWeight(node["R"], "design.R", model.m(), true) : Eigen::MatrixXd::Identity(model.m(), model.m());
  if (s->design.method == "ch5_switched") {
    if (!s->LeaderId()) throw ScenarioError("design.method", "ch5_switched is a leader-follower design: a vehicle needs role leader");
    if (!node["ch5"]) throw ScenarioError("design.ch5", "required with method ch5_switched (at least F)");
    ParseCh5(node["ch5"], s);
  } else if (node["ch5"]) {
    throw ScenarioError("design.ch5", "only method ch5_switched takes ch5 design data");
  }
  if (s->design.method == "ch4_hinf") ParseCh4(node["ch4"] ? node["ch4"] : YAML::Node(YAML::NodeType::Map), s);
  else if (node["ch4"]) throw ScenarioError("design.ch4", "only method ch4_hinf takes ch4 design data");
  if (const YAML::Node tc = node["team_certificate"]) {
    if (s->design.method != "ch3_cost")
      throw ScenarioError("design.team_certificate", "only method ch3_cost has a team certificate");
    CheckKeys(tc, "design.team_certificate", {"min_decay", "gain_bound", "retune_limit", "stuck_compensation"}, {});
    TeamCertificateDesign& t = s->design.team_certificate;
    auto positive = [&](const char* key) {
      const std::string field = std::string("design.team_certificate.") + key;
      const double v = ReadNumber(tc[key], field);
      if (!(v > 0) || !std::isfinite(v)) throw ScenarioError(field, "must be finite and > 0, got " + tc[key].Scalar());
      return v;
    };
    if (tc["min_decay"]) t.min_decay = positive("min_decay");
    if (tc["gain_bound"]) t.gain_bound = positive("gain_bound");
    if (tc["retune_limit"]) t.retune_limit = positive("retune_limit");
    if (const YAML::Node sc = tc["stuck_compensation"]) {
      const std::string v = sc.IsScalar() ? sc.Scalar() : std::string();
      if (v == "choose") t.stuck_compensation = TeamCertificateDesign::StuckCompensation::kChoose;
      else if (v == "always") t.stuck_compensation = TeamCertificateDesign::StuckCompensation::kAlways;
      else if (v == "never") t.stuck_compensation = TeamCertificateDesign::StuckCompensation::kNever;
      else
        throw ScenarioError("design.team_certificate.stuck_compensation", "must be choose, always or never, got '" + Show(sc) + "'");
    }
  }
}

// Chapter 6 has no leader vehicle: the exo-system is the reference and the graph's root.
void ParseExoIfAny(const YAML::Node& root, Scenario* s, bool ch6) {
  if (!ch6) {
    if (root["exo"]) throw ScenarioError("exo", std::string("only method ") + kCh6Method + " takes an exo-system");
    return;
  }
  if (s->LeaderId())
    throw ScenarioError("vehicles", std::string("method ") + kCh6Method + " has no leader vehicle (vehicle " +
                                        std::to_string(*s->LeaderId()) + " has role leader): the exo-system is the reference");
  if (!root["exo"]) throw ScenarioError("exo", std::string("required with method ") + kCh6Method + " (S, R, w0)");
  ParseExo(root["exo"], s);
}

void ParseFaults(const YAML::Node& node, Scenario* s) {
  if (!node.IsSequence()) throw ScenarioError("faults", "expected a list of faults");
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string field = "faults[" + std::to_string(i) + "]";
    CheckKeys(node[i], field, {"t", "vehicle", "actuator", "type", "effectiveness", "value", "delay"},
              {"t", "vehicle", "actuator", "type"});
    Fault f;
    f.t = ReadNumber(node[i]["t"], field + ".t");
    if (f.t < 0 || f.t > s->timing.duration)
      throw ScenarioError(field + ".t", "must lie in the mission [0, " + std::to_string(s->timing.duration) + "], got " + node[i]["t"].Scalar());
    f.vehicle = ReadInt(node[i]["vehicle"], field + ".vehicle");
    if (!s->HasVehicle(f.vehicle)) throw ScenarioError(field + ".vehicle", "no vehicle with id " + std::to_string(f.vehicle));
    const int m = s->ModelOf(f.vehicle).m();
    f.actuator = ReadInt(node[i]["actuator"], field + ".actuator");
    if (f.actuator < 1 || f.actuator > m)
      throw ScenarioError(field + ".actuator", "must be in 1.." + std::to_string(m) + " (actuators are numbered from 1), got " + std::to_string(f.actuator));
    const std::string type = ReadString(node[i]["type"], field + ".type");
    if (const auto parsed = supervisor_free::FaultTypeFromString(type)) f.type = *parsed;
    else throw ScenarioError(field + ".type", "'" + type + "' is not a fault type (expected loe, outage, stuck or clear)");
    if (node[i]["effectiveness"]) {
      if (f.type != FaultType::kLoe) throw ScenarioError(field + ".effectiveness", "only a loe fault takes an effectiveness");
      f.effectiveness = ReadNumber(node[i]["effectiveness"], field + ".effectiveness");
    } else if (f.type == FaultType::kLoe) {
      throw ScenarioError(field + ".effectiveness", "a loe fault needs an effectiveness in (0, 1]");
    }
    if (f.type == FaultType::kLoe && !(f.effectiveness > 0.0 && f.effectiveness <= 1.0))
      throw ScenarioError(field + ".effectiveness", "must be in (0, 1], got " + node[i]["effectiveness"].Scalar());
    if (node[i]["value"]) {
      if (f.type != FaultType::kStuck) throw ScenarioError(field + ".value", "only a stuck fault takes a value");
      f.value = ReadNumber(node[i]["value"], field + ".value");
      CheckRange(*f.value, -kMaxCommand, kMaxCommand, field + ".value", "a stuck command is bounded");
    }
    if (node[i]["delay"]) {
      f.delay = ReadNumber(node[i]["delay"], field + ".delay");
      if (*f.delay < 0) throw ScenarioError(field + ".delay", "must be >= 0, got " + node[i]["delay"].Scalar());
      CheckRange(*f.delay, 0, s->timing.duration, field + ".delay", "at most timing.duration");
    }
    s->faults.push_back(f);
  }
}

void ParseDisturbance(const YAML::Node& node, Scenario* s) {
  CheckKeys(node, "disturbance", {"measurement_noise_std", "current_intensity", "seed"}, {});
  const int n = s->models.at(s->vehicles.front().model).n();
  Disturbance& d = s->disturbance;
  d.measurement_noise_std = Eigen::VectorXd::Zero(n);
  if (node["measurement_noise_std"]) {
    const YAML::Node std_node = node["measurement_noise_std"];
    if (std_node.IsScalar()) {
      d.measurement_noise_std.setConstant(ReadNumber(std_node, "disturbance.measurement_noise_std"));
    } else {
      for (const auto& v : s->vehicles)
        if (s->models.at(v.model).n() != n)
          throw ScenarioError("disturbance.measurement_noise_std", "the vehicles have different state dimensions: give one number");
      d.measurement_noise_std = ReadVector(std_node, "disturbance.measurement_noise_std");
      if (d.measurement_noise_std.size() != n)
        throw ScenarioError("disturbance.measurement_noise_std", "expected one number or " + std::to_string(n) +
                                                                     " (one per state), got " + std::to_string(d.measurement_noise_std.size()));
    }
    if (d.measurement_noise_std.minCoeff() < 0) throw ScenarioError("disturbance.measurement_noise_std", "must be >= 0");
    CheckRange(d.measurement_noise_std.maxCoeff(), 0, kMaxNoiseLevel, "disturbance.measurement_noise_std");
  }
  if (node["current_intensity"]) {
    d.current_intensity = ReadNumber(node["current_intensity"], "disturbance.current_intensity");
    if (d.current_intensity < 0) throw ScenarioError("disturbance.current_intensity", "must be >= 0");
    CheckRange(d.current_intensity, 0, kMaxNoiseLevel, "disturbance.current_intensity");
    if (d.current_intensity > 0)
      for (const auto& v : s->vehicles)
        if (s->models.at(v.model).Bw.cols() == 0)
          throw ScenarioError("disturbance.current_intensity", "is > 0 but model '" + v.model + "' has no Bw");
  }
  if (node["seed"]) {
    const int seed = ReadInt(node["seed"], "disturbance.seed");
    if (seed < 0) throw ScenarioError("disturbance.seed", "must be >= 0");
    d.seed = static_cast<uint64_t>(seed);
  }
}

void ParseFdi(const YAML::Node& node, Scenario* s) {
  CheckKeys(node, "fdi", {"mode", "delay", "severity_error", "excitation"}, {});
  if (node["mode"]) {
    const std::string mode = ReadString(node["mode"], "fdi.mode");
    if (mode == "estimator") s->fdi.mode = FdiMode::kEstimator;
    else if (mode == "oracle") s->fdi.mode = FdiMode::kOracle;
    else throw ScenarioError("fdi.mode", "'" + mode + "' is not an FDI mode (expected estimator or oracle)");
  }
  if (node["delay"]) {
    s->fdi.delay = ReadNumber(node["delay"], "fdi.delay");
    if (s->fdi.delay < 0) throw ScenarioError("fdi.delay", "must be >= 0");
    CheckRange(s->fdi.delay, 0, s->timing.duration, "fdi.delay", "at most timing.duration");
  }
  if (node["severity_error"]) {
    s->fdi.severity_error = ReadNumber(node["severity_error"], "fdi.severity_error");
    // The oracle reports effectiveness * (1 + e): |e| >= 1 would report a lost or doubled channel.
    if (!(std::fabs(s->fdi.severity_error) < 1))
      throw ScenarioError("fdi.severity_error", "must satisfy |e| < 1 (a relative error of the reported severity), got " +
                                                    node["severity_error"].Scalar());
  }
  if (node["excitation"]) {
    s->fdi.excitation = ReadBool(node["excitation"], "fdi.excitation");
    if (s->fdi.excitation && s->fdi.mode != FdiMode::kEstimator)
      throw ScenarioError("fdi.excitation", "true needs fdi.mode: estimator (the oracle adds no dither)");
  } else if (s->fdi.mode != FdiMode::kEstimator) {
    s->fdi.excitation = false;  // the default is the estimator's
  }
}

}  // namespace

Scenario ParseScenario(const std::string& yaml_text, const std::string& origin) {
  try {
    YAML::Node root;
    try {
      root = YAML::Load(yaml_text);
    } catch (const YAML::Exception& e) {
      throw ScenarioError("(yaml)", std::string("not valid YAML: ") + e.what());
    }
    CheckNoDuplicateKeys(root, "");
    CheckKeys(root, "", {"name", "timing", "models", "vehicles", "leader", "topology", "design", "faults", "fdi", "disturbance", "exo",
                         "security"},
              {"name", "timing", "models", "vehicles", "topology"});
    Scenario s;
    s.name = ReadString(root["name"], "name");
    // The name reaches file names, plot titles and logs: letters, digits and _ . - only, so that no
    // character of it can mean anything to a shell, an interpreter or a path.
    if (s.name.empty() || s.name.size() > kMaxScenarioNameLength ||
        s.name.find_first_not_of(kScenarioNameCharacters) != std::string::npos || s.name.front() == '.')
      throw ScenarioError("name", "must be 1.." + std::to_string(kMaxScenarioNameLength) +
                                      " characters of [A-Za-z0-9_.-], not starting with '.', got '" + Show(root["name"]) + "'");
    ParseTiming(root["timing"], &s.timing);
    ParseModels(root["models"], &s.models);
    const bool ch6 = PeekMethod(root) == kCh6Method;
    ParseVehicles(root["vehicles"], &s, ch6);
    ParseExoIfAny(root, &s, ch6);
    if (s.LeaderId() && !root["leader"]) throw ScenarioError("leader", "required when a vehicle has role leader");
    if (!s.LeaderId() && root["leader"]) throw ScenarioError("leader", "given, but no vehicle has role leader");
    if (root["leader"]) ParseLeader(root["leader"], &s);
    ParseTopology(root["topology"], &s);
    ParseDesign(root["design"] ? root["design"] : YAML::Node(YAML::NodeType::Map), &s);
    if (root["faults"]) ParseFaults(root["faults"], &s);
    CheckCh4Estimates(s);
    if (root["fdi"]) ParseFdi(root["fdi"], &s);
    ParseDisturbance(root["disturbance"] ? root["disturbance"] : YAML::Node(YAML::NodeType::Map), &s);
    if (root["security"]) {
      CheckKeys(root["security"], "security", {"folder"}, {"folder"});
      s.security = Security{CheckRelativeInside(ReadString(root["security"]["folder"], "security.folder"), "security.folder")};
    }
    return s;
  } catch (const ScenarioError& e) {
    throw ScenarioError(origin + ": " + e.field(), e.problem());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin, std::string("invalid YAML: ") + e.what());
  }
}

Scenario LoadScenario(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ScenarioError(path, "is a folder, not a scenario file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, "cannot read the scenario file");
  // At most the limit and one byte is read, whatever the file is (a FIFO, /dev/zero, a huge file).
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMaxScenarioBytes)
    throw ScenarioError(path, "the scenario file is larger than " + std::to_string(kMaxScenarioBytes) +
                                  " bytes (the limit of a scenario); nothing of it was parsed");
  Scenario s = ParseScenario(text, path);
  s.source = path;
  const std::string parent = std::filesystem::path(path).parent_path().string();
  const std::string folder = parent.empty() ? "." : parent;
  try {
    if (s.design.ch5 && !s.design.ch5->design_file.empty())
      s.design.ch5->design_file = ResolveInside(folder, s.design.ch5->design_file, "design.ch5.design_file");
    if (s.security) s.security->folder = ResolveInside(folder, s.security->folder, "security.folder");
  } catch (const ScenarioError& e) {
    throw ScenarioError(path + ": " + e.field(), e.problem());
  }
  return s;
}

void CheckTiming(const Timing& t, const std::string& prefix) {
  CheckRange(t.control_period, 1e-4, t.duration, prefix + "control_period", "at least 0.1 ms and at most timing.duration");
  CheckRange(t.warp, 1e-3, kMaxWarp, prefix + "warp");
  CheckRange(t.max_warp, 0, kMaxWarp, prefix + "max_warp");
  CheckRange(t.lost_timeout, 1e-3, kMaxWaitSeconds, prefix + "lost_timeout", "wall seconds");
  CheckRange(t.start_timeout, 1e-3, kMaxWaitSeconds, prefix + "start_timeout", "wall seconds");
  // At least three of the plant's 0.1 s heartbeats.
  CheckRange(t.plant_timeout, 0.3, kMaxWaitSeconds, prefix + "plant_timeout", "wall seconds, at least 0.3");
}

std::string CheckRelativeInside(const std::string& text, const std::string& field) {
  if (text.empty()) throw ScenarioError(field, "must not be empty");
  if (text.find('\0') != std::string::npos) throw ScenarioError(field, "contains a NUL character");
  const std::filesystem::path p(text);
  if (p.has_root_path())
    throw ScenarioError(field, "'" + text + "' is absolute: give a path relative to the scenario's folder");
  const std::filesystem::path normal = p.lexically_normal();
  if (normal.empty() || normal == "." || *normal.begin() == "..")
    throw ScenarioError(field, "'" + text + "' leaves the scenario's folder: give a path inside it (no '..' out of it)");
  return normal.string();
}

std::string ResolveInside(const std::string& base, const std::string& relative, const std::string& field) {
  namespace fs = std::filesystem;
  const fs::path inside = CheckRelativeInside(relative, field);
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(base), ec);
  if (ec) throw ScenarioError(field, "cannot resolve the folder '" + base + "': " + ec.message());
  const fs::path full = fs::weakly_canonical(root / inside, ec);  // follows the links that exist
  if (ec) throw ScenarioError(field, "cannot resolve '" + relative + "': " + ec.message());
  const fs::path rel = full.lexically_relative(root);
  if (rel.empty() || *rel.begin() == ".." || rel == ".")
    throw ScenarioError(field, "'" + relative + "' leads outside '" + base + "' through a symbolic link (to " + full.string() + ")");
  return (fs::path(base) / inside).lexically_normal().string();
}

}  // namespace fdir::scenario
