#include "supervisor_free/hinf_reconfiguration.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <exception>
#include <functional>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/subspace.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// The decision variables of R7: x = [X1 upper, X2 upper, Y1 (column-major), Y2, alpha].
struct LmiVariables {
  int nu = 0, nc = 0, mr = 0;  // nc = n - nu
  int nx1() const { return nu * (nu + 1) / 2; }
  int nx2() const { return nc * (nc + 1) / 2; }
  int size() const { return nx1() + nx2() + mr * nu + mr * nc + 1; }
  int alpha_index() const { return size() - 1; }
  struct Value {
    MatrixXd X1, X2, Y1, Y2;
    double alpha = 0.0;
  };
  static MatrixXd Sym(const VectorXd& v, int offset, int k) {
    MatrixXd X = MatrixXd::Zero(k, k);
    int idx = offset;
    for (int j = 0; j < k; ++j)
      for (int i = 0; i <= j; ++i) X(i, j) = X(j, i) = v(idx++);
    return X;
  }
  Value Unpack(const VectorXd& x) const {
    Value v;
    v.X1 = Sym(x, 0, nu);
    v.X2 = Sym(x, nx1(), nc);
    v.Y1 = Eigen::Map<const MatrixXd>(x.data() + nx1() + nx2(), mr, nu);
    v.Y2 = Eigen::Map<const MatrixXd>(x.data() + nx1() + nx2() + mr * nu, mr, nc);
    v.alpha = x(alpha_index());
    return v;
  }
};

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

