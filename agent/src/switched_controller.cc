#include "fdir/agent/switched_controller.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>


#include "supervisor_free/design_error.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::agent {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// "SwitchedController::<where>: <name> is r x c, expected rows x cols" / "... has a non-finite entry".
void Require(const MatrixXd& X, Eigen::Index rows, Eigen::Index cols, const char* where, const std::string& name) {
  if (X.rows() != rows || X.cols() != cols) {
    std::ostringstream os;
    os << "SwitchedController::" << where << ": " << name << " is " << X.rows() << " x " << X.cols() << ", expected "
       << rows << " x " << cols;
    throw std::invalid_argument(os.str());
  }
  if (!X.allFinite())
    throw std::invalid_argument(std::string("SwitchedController::") + where + ": " + name + " has a non-finite entry");
}

void Require(const VectorXd& v, Eigen::Index size, const char* where, const std::string& name) {
  if (v.size() != size) {
    std::ostringstream os;
    os << "SwitchedController::" << where << ": " << name << " has " << v.size() << " entries, expected " << size;
    throw std::invalid_argument(os.str());
  }
  if (!v.allFinite())
    throw std::invalid_argument(std::string("SwitchedController::") + where + ": " + name + " has a non-finite entry");
}

supervisor_free::AugmentedModel CheckedModel(const MatrixXd& A, const MatrixXd& B, const MatrixXd& F) {
  const Eigen::Index n = A.rows();
  Require(A, n, n, "SwitchedController", "A");
  if (n == 0) throw std::invalid_argument("SwitchedController::SwitchedController: A is empty");
  Require(B, n, B.cols(), "SwitchedController", "B");
  if (B.cols() == 0) throw std::invalid_argument("SwitchedController::SwitchedController: B has no column");
  Require(F, F.rows(), n, "SwitchedController", "F");
  if (F.rows() == 0) throw std::invalid_argument("SwitchedController::SwitchedController: F has no row");
  try {
    return supervisor_free::BuildAugmentedModel(A, B, F);
  } catch (const supervisor_free::DesignError& e) {
    throw std::invalid_argument(std::string("SwitchedController::SwitchedController: F: ") + e.what());
  }
}

}  // namespace

SwitchedController::SwitchedController(const MatrixXd& A, const MatrixXd& B, const MatrixXd& F, const MatrixXd& K2,
                                       const MatrixXd& K1h, double dt, const VectorXd& x0)
    : model_(CheckedModel(A, B, F)), K2_(K2), K1h_(K1h), dt_(dt) {
  const char* where = "SwitchedController";
  Require(K2, model_.m, model_.na(), where, "K2");
  Require(K1h, model_.m, model_.n, where, "K1h");
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("SwitchedController::SwitchedController: dt must be finite and > 0");
  Require(x0, model_.n, where, "x0");
  // Exact ZOH of the virtual system, the same discretisation the plant integrates with.
  const supervisor_free::ZeroOrderHold zoh = supervisor_free::DiscretizeZeroOrderHold(model_.A, model_.B, dt);
  Ad_ = zoh.Ad;
  Bd_ = zoh.Bd;
  xbar_ = x0;
  ebar_integral_ = VectorXd::Zero(model_.p);
  eta2_ = VectorXd::Zero(model_.p);
}

SwitchedStep SwitchedController::Compute(const VectorXd& x_i, const std::vector<VectorXd>& neighbours_virtual,
                                         const std::optional<VectorXd>& x_leader) {
  const char* where = "Compute";
  const int n = model_.n;
  Require(x_i, n, where, "x_i");
  for (size_t j = 0; j < neighbours_virtual.size(); ++j)
    Require(neighbours_virtual[j], n, where, "neighbours_virtual[" + std::to_string(j) + "]");
  if (x_leader) Require(*x_leader, n, where, "x_leader");

  SwitchedStep out;
  out.e_virtual = VectorXd::Zero(n);
  for (const VectorXd& xbar_j : neighbours_virtual) out.e_virtual += xbar_ - xbar_j;
  if (x_leader) out.e_virtual += xbar_ - *x_leader;
  out.u_g = K2_.leftCols(n) * out.e_virtual + K2_.rightCols(model_.p) * ebar_integral_;
  const VectorXd eta1 = x_i - xbar_;
  out.reconfigured = design_.has_value();
  if (out.reconfigured) {
    out.eta.resize(model_.na());
    out.eta << eta1, eta2_;
    out.u = supervisor_free::LocalRedesignCommand(*design_, out.eta, out.u_g);
  } else {
    out.eta = eta1;
    out.u = K1h_ * eta1 + out.u_g;
  }
  pending_ = Pending{out.u_g, out.e_virtual, eta1, out.reconfigured};
  return out;
}

void SwitchedController::Advance() {
  if (!pending_) throw std::logic_error("SwitchedController::Advance: no Compute since the last Advance");
  const Pending& s = *pending_;
  xbar_ = Ad_ * xbar_ + Bd_ * s.u_g;
  ebar_integral_ += dt_ * (model_.F * s.e_virtual);
  if (s.reconfigured) eta2_ += dt_ * (model_.F * s.eta1);
  pending_.reset();
}

SwitchedStep SwitchedController::Step(const VectorXd& x_i, const std::vector<VectorXd>& neighbours_virtual,
                                      const std::optional<VectorXd>& x_leader) {
  SwitchedStep out = Compute(x_i, neighbours_virtual, x_leader);
  Advance();
  return out;
}

void SwitchedController::Reconfigure(const supervisor_free::LocalRedesign& design) {
  const char* where = "Reconfigure";
  if (!design.certified())
    throw std::invalid_argument("SwitchedController::Reconfigure: the design is not certified (" +
                                (design.reason.empty() ? std::string("no reason given") : design.reason) +
                                "); it must not be applied");
  const Eigen::Index mr = static_cast<Eigen::Index>(design.working.size());
  if (mr == 0 || mr > model_.m)
    throw std::invalid_argument("SwitchedController::Reconfigure: design.working must list 1..m columns");
  for (size_t c = 0; c < design.working.size(); ++c) {
    const int k = design.working[c];
    if (k < 0 || k >= model_.m || (c > 0 && k <= design.working[c - 1]))
      throw std::invalid_argument("SwitchedController::Reconfigure: design.working must be ascending columns in 0..m-1");
  }
  Require(design.K, mr, model_.na(), where, "design.K");
  Require(design.G, mr, model_.m, where, "design.G");
  design_ = design;
  eta2_.setZero();
  if (pending_) pending_->reconfigured = false;  // that sample was computed with the old law
}

supervisor_free::LocalRedesign SwitchedController::ReconfigureFromReport(
    const std::vector<supervisor_free::ActuatorFault>& faults, const MatrixXd& Q, double lambda_bar,
    const supervisor_free::LocalRedesignOptions& options) {
  Require(Q, model_.n, model_.n, "ReconfigureFromReport", "Q");
  supervisor_free::LocalRedesign design;
  try {
    design = supervisor_free::RedesignFaultyAgent(model_, Q, lambda_bar, faults, options);
  } catch (const supervisor_free::DesignError& e) {
    throw std::invalid_argument(std::string("SwitchedController::ReconfigureFromReport: faults/Q/lambda_bar: ") +
                                e.what());
  }
  if (design.certified()) Reconfigure(design);
  return design;
}

}  // namespace fdir::agent
