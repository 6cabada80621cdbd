// Actuator fault description (the FDI output an agent designs with) and its channel sets.
//
// Fault model of one agent (docs/design/ch3.md §5-§7), channel k = 1..m (1-based as in the thesis):
//   LOE     u_eff^k = Gamma^k u^k,  Gamma^k = Gamma_hat^k + xi^k,  |xi^k| <= xi_M^k   (f^k = 1)
//   outage  u_eff^k = 0
//   stuck   u_eff^k = u_bar^k (constant; estimate u_hat^k = stuck_value)
// Channel sets: S = usable channels (healthy + LOE), lost = outage + stuck. Several faults on
// different channels of the same agent are concurrent faults (§7).
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

namespace fdir::supervisor_free {

/// The project's one fault vocabulary: the scenario, the plant's actuators, both FDIs, the
/// monitor and the designs all name a channel's condition with it. kNone is a healthy channel;
/// as a scenario fault or an operator command it restores the channel (written "clear").
/// The wire codes of the messages are mapped in one place (runtime/wire_codec.h).
enum class FaultType { kNone, kLoe, kOutage, kStuck };

/// "clear" (kNone), "loe", "outage", "stuck".
const char* ToString(FaultType type);
/// The inverse of ToString; nullopt for any other text.
std::optional<FaultType> FaultTypeFromString(std::string_view text);

struct ActuatorFault {
  int actuator = 1;            ///< channel k, 1-based (thesis numbering)
  FaultType type = FaultType::kLoe;
  double effectiveness = 1.0;  ///< Gamma_hat^k (LOE only), > 0
  double bound = 0.0;          ///< xi_M^k (LOE only), >= 0 and Gamma_hat^k - 2 xi_M^k >= 0
  double stuck_value = 0.0;    ///< u_hat^k (stuck only), input units (rad)
};

struct ChannelSets {
  int m = 0;
  std::vector<int> usable;      ///< S, 0-based, ascending (healthy + LOE)
  std::vector<int> lost;        ///< outage + stuck, 0-based, ascending
  std::vector<int> stuck;       ///< stuck, 0-based, ascending
  Eigen::VectorXd gamma_hat;    ///< m: 1 healthy, Gamma_hat LOE, 0 outage/stuck
  Eigen::VectorXd xi_bound;     ///< m: xi_M on LOE channels, 0 elsewhere
  Eigen::VectorXd loe;          ///< m: f^k = 1 on LOE channels, 0 elsewhere
  Eigen::VectorXd stuck_value;  ///< m: u_hat on stuck channels, 0 elsewhere
  bool healthy() const { return lost.empty() && loe.sum() == 0.0; }
};

/// Channel sets of m channels under `faults`.
/// @throws DesignError on a channel outside 1..m, a kNone entry (not a fault), two faults on one
/// channel, Gamma_hat <= 0, xi_M < 0, Gamma_hat - 2 xi_M < 0 (F_tilde indefinite, docs/design/ch3.md
/// §5.2), a non-finite value, or no
/// usable channel left.
ChannelSets AnalyseFaults(int m, const std::vector<ActuatorFault>& faults);

/// Same with the LOE admissibility Gamma_hat - xi_factor xi_M > 0 instead of the chapter-3
/// Gamma_hat - 2 xi_M >= 0 (chapter 5, procedure R1: xi_factor = 1, R^f needs Gamma_hat - xi_M > 0).
ChannelSets AnalyseFaults(int m, const std::vector<ActuatorFault>& faults, double xi_factor);

/// B_eff = B diag(gamma_hat), n x m: what the actuators produce per commanded unit (zero columns on
/// outage/stuck channels). This is the B_j^eff of the certificates.
Eigen::MatrixXd EffectiveInputMatrix(const Eigen::Ref<const Eigen::MatrixXd>& B, const ChannelSets& ch);

}  // namespace fdir::supervisor_free