HinfReconfiguration DesignHinfReconfiguration(const HinfModel& model, const std::vector<ActuatorFault>& faults,
                                              const HinfReconfigurationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  HinfReconfiguration r;
  auto fail = [&](HinfStatus status, const std::string& reason) {
    r.status = status;
    r.reason = reason;
    r.certified = false;
    r.solve_ms = Ms(t0);
    return r;
  };
  if (const std::string problem = HinfModelProblem(model); !problem.empty())
    return fail(problem.find("Im B") != std::string::npos ? HinfStatus::kMatchedDisturbance : HinfStatus::kInvalidInput,
                "model: " + problem);
  if (options.regularise && !(options.sigma_u > 0.0 && options.gain_bound > 0.0 && options.x_lower > 0.0))
    return fail(HinfStatus::kInvalidInput, "sigma_u, gain_bound and x_lower must be > 0");
  if (!(options.strict > 0.0)) return fail(HinfStatus::kInvalidInput, "strict must be > 0");
  const MatrixXd& A = model.A;
  const MatrixXd& B = model.B;
  const Eigen::Index n = A.rows(), m = B.cols();
  try {
    r.channels = AnalyseFaults(static_cast<int>(m), faults, 1.0);
  } catch (const std::exception& e) {
    return fail(HinfStatus::kInvalidInput, std::string("faults: ") + e.what());
  }
  const ChannelSets& ch = r.channels;
  r.working = ch.usable;
  r.stuck = ch.stuck;
  for (int k : ch.lost)
    if (std::find(ch.stuck.begin(), ch.stuck.end(), k) == ch.stuck.end()) r.outage.push_back(k);
  const int mr = static_cast<int>(r.working.size());

  // R1
  r.B_r_hat.resize(n, mr);
  for (int j = 0; j < mr; ++j) r.B_r_hat.col(j) = B.col(r.working[j]) * ch.gamma_hat(r.working[j]);
  r.B_s.resize(n, static_cast<Eigen::Index>(r.stuck.size()));
  for (size_t j = 0; j < r.stuck.size(); ++j) r.B_s.col(static_cast<Eigen::Index>(j)) = B.col(r.stuck[j]);

  // R2, R3
  r.v_star = MaximalControlledInvariant(A, r.B_r_hat, model.C);
  const MatrixXd& T1 = r.v_star.basis;
  const int nu = static_cast<int>(T1.cols()), nc = static_cast<int>(n) - nu;
  const MatrixXd T2 = OrthogonalComplement(T1);
  r.T.resize(n, n);
  r.T << T1, T2;
  r.output_leak = (model.C * T1).norm();
  if (r.output_leak > 1e-8 * std::max(1.0, model.C.norm()))
    return fail(HinfStatus::kCertificateFailed, "R3: ||C T1|| = " + std::to_string(r.output_leak) + " (V* not in Ker C)");

  // R4
  const MatrixXd Ab = r.T.transpose() * A * r.T;
  const MatrixXd Brb = r.T.transpose() * r.B_r_hat;
  const MatrixXd Bb = r.T.transpose() * B;
  const MatrixXd Wb = r.T.transpose() * model.Bw;
  const MatrixXd A11 = Ab.topLeftCorner(nu, nu), A12 = Ab.topRightCorner(nu, nc);
  const MatrixXd A21 = Ab.bottomLeftCorner(nc, nu), A22 = Ab.bottomRightCorner(nc, nc);
  const MatrixXd B1r = Brb.topRows(nu), B2r = Brb.bottomRows(nc);
  const MatrixXd B2 = Bb.bottomRows(nc);
  const MatrixXd W1 = Wb.topRows(nu), W2 = Wb.bottomRows(nc);

  // R5
  MatrixXd Kp = MatrixXd::Zero(mr, m);
  if (nc > 0) Kp = B2r.completeOrthogonalDecomposition().solve(B2);
  r.matching_residual = nc > 0 ? (B2r * Kp - B2).norm() : 0.0;
  r.exact_matching = r.matching_residual <= 1e-9 * std::max(B2.norm(), 1e-300) || B2.norm() == 0.0;
  const MatrixXd N2 = nc > 0 ? KernelBasis(B2r) : MatrixXd::Identity(mr, mr);
  r.K2r = Kp;
  if (N2.cols() > 0) r.K2r += N2 * (r.B_r_hat * N2).completeOrthogonalDecomposition().solve(B - r.B_r_hat * Kp);
  r.matching_residual = nc > 0 ? (B2r * r.K2r - B2).norm() : 0.0;

  // R6 (the chapter-3 stuck compensation: the same equation B_S Gamma_hat_S u = -B_s u_s).
  r.uC = VectorXd::Zero(mr);
  try {
    const StuckCompensation sc = DesignStuckCompensation(B, ch);
    r.stuck_method = sc.method;
    for (int j = 0; j < mr; ++j) r.uC(j) = sc.ubar(r.working[j]);
    r.stuck_residual = sc.Pi.norm();
    r.stuck_exact = sc.method != StuckMethod::kL1;
  } catch (const std::exception& e) {
    return fail(HinfStatus::kLmiInfeasible, std::string("R6: ") + e.what());
  }

  // R7
  const bool reg = options.regularise;
  const double su = reg ? options.sigma_u : 1.0;
  const MatrixXd B1s = su * B1r, B2s = su * B2r;
  LmiVariables vars{nu, nc, mr};
  const int nx = vars.size();
  const MatrixXd In = MatrixXd::Identity(n, n);
  // Affine blocks as functions of the unpacked variables (each returns a symmetric matrix, >= 0 wanted).
  std::vector<std::function<MatrixXd(const LmiVariables::Value&)>> blocks;
  blocks.push_back([&](const LmiVariables::Value& v) {
    MatrixXd X = MatrixXd::Zero(n, n);
    X.topLeftCorner(nu, nu) = v.X1;
    X.bottomRightCorner(nc, nc) = v.X2;
    MatrixXd Th(n, n);
    const MatrixXd T1b = A11 * v.X1 + v.X1 * A11.transpose() + B1s * v.Y1 + v.Y1.transpose() * B1s.transpose() +
                         v.alpha * W1 * W1.transpose();
    const MatrixXd T2b = A12 * v.X2 + B1s * v.Y2 + v.alpha * W1 * W2.transpose();
    const MatrixXd T3b = A22 * v.X2 + v.X2 * A22.transpose() + B2s * v.Y2 + v.Y2.transpose() * B2s.transpose() +
                         v.alpha * W2 * W2.transpose();
    Th << T1b, T2b, T2b.transpose(), T3b;
    MatrixXd M(2 * n, 2 * n);
    M << Th, X, X, -In;
    return MatrixXd(-M);
  });
  const double xlo = reg ? options.x_lower : 0.0;
  if (nu > 0) blocks.push_back([&](const LmiVariables::Value& v) { return MatrixXd(v.X1); });
  if (nc > 0) blocks.push_back([&](const LmiVariables::Value& v) { return MatrixXd(v.X2); });
  if (reg) {
    blocks.push_back([&](const LmiVariables::Value& v) {
      MatrixXd Y(mr, n);
      Y << v.Y1, v.Y2;
      MatrixXd M = MatrixXd::Zero(n + mr, n + mr);
      M.topLeftCorner(n, n) = options.gain_bound * In;
      M.bottomLeftCorner(mr, n) = Y;
      M.topRightCorner(n, mr) = Y.transpose();
      M.bottomRightCorner(mr, mr) = MatrixXd::Identity(mr, mr);
      return M;
    });
  }
  // Constant shifts: strict on the main block, x_lo (or strict) on X1, X2.
  std::vector<double> shift = {options.strict};
  if (nu > 0) shift.push_back(reg ? xlo : options.strict);
  if (nc > 0) shift.push_back(reg ? xlo : options.strict);
  if (reg) shift.push_back(0.0);

  // Equality A21 X1 + B2s Y1 = 0: E x = 0, eliminated by x = N z.
  MatrixXd Nz = MatrixXd::Identity(nx, nx);
  if (nu > 0 && nc > 0) {
    MatrixXd E(nc * nu, nx);
    for (int k = 0; k < nx; ++k) {
      VectorXd e = VectorXd::Zero(nx);
      e(k) = 1.0;
      const auto v = vars.Unpack(e);
      const MatrixXd eq = A21 * v.X1 + B2s * v.Y1;
      E.col(k) = Eigen::Map<const VectorXd>(eq.data(), eq.size());
    }
    Nz = KernelBasis(E, 1e-12, std::max(1.0, E.norm()));
  }
  const int nzv = static_cast<int>(Nz.cols());
  r.sdp_variables = nzv;
  SdpProblem problem(nzv);
  const VectorXd zero = VectorXd::Zero(nx);
  for (size_t b = 0; b < blocks.size(); ++b) {
    const MatrixXd F0 = blocks[b](vars.Unpack(zero));
    const int size = static_cast<int>(F0.rows());
    const int idx = problem.AddMatrixBlock(size);
    problem.SetConstant(idx, F0 - shift[b] * MatrixXd::Identity(size, size));
    std::vector<MatrixXd> Fk(static_cast<size_t>(nx));
    for (int k = 0; k < nx; ++k) {
      VectorXd e = VectorXd::Zero(nx);
      e(k) = 1.0;
      Fk[static_cast<size_t>(k)] = blocks[b](vars.Unpack(e)) - F0;
    }
    for (int j = 0; j < nzv; ++j) {
      MatrixXd Fj = MatrixXd::Zero(size, size);
      for (int k = 0; k < nx; ++k)
        if (Nz(k, j) != 0.0) Fj += Nz(k, j) * Fk[static_cast<size_t>(k)];
      problem.SetCoefficient(idx, j, Fj);
    }
  }
  problem.SetObjective(-Nz.row(vars.alpha_index()).transpose());  // max alpha
  try {
    r.sdp = problem.Solve(options.sdp);
  } catch (const std::exception& e) {
    return fail(HinfStatus::kLmiInfeasible, std::string("R7: ") + e.what());
  }
  const bool finite = r.sdp.y.size() == nzv && r.sdp.y.allFinite();
  if (!finite) return fail(HinfStatus::kLmiInfeasible, "R7: " + r.sdp.message + " (no usable point)");

  // R8
  const auto v = vars.Unpack(Nz * r.sdp.y);
  r.alpha = v.alpha;
  r.K_bar.resize(mr, n);
  if (nu > 0) r.K_bar.leftCols(nu) = su * v.X1.transpose().partialPivLu().solve(v.Y1.transpose()).transpose();
  if (nc > 0) r.K_bar.rightCols(nc) = su * v.X2.transpose().partialPivLu().solve(v.Y2.transpose()).transpose();
  r.K1r = r.K_bar * r.T.transpose();
  const double lmax_TT = Eigen::SelfAdjointEigenSolver<MatrixXd>(r.T * r.T.transpose()).eigenvalues().maxCoeff();
  r.gamma_f = r.alpha > 0.0 ? std::sqrt(lmax_TT / r.alpha) : std::numeric_limits<double>::infinity();

  // R9
  r.equality_residual = nu > 0 && nc > 0 ? (A21 + B2r * r.K_bar.leftCols(nu)).norm() : 0.0;
  r.closed_loop_max_real = r.K1r.allFinite() ? internal::MaxRealEig(MatrixXd(A + r.B_r_hat * r.K1r))
                                             : std::numeric_limits<double>::infinity();
  const double eq_scale = std::max(1.0, A21.norm() + B2r.norm() * r.K_bar.norm());
  std::ostringstream why;
  if (!r.sdp.ok()) why << "the SDP (4.45) returned " << r.sdp.message << "; ";
  if (!(r.alpha > 0.0)) why << "alpha = " << r.alpha << " <= 0 (no H-infinity bound); ";
  if (!(r.equality_residual <= 1e-6 * eq_scale)) why << "(4.47) residual " << r.equality_residual << "; ";
  if (!(r.closed_loop_max_real < -options.min_decay))
    why << "A + Bhat_r K1r not Hurwitz (max Re " << r.closed_loop_max_real << "); ";
  if (!r.K1r.allFinite() || !r.K2r.allFinite() || !r.uC.allFinite()) why << "non-finite gains; ";
  r.certified = why.str().empty();
  if (!r.certified)
    return fail(r.sdp.ok() ? HinfStatus::kCertificateFailed : HinfStatus::kLmiInfeasible, "R9: " + why.str());
  r.status = HinfStatus::kOk;
  r.solve_ms = Ms(t0);
  return r;
}

