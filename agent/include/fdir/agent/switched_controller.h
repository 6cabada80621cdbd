// The on-board chapter-5 control law of ONE follower i (docs/design/ch5.md §1.3, §2, §3): a virtual system
// that cannot fail, a consensus law on the virtual states, and a local law that makes the real
// vehicle track its virtual copy. Pure: no DDS, no I/O, no logging, no global state.
//
// Virtual layer (5.5), (5.10); the agent shares xbar_i (not x_i) with its listeners:
//   ebar_i  = sum_{j in N_i(t)} (xbar_i - xbar_j) + g_i0(t) (xbar_i - x_0)        (n)
//   u^g     = K_21i ebar_i + K_22i ebar_iI = K_2i [ebar_i; ebar_iI]               (m)
//   xbar_i' = A xbar_i + B u^g,    ebar_iI' = F ebar_i                           (ebar_iI in R^p)
// Local layer:
//   healthy (Cor. 5.1):      u   = K_1^h (x_i - xbar_i) + u^g
//   reconfigured (R1, §3):   u^r = LocalRedesignCommand(design, [x_i - xbar_i; eta_2], u^g)
//                            = K_1^f eta^f + G u^g on the working columns, 0 on the lost ones,
//                            eta_2' = F (x_i - xbar_i), eta_2(t_r) = 0.
// K_2i and K_1^h are designed off line (supervisor_free Q1 / C1 and H1) and never change; a fault
// report changes only the local layer (Reconfigure).
//
// Discretisation over one control period [t_k, t_k + dt):
//   * xbar_i: exact zero-order hold, xbar <- Ad xbar + Bd u^g with exp([[A, B], [0, 0]] dt) =
//     [[Ad, Bd], [0, I]] (u^g is held, exactly as the real plant holds u).
//   * ebar_iI and eta_2: forward Euler, ebar_iI <- ebar_iI + dt F ebar_i(t_k),
//     eta_2 <- eta_2 + dt F (x_i(t_k) - xbar_i(t_k)). An exact integral is not available on board:
//     ebar_i depends on the neighbours' inputs and x_i - xbar_i on the (possibly faulty) actuators,
//     neither known to agent i over the period. The error is O(dt) on slow integral states
//     (the slowest virtual mode is ~ -0.1 1/s in the case study, dt = 0.05 s).
// Without disturbance and with xbar_i(0) = x_i(0), a healthy agent has u = u^g and
// x_i - xbar_i = 0 at every sample.
//
// Use per control step: `Compute` (the command for this sample, from the measurement), then
// `Advance` (moves the virtual system and the integrators to the next sample, using what
// `Compute` saw). `Step` does both. Not thread-safe; one instance per agent.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"
#include "supervisor_free/local_redesign.h"
#include "supervisor_free/switching.h"

namespace fdir::agent {

/// What `Compute` returns for one sample.
struct SwitchedStep {
  Eigen::VectorXd u;          ///< m, the command to apply (healthy law or u^r on all m columns)
  Eigen::VectorXd u_g;        ///< m, the virtual (consensus) input K_2i [ebar_i; ebar_iI]
  Eigen::VectorXd e_virtual;  ///< n, ebar_i
  Eigen::VectorXd eta;        ///< healthy: n, x_i - xbar_i; reconfigured: n + p, [x_i - xbar_i; eta_2]
  bool reconfigured = false;  ///< which law produced u
};

class SwitchedController {
 public:
  /// @param A n x n, @param B n x m, @param F p x n (full row rank, rank [[A, B], [F, 0]] = n + p),
  /// @param K2 m x (n + p), this follower's K_2i = [K_21i K_22i], @param K1h m x n, K_1^h (H1),
  /// @param dt control period (> 0, s), @param x0 n, x_i(0): xbar_i(0) = x_i(0), ebar_iI(0) = 0.
  /// @throws std::invalid_argument naming the argument on a wrong size, a non-finite entry,
  /// dt <= 0, or an F for which (A^a, B^a) is not stabilisable.
  SwitchedController(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& F,
                     const Eigen::MatrixXd& K2, const Eigen::MatrixXd& K1h, double dt, const Eigen::VectorXd& x0);

