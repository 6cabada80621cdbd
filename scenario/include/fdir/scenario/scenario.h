// The scenario contract of shared/design/scenario-format.md as C++ values.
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

namespace fdir::scenario {

/// Thrown for any invalid scenario; what() reads "<file>: <field>: <problem>".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& field, const std::string& problem)
      : std::runtime_error(field + ": " + problem), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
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
  double lost_timeout = 5.0;    // lockstep: wall seconds without a command before a vehicle is lost
  double start_timeout = 60.0;  // wall seconds for every process to discover the others
  long Steps() const;           // number of control steps in the mission
};

/// x' = A x + B u + Bw w, y = C x.
struct Model {
  std::string name;
  Eigen::MatrixXd A;   // n x n
  Eigen::MatrixXd B;   // n x m
  Eigen::MatrixXd C;   // p x n (identity when not given)
  Eigen::MatrixXd Bw;  // n x q, disturbance (ocean current) input; n x 0 when not given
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

struct Topology {
  bool directed = false;
  std::vector<std::pair<int, int>> edges;  // [from, to]: `to` receives the state of `from`
};

enum class ReconfigurationMode { kLocal, kThesis };

struct Design {
  std::string method = "ch3_cost";
  Eigen::MatrixXd Q;  // n x n SPD
  Eigen::MatrixXd R;  // m x m SPD diagonal
  // Mode an agent tries first when it re-designs after a fault (ch3.md §5.3):
  // local (the working variant, default) or thesis (the literal LMI); the other is the fallback.
  ReconfigurationMode reconfiguration = ReconfigurationMode::kLocal;
};

enum class FaultType { kLoe, kOutage, kStuck, kClear };
std::string FaultTypeName(FaultType type);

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

struct Scenario {
  std::string name;
  std::string source;  // file the scenario was read from ("" when parsed from text)
  Timing timing;
  std::map<std::string, Model> models;
  std::vector<Vehicle> vehicles;  // sorted by id
  std::optional<Reference> reference;  // present iff a leader exists
  Topology topology;
  Design design;
  std::vector<Fault> faults;
  Fdi fdi;
  Disturbance disturbance;

  std::optional<int> LeaderId() const;
  const Vehicle& VehicleById(int id) const;  // @throws std::out_of_range
  bool HasVehicle(int id) const;
  const Model& ModelOf(int vehicle_id) const;
  std::vector<int> VehicleIds() const;
  std::vector<int> FollowerIds() const;  // every vehicle but the leader
};

/// Parses and validates YAML text. `origin` prefixes error messages (a file name).
/// @throws ScenarioError naming the first invalid field.
Scenario ParseScenario(const std::string& yaml_text, const std::string& origin = "scenario");

/// Reads and validates a scenario file. @throws ScenarioError (also for an unreadable file).
Scenario LoadScenario(const std::string& path);

}  // namespace fdir::scenario
