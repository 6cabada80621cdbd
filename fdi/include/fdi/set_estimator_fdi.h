// The estimator FDI on a model whose input matrix has identical columns (the section-4.3 Sentry:
// thrusters 1 = 3 and 2 = 4): it reports a fault on such a set as the set, with its combined effect,
// and never names one member by guess (docs/design/ch4.md §11).
//
// Reduction. supervisor_free::IndistinguishableSets partitions the m actuators into G sets of
// identical columns. Set j (g_j members, column b_j) is one virtual channel of the reduced model
// (A, B_v = [b_1 ... b_G], Bw): its command is v_j = sum_{k in set j} u_k and it delivers
// b_j sum_k h_k. While the members are commanded alike (u_k = v_j / g_j: the chapter-4 laws do, K
// having identical rows, and so does the set re-design, hinf_set_reconfiguration.h), member faults
// (Gamma_k, u_bar_k) give exactly h_v = a v + c with a = (1/g) sum_k Gamma_k, c = sum_k u_bar_k: the
// virtual channel is a channel of EstimatorFdi's fault model, and the data carry (a, c) and
// nothing more. An EstimatorFdi runs on the reduced model (B_v has full column rank when the sets
// are the only dependence), with one extra class per set: "one member stuck, the others healthy",
// the stuck class moved to a = (g - 1) / g (EstimatorFdiConfig::stuck_gain). One member out, or
// at Gamma, is an LOE of the set: a = (g - 1 + Gamma) / g.
//
// Report. A singleton set is an ordinary channel (FaultReport::faults). A set of two or more is a
// FaultReport::sets entry (supervisor_free::ActuatorSetFault): kLoe with a and its bound, kOutage
// (a = 0, every member out), or kStuck (one member stuck at c). SetHypotheses lists the member-wise
// explanations still open. Two members stuck (a = 0, c != 0) or one stuck with another at a loss is
// in no class: the set stays ambiguous and the model in force is kept (never a guess).
// Status and events are per actuator: members of a set share the set's status, as kAmbiguous once
// the set is classified (which member cannot be told), with FdiEvent::set naming the set.
// Probing: the virtual channel's dither d_j is split evenly, d_j / g_j on every member.
//
// Unstable plants. The output-error windows (up to pre_window + refine_window = 34 s) simulate the
// model from its initial state; the section-4.3 Sentry has eig(A) = +1.86 (heading), which makes
// them singular (e^63). With the full state measured, the inner estimator runs on the predictor
// e = x - z, z' = (A - L) z + L y (first-order hold between samples), which obeys
// e' = (A - L) e + B h + Bw w - L v: the same fault and current model with A - L stable. L moves
// only the unstable modes, to -margin (StabilisingInjection); the price is the process noise L v the
// inner estimator does not model (zero for noise-free measurements). A stable A gives L = 0: e = x.
//
// Deterministic, no I/O. Bad input: std::invalid_argument naming the argument (as EstimatorFdi), or
// the columns that are parallel without being identical.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "fdi/estimator_fdi.h"
#include "fdi/fault_report.h"

namespace fdi {

/// L = alpha P_u (n x n): P_u the spectral projector of A on its eigenvalues with Re > 0, alpha =
/// their largest real part + margin, so A - L has those eigenvalues moved by -alpha and the others
/// unchanged; zero when A has none (a defective A gets alpha I). @throws std::invalid_argument.
Eigen::MatrixXd StabilisingInjection(const Eigen::MatrixXd& A, double margin = 1.0);

class SetEstimatorFdi {
 public:
  /// As EstimatorFdi; config.stuck_gain must be empty (it is set per set here). `input_unit` (> 0) is
  /// the unit of the virtual channels in input units: config.stuck_min and config.probe_amplitude_max
  /// (bounded by 1 for the chapter-3 planes, in rad) are in this unit, reports and dither are not.
  SetEstimatorFdi(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Bw, double dt,
                  const Eigen::VectorXd& noise_std, const EstimatorFdiConfig& config = {}, double input_unit = 1.0);

  /// The partition of the actuators (1-based), as IndistinguishableSets.
  const std::vector<std::vector<int>>& sets() const { return sets_; }

  /// One control step: the measurement and the command sent on all m actuators (empty on the first call).
  void Observe(double t_k, const Eigen::VectorXd& x_measured_k, const Eigen::VectorXd& u_commanded_prev);
  /// A report when the estimated faults in force changed, else nothing.
  std::optional<FaultReport> Update();
  /// Events since the last call, per actuator (a set's events name its first member and the set).
  std::vector<FdiEvent> TakeEvents();
  /// The data gaps of the reduced FDI (EstimatorFdi::TakeDataGaps).
  std::vector<DataGap> TakeDataGaps() { return inner_.TakeDataGaps(); }
  /// Per actuator (m).
  const std::vector<ChannelStatus>& status() const { return status_; }
  /// Dither on all m actuators (a set's dither split evenly between its members).
  Eigen::VectorXd ProbingSignal(double t) const;
  /// The faults in force now.
  FaultReport CurrentEstimate() const { return Expand(inner_.CurrentEstimate()); }
  /// The estimator on the reduced model (virtual channel j = set j, command sum_k u_k / input_unit).
  const EstimatorFdi& reduced() const { return inner_; }

 private:
  FaultReport Expand(const FaultReport& reduced) const;
  void RefreshStatus();

  std::vector<std::vector<int>> sets_;
  int m_;
  Eigen::MatrixXd L_;  // output injection (zero: A stable)
  EstimatorFdi inner_;
  std::vector<ChannelStatus> status_;
  double max_interval_;
  double unit_;
  Eigen::MatrixXd Phi_, G0_, G1_;  // z_{k+1} = Phi z_k + G0 y_k + G1 y_{k+1}
  Eigen::VectorXd z_;
  std::optional<Eigen::VectorXd> y_prev_;
  std::optional<double> last_t_;
};

}  // namespace fdi