VectorXd HinfAgentLaw::Command(const Eigen::Ref<const VectorXd>& xi, const Eigen::Ref<const VectorXd>& u_a) const {
  if (!reconfigured) return gains.K1 * xi + u_a;
  VectorXd u = VectorXd::Zero(u_a.size());
  const VectorXd ur = K1r * xi + K2r * u_a + uC;
  for (size_t j = 0; j < working.size(); ++j) u(working[j]) = ur(static_cast<Eigen::Index>(j));
  return u;
}

HinfReconfigureResult ReconfigureHinfAgent(const HinfModel& model, const HinfAgentLaw& current,
                                           const std::vector<ActuatorFault>& faults,
                                           const HinfReconfigurationOptions& options) {
  HinfReconfigureResult out;
  out.law = current;
  try {
    out.design = DesignHinfReconfiguration(model, faults, options);
  } catch (const std::exception& e) {  // allocation or solver failure: keep the law in force
    out.status = HinfStatus::kLmiInfeasible;
    out.reason = std::string("reconfiguration failed: ") + e.what() + "; the law in force is kept";
    return out;
  }
  out.status = out.design.status;
  if (!out.design.ok()) {
    out.reason = out.design.reason + "; the law in force is kept";
    return out;
  }
  out.applied = true;
  out.law.reconfigured = true;
  out.law.working = out.design.working;
  out.law.K1r = out.design.K1r;
  out.law.K2r = out.design.K2r;
  out.law.uC = out.design.uC;
  return out;
}

}  // namespace fdir::supervisor_free
