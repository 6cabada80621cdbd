// The scenario contract of docs/scenario-format.md as C++ values.
//
// A Scenario is what every process of a run reads at start-up: the plant takes
// the models, initial states and faults; an agent takes its own model, the
// design weights and the graph information the thesis lets it know; the
// monitor takes the weights and the names. Loading validates everything before
// any process starts: every error names the offending field.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"
#include "supervisor_free/graph.h"

namespace fdir::scenario {

/// Thrown for any invalid scenario; what() reads "<file>: <field>: <problem>".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& field, const std::string& problem)
      : std::runtime_error(field + ": " + problem), field_(field), problem_(problem) {}
  const std::string& field() const { return field_; }
  /// what() without the field (kept apart: a field may hold any byte, NUL included).
  const std::string& problem() const { return problem_; }

 private:
  std::string field_;
  std::string problem_;
};

enum class TimeMode { kLockstep, kRealtime };
std::string TimeModeName(TimeMode mode);
/// "lockstep" | "realtime". @throws ScenarioError naming `field`.
TimeMode ParseTimeMode(const std::string& text, const std::string& field = "timing.mode");

struct Timing {
  double control_period = 0.0;  // s, > 0
  double duration = 0.0;        // s, > 0, a whole number of periods (rounded to nearest)
  TimeMode mode = TimeMode::kLockstep;
  double warp = 1.0;            // realtime: simulated seconds per wall second
  // lockstep: at most this many simulated seconds per wall second (0: as fast as the
  // team answers). Only the pace changes, never the numbers: for watching a run, and
  // for tests whose operator commands must reach a run that is still going.
  double max_warp = 0.0;
  double lost_timeout = 5.0;    // lockstep: wall seconds without a command before a vehicle is lost
  double start_timeout = 60.0;  // wall seconds for every process to discover the others
  // Wall seconds without the plant's RunStatus (a heartbeat every 0.1 s) before a process
  // takes the plant for dead. Raise it on a machine so loaded that heartbeats come late.
  double plant_timeout = 0.7;
  long Steps() const;           // number of control steps in the mission
  /// First control step at or after time t (the step a change at t acts from).
  long StepAt(double t) const;
};

/// x' = A x + B u + Bw w, y = C x.
struct Model {
  std::string name;
  Eigen::MatrixXd A;   // n x n
  Eigen::MatrixXd B;   // n x m
  Eigen::MatrixXd C;   // p x n (identity when not given)
  Eigen::MatrixXd Bw;  // n x q, disturbance (ocean current) input; n x 0 when not given
  Eigen::VectorXd u_max;  // m, actuator limits |u_k| <= u_max_k (> 0); empty when not given: no limits
  int n() const { return static_cast<int>(A.rows()); }
  int m() const { return static_cast<int>(B.cols()); }
  int p() const { return static_cast<int>(C.rows()); }
};

enum class Role { kLeader, kFollower };

struct Vehicle {
  int id = 0;
  Role role = Role::kFollower;
  std::string model;
  Eigen::VectorXd x0;  // n
};

/// Piecewise-linear desired output of the leader: points (t, y_1..y_p), t increasing.
struct Reference {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> y;
  /// Linear interpolation, held constant before the first and after the last point.
  Eigen::VectorXd Evaluate(double time) const;
};

/// One of the named graphs of a switching topology (topology.graphs).
struct NamedGraph {
  std::string name;                         // at most 31 characters: [A-Za-z0-9_.-]
  std::vector<std::pair<int, int>> edges;   // [from, to]: `to` receives the state of `from`
  // unchecked: true skips the load-time spanning-tree check; such a graph may
  // not be scheduled, and the graph_switcher refuses an operator switch to it
  // when it has no spanning tree (a drill of the operator path).
  bool unchecked = false;
};

/// topology.schedule entry (or one expanded by the period): from time t, graph `graph`.
struct GraphSwitch {
  double t = 0.0;
  int graph = 0;  // index in Topology::graphs
};