  /// The command at the current sample t_k.
  /// @param x_i n, own measured state; @param neighbours_virtual xbar_j of the current
  /// in-neighbours (any count, may change from step to step; empty when only pinned or isolated);
  /// @param x_leader n, x_0 when currently pinned (g_i0 = 1), nullopt otherwise.
  /// Calling it again before `Advance` recomputes the same sample (the last call wins).
  /// @throws std::invalid_argument on a wrong size or a non-finite entry (argument and index named).
  SwitchedStep Compute(const Eigen::VectorXd& x_i, const std::vector<Eigen::VectorXd>& neighbours_virtual,
                       const std::optional<Eigen::VectorXd>& x_leader);

  /// Advances xbar_i, ebar_iI (and eta_2 if the last `Compute` was reconfigured) to t_k + dt with the
  /// values of the last `Compute`. @throws std::logic_error if `Compute` was not called since the
  /// last `Advance`.
  void Advance();

  /// Compute, then Advance; returns the command of sample t_k.
  SwitchedStep Step(const Eigen::VectorXd& x_i, const std::vector<Eigen::VectorXd>& neighbours_virtual,
                    const std::optional<Eigen::VectorXd>& x_leader);

  /// Switch the local layer to a certified R1 design from now on: eta_2 restarts at 0 (t_r is the
  /// next `Compute`; a call between `Compute` and `Advance` leaves that sample healthy). A later
  /// call (a further fault) replaces the design and restarts eta_2. The virtual layer is unchanged.
  /// @throws std::invalid_argument if the design is not certified (the message carries its reason)
  /// or does not fit the model (K m_r x (n + p), G m_r x m, working columns in 0..m-1, finite).
  void Reconfigure(const supervisor_free::LocalRedesign& design);

  /// Runs R1 (supervisor_free::RedesignFaultyAgent) for this agent's FDI report and applies the
  /// result only when it is certified; returns it either way (check `certified()`).
  /// @param Q n x n SPD, @param lambda_bar SwitchingTopology::lambda_bar (>= 1).
  /// @throws std::invalid_argument on an invalid report (channel outside 1..m, two faults on one
  /// channel, Gamma_hat - xi_M <= 0, ...), Q or lambda_bar.
  supervisor_free::LocalRedesign ReconfigureFromReport(const std::vector<supervisor_free::ActuatorFault>& faults,
                                                       const Eigen::MatrixXd& Q, double lambda_bar,
                                                       const supervisor_free::LocalRedesignOptions& options = {});

  /// xbar_i(t_k): what the agent publishes to its listeners instead of its real state.
  const Eigen::VectorXd& virtual_state() const { return xbar_; }
  /// ebar_iI(t_k), p.
  const Eigen::VectorXd& integral_state() const { return ebar_integral_; }
  /// eta_2(t_k), p (zero until reconfigured).
  const Eigen::VectorXd& reconfiguration_integral() const { return eta2_; }
  bool reconfigured() const { return design_.has_value(); }
  /// The applied R1 design, if any.
  const std::optional<supervisor_free::LocalRedesign>& design() const { return design_; }
  const supervisor_free::AugmentedModel& model() const { return model_; }
  double dt() const { return dt_; }
  /// exp(A dt) and the held-input matrix of the virtual system (exact ZOH).
  const Eigen::MatrixXd& Ad() const { return Ad_; }
  const Eigen::MatrixXd& Bd() const { return Bd_; }

 private:
  supervisor_free::AugmentedModel model_;
  Eigen::MatrixXd K2_, K1h_, Ad_, Bd_;
  double dt_ = 0.0;
  Eigen::VectorXd xbar_, ebar_integral_, eta2_;
  std::optional<supervisor_free::LocalRedesign> design_;
  // What the last Compute saw, consumed by Advance.
  struct Pending {
    Eigen::VectorXd u_g, e_virtual, eta1;
    bool reconfigured = false;
  };
  std::optional<Pending> pending_;
};

}  // namespace fdir::agent