/// One graph (`edges`), or several named graphs with a switching schedule
/// (`graphs` + `schedule`, optionally repeating every `period` s). With graphs,
/// `edges` holds the graph in force at t = 0 so that single-graph code keeps working.
struct Topology {
  bool directed = false;
  std::vector<std::pair<int, int>> edges;  // [from, to]: `to` receives the state of `from`
  std::vector<NamedGraph> graphs;          // file order; empty for a single-graph scenario
  std::vector<GraphSwitch> schedule;       // t strictly increasing, schedule[0].t == 0
  std::optional<double> period;            // > schedule.back().t

  bool Switching() const { return !graphs.empty(); }
  /// Index in `graphs` of `name`, none when there is no such graph.
  std::optional<int> GraphIndex(const std::string& name) const;
  /// Index of the graph in force at time t (schedule, repeated by the period); 0 without graphs.
  int GraphIndexAt(double t) const;
  /// Every switch with t < duration, t = 0 first, in time order (the period
  /// expanded; an entry naming the graph already in force is dropped). Empty
  /// for a single-graph scenario.
  std::vector<GraphSwitch> Switches(double duration) const;
};

/// Chapter 5 design data (design.ch5, method ch5_switched; docs/design/ch5.md §1.3, §2).
struct Ch5Design {
  enum class K2 { kQuadratic, kConvexHull };  // quad: Lemma 5.3; hull: Lemma 5.4 / Algorithm 5.1
  K2 k2 = K2::kQuadratic;
  int M = 2;                 // hull: number of Lyapunov matrices P^l, >= 1
  Eigen::MatrixXd F;         // p x n, full row rank, 1 <= p <= m: integrated outputs
  double epsilon1 = 0.01;    // weight of the integral states in Q^f (reconfiguration), > 0
  double epsilon2 = 0.01;    // weight of the integral states in Q^a (switching design), > 0
  Eigen::MatrixXd Q2;        // p x p SPD
  std::string design_file;   // "" or a path (relative ones resolved against the scenario file)
};

/// Chapter 6 design data (design.ch6, method ch6_output_regulation; docs/design/ch6.md).
struct Ch6Design {
  double q = 0.01;             // q_i of P1's weight Q^a = blkdiag(C'QC, 0) + q I, > 0
  double eta1 = 1.01;          // eta_1 of the observer LMI, > 0
  double cost_scale = 1e-4;    // s in (0, 1]: eta_2 = s 2 ||C_c^1' R C_c^1||
  std::optional<double> kappa; // > 0; none ("auto") = kappa_factor * the largest kappa_min over
                               // the healthy team and the scenario's fault configurations
  double kappa_factor = 2.0;   // >= 1, with kappa auto
  Eigen::MatrixXd Bc2;         // r x m, (S, Bc2) controllable; empty = last row ones
  bool thesis_observer_lmi = false;  // observer_lmi: thesis = the literal (6.30), corrected otherwise
  std::map<int, Eigen::MatrixXd> R;  // per vehicle id: p_i x p_i input weight (from design.R)
};

/// The exo-system w' = S w, v = R w (top-level `exo`, method ch6_output_regulation). It is the
/// root of the graph: an edge [id, i] pins vehicle i (it measures v); it listens to no one.
struct Exo {
  int id = 0;          // graph node id, not a vehicle id
  Eigen::MatrixXd S;   // r x r, no eigenvalue with Re < 0
  Eigen::MatrixXd R;   // m x r, m = the vehicles' output dimension
  Eigen::VectorXd w0;  // r
};

/// Chapter 4 design data (design.ch4, method ch4_hinf; docs/design/ch4.md §7).
struct Ch4Design {
  enum class Coupling { kClosedForm, kSdp };  // H2: y_i / x_i closed form, or max c3 by SDP
  Coupling coupling = Coupling::kClosedForm;
  double c3 = 1e6;             // c3* of the bandwidth scaling, > 0
  double epsilon_Q = 0.05;     // H4 ARE constant, > 0
  double gamma = 0.0;          // > 0: the attenuation gamma (refused below gamma_min); 0: gamma_factor * gamma_min
  double gamma_factor = 1.5;   // > 1
  double u0_bound = 0.0;       // > 0: u0M; 0: u0_margin * max ||u_0||_inf of the disturbance-free leader run
  double u0_margin = 1.2;      // >= 1
  double delta0 = 0.05;        // H7 margin, > 0
  double layer_epsilon = 0.01; // boundary layer eps_L >= 0 (0: the exact sign term)
  bool reconfigure = true;     // false: the healthy law stays on after a fault (scenario 1)
  // The reconfiguration LMI (R7): the regularised working variant, or the literal (4.45).
  bool regularise = true;
  double sigma_u = 1e3;        // > 0
  double gain_bound = 1.0;     // y_b > 0
  double x_lower = 0.1;        // x_lo > 0
  Eigen::VectorXd envelope;    // n, > 0: the state envelope x^M of Case V (empty: not given)
  /// What the FDI reports instead of the true severity (scenario 3), per faulty actuator.
  struct Estimate {
    int vehicle = 0;
    int actuator = 1;                    // 1-based
    std::optional<double> effectiveness;  // loe faults: Gamma_hat in (0, 1]
    std::optional<double> value;          // stuck faults: u_hat
  };
  std::vector<Estimate> estimates;
};

enum class ReconfigurationMode { kLocal, kThesis };

/// Chapter 3's team certificate (docs/design/team_certificate.md §5): what a team-certified gain must
/// reach and how far the search and the neighbours' re-tuning may go.
struct TeamCertificateDesign {
  double min_decay = 1e-6;           // certified iff the team margin < -min_decay (1/s)
  std::optional<double> gain_bound;  // |K_ab| bound of the proposer's searched rows (none: the healthy gain's largest entry)
  double retune_limit = 3.0;         // a re-tuned neighbour accepts |c K_ab| <= retune_limit x its healthy gain's largest entry
  /// Stuck compensation (issue 14 item 3, docs/design/team_certificate.md §5.2): kChoose applies the
  /// design's ubar or none, whichever the team predicts the smaller steady cost rate for; kAlways the
  /// design's ubar (the thesis); kNever no ubar. Both figures are computed and reported in every case.
  enum class StuckCompensation { kChoose, kAlways, kNever };
  StuckCompensation stuck_compensation = StuckCompensation::kChoose;
};

struct Design {
  std::string method = "ch3_cost";
  Eigen::MatrixXd Q;  // n x n SPD
  Eigen::MatrixXd R;  // m x m SPD diagonal
  // Mode an agent tries first when it re-designs after a fault (docs/design/ch3.md §5.3):
  // local (the working variant, default) or thesis (the literal LMI); the other is the fallback.
  ReconfigurationMode reconfiguration = ReconfigurationMode::kLocal;
  std::optional<Ch5Design> ch5;  // present iff method == "ch5_switched"
  std::optional<Ch4Design> ch4;  // present iff method == "ch4_hinf"
  std::optional<Ch6Design> ch6;  // present iff method == "ch6_output_regulation" (Q is then m x m)
  TeamCertificateDesign team_certificate;  // ch3_cost only
};

using supervisor_free::FaultType;  // the project's one fault vocabulary (kNone: "clear")

/// One actuator fault injected into the plant at time t.
struct Fault {
  double t = 0.0;
  int vehicle = 0;
  int actuator = 1;              // 1-based, as in the thesis
  FaultType type = FaultType::kLoe;
  double effectiveness = 1.0;    // loe: in (0, 1]
  std::optional<double> value;   // stuck: the frozen command; none = value at the fault time
  std::optional<double> delay;   // oracle FDI: this fault's report delay Δ (default fdi.delay)
};

enum class FdiMode { kEstimator, kOracle };

struct Fdi {
  FdiMode mode = FdiMode::kEstimator;
  double delay = 0.0;           // oracle: s between the fault and its report
  double severity_error = 0.0;  // oracle: relative error of the reported severity
  bool excitation = true;       // estimator: excitation on suspicion (fdi::WithExcitationOnSuspicion); false for the oracle
};

/// What the plant adds to the ideal model: measurement noise and a random-walk
/// ocean current w (w' = sqrt(current_intensity) * white noise, per channel of Bw).
/// Reproducible: the same seed gives the same noise on every run and backend.
struct Disturbance {
  Eigen::VectorXd measurement_noise_std;  // n, standard deviation per state (zeros: none)
  double current_intensity = 0.0;         // random-walk intensity (units of w^2 / s)
  uint64_t seed = 1;
  bool Any() const { return current_intensity > 0 || (measurement_noise_std.size() && measurement_noise_std.maxCoeff() > 0); }
};

/// Optional `security` section: where the DDS Security files of a secure run are
/// (launch_scripts/make_security's folder). A scenario with it always runs secure.
struct Security {
  std::string folder;  // relative to the scenario's folder and inside it; LoadScenario resolves it
};

/// Scenario names (field `name`): 1..64 of these characters, not starting with '.'.
inline constexpr const char* kScenarioNameCharacters =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-";
inline constexpr size_t kMaxScenarioNameLength = 64;

struct Scenario {
  std::string name;  // kScenarioNameCharacters only (it reaches file names and plot titles)
  std::string source;  // file the scenario was read from ("" when parsed from text)
  std::optional<Security> security;
  Timing timing;
  std::map<std::string, Model> models;
  std::vector<Vehicle> vehicles;  // sorted by id
  std::optional<Reference> reference;  // present iff a leader exists
  Topology topology;
  Design design;
  std::vector<Fault> faults;
  Fdi fdi;
  Disturbance disturbance;
  std::optional<Exo> exo;  // present iff design.method == "ch6_output_regulation"

  std::optional<int> LeaderId() const;
  /// The root of the graph: the leader vehicle, or the exo node (ch6); none when leaderless.
  std::optional<int> RootId() const;
  const Vehicle& VehicleById(int id) const;  // @throws std::out_of_range
  bool HasVehicle(int id) const;
  const Model& ModelOf(int vehicle_id) const;
  std::vector<int> VehicleIds() const;
  std::vector<int> FollowerIds() const;  // every vehicle but the leader

  // Graphs (defined in graph_checks.cc). A single-graph scenario has no names,
  // and GraphAt returns its only graph.
  std::vector<std::string> GraphNames() const;  // topology.graphs in file order
  /// @throws std::out_of_range for an unknown name.
  supervisor_free::Graph GraphNamed(const std::string& name) const;
  supervisor_free::Graph GraphAt(double t) const;  // the graph in force at t by the schedule
  std::vector<GraphSwitch> Switches(double duration) const { return topology.Switches(duration); }
};

// Limits of what a run can do with a scenario's numbers (every error names the field and the limit).
inline constexpr size_t kMaxScenarioBytes = 1 << 20;     // a scenario file, read before any parsing
inline constexpr double kMaxScenarioMagnitude = 1e12;    // any number of the file
inline constexpr double kMaxInitialState = 1e6;          // |x0| per state
inline constexpr double kMaxCommand = 1e6;               // |stuck value|
inline constexpr double kMaxNoiseLevel = 1e3;            // measurement noise std, current intensity
inline constexpr double kMaxWarp = 1e4;                  // timing.warp, timing.max_warp
inline constexpr double kMaxWaitSeconds = 3600;          // timing.lost_timeout, timing.start_timeout

/// Range checks of a Timing (also after command-line overrides): control_period in [1e-4,
/// duration], warp in [1e-3, kMaxWarp], max_warp in [0, kMaxWarp], lost_timeout and start_timeout
/// in [1e-3, kMaxWaitSeconds]. `prefix` starts the field names ("timing." or "--").
/// @throws ScenarioError naming the field, the limits and the value.
void CheckTiming(const Timing& timing, const std::string& prefix);

/// Parses and validates YAML text. `origin` prefixes error messages (a file name).
/// @throws ScenarioError naming the first invalid field.
Scenario ParseScenario(const std::string& yaml_text, const std::string& origin = "scenario");

/// Reads (at most kMaxScenarioBytes: a larger file is refused unparsed) and validates a scenario file; design.ch5.design_file comes back resolved against the
/// scenario's folder (ResolveInside). @throws ScenarioError (also for an unreadable file).
Scenario LoadScenario(const std::string& path);

/// A path a scenario (or a command line) names relative to a folder: it must be relative and stay
/// inside the folder lexically (no leading "/", no ".." that leaves it, not the folder itself).
/// Returns it normalised. @throws ScenarioError naming `field` and the value.
std::string CheckRelativeInside(const std::string& text, const std::string& field);

/// base / CheckRelativeInside(relative): refused also when symbolic links already on disk lead it
/// outside `base` (the existing part of the path is resolved). @throws ScenarioError naming `field`.
std::string ResolveInside(const std::string& base, const std::string& relative, const std::string& field);

}  // namespace fdir::scenario
