// Chapter 6 design: team assembly, faulted input, regulator equations, P1, P2, mu, team design and
// on-line reconfiguration (output_regulation.h). The closed-loop pieces are in
// output_regulation_loop.cc.
#include "supervisor_free/output_regulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/riccati.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

std::string Dims(const MatrixXd& X) {
  return std::to_string(X.rows()) + " x " + std::to_string(X.cols());
}

// Rank by SVD with a relative tolerance (complex matrices for the Assumption 6.3 test).
int NumericalRank(const Eigen::MatrixXcd& X, double rel_tol = 1e-9) {
  if (X.size() == 0) return 0;
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(X);
  const auto& s = svd.singularValues();
  int rank = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s(k) > rel_tol * std::max(1.0, s(0))) ++rank;
  return rank;
}

int NumericalRank(const MatrixXd& X, double rel_tol = 1e-9) {
  return NumericalRank(Eigen::MatrixXcd(X.cast<std::complex<double>>()), rel_tol);
}

// Kalman controllability rank of (A, B).
int ControllabilityRank(const MatrixXd& A, const MatrixXd& B) {
  const Eigen::Index n = A.rows();
  MatrixXd K(n, n * B.cols());
  MatrixXd blk = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    K.middleCols(k * B.cols(), B.cols()) = blk;
    blk = A * blk;
  }
  return NumericalRank(K);
}

double Elapsed(std::chrono::steady_clock::time_point t0, double unit_per_s) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * unit_per_s;
}

// Validation helpers that return a reason instead of throwing.
std::string CheckFinite(const MatrixXd& X, const std::string& name) {
  return X.allFinite() ? std::string() : name + " has non-finite entries";
}

std::string CheckSpd(const MatrixXd& X, Eigen::Index size, const std::string& name) {
  if (X.rows() != size || X.cols() != size)
    return name + " is " + Dims(X) + ", expected " + std::to_string(size) + " x " + std::to_string(size);
  try {
    internal::RequireSpd(X, "weights", name);
  } catch (const DesignError& e) {
    return e.what();
  }
  return {};
}

MatrixXd RestrictedR(const RegulationWeights& w, const ChannelSets& ch) {
  const Eigen::Index pr = static_cast<Eigen::Index>(ch.usable.size());
  MatrixXd Rr(pr, pr);
  for (Eigen::Index a = 0; a < pr; ++a)
    for (Eigen::Index b = 0; b < pr; ++b)
      Rr(a, b) = w.R(ch.usable[static_cast<size_t>(a)], ch.usable[static_cast<size_t>(b)]);
  return Rr;
}

MatrixXd DefaultBc2(int r, int m) {
  MatrixXd Bc2 = MatrixXd::Zero(r, m);
  Bc2.row(r - 1).setOnes();
  return Bc2;
}

}  // namespace

const char* ToString(RegulationStatus status) {
  switch (status) {
    case RegulationStatus::kOk: return "ok";
    case RegulationStatus::kBadInput: return "bad input";
    case RegulationStatus::kNoSolution: return "no solution";
    case RegulationStatus::kUncertified: return "uncertified";
  }
  return "unknown";
}

RegulationTeamResult MakeRegulationTeam(const Graph& graph, const std::vector<RegulatedVehicle>& vehicles,
                                        const ExoSystem& exo) {
  RegulationTeamResult out;
  auto fail = [&](std::string reason) {
    out.status = RegulationStatus::kBadInput;
    out.reason = std::move(reason);
    return out;
  };
  if (!graph.leader) return fail("graph: no exo node (leader) is set: nobody can hear the exo-system");
  FollowerLaplacian lap;
  try {
    lap = FollowerLaplacianOf(graph);
  } catch (const DesignError& e) {
    return fail(std::string("graph: ") + e.what());
  }
  const int N = static_cast<int>(lap.ids.size());
  if (static_cast<int>(vehicles.size()) != N)
    return fail("vehicles: " + std::to_string(vehicles.size()) + " models given for a graph of " +
                std::to_string(N) + " vehicles");
  // Exo-system.
  if (exo.S.rows() != exo.S.cols() || exo.S.rows() == 0)
    return fail("exo.S is " + Dims(exo.S) + ", expected a non-empty square matrix");
  const Eigen::Index r = exo.S.rows();
  if (exo.R.cols() != r || exo.R.rows() == 0)
    return fail("exo.R is " + Dims(exo.R) + ", expected m x " + std::to_string(r) + " with m >= 1");
  for (const auto& [X, name] : {std::pair{&exo.S, "exo.S"}, std::pair{&exo.R, "exo.R"}})
    if (auto why = CheckFinite(*X, name); !why.empty()) return fail(why);
  {
    Eigen::EigenSolver<MatrixXd> es(exo.S, false);
    for (Eigen::Index k = 0; k < r; ++k)
      if (es.eigenvalues()(k).real() < -1e-9) {
        std::ostringstream os;
        os << "exo.S has the eigenvalue " << es.eigenvalues()(k)
           << " in the open left half plane (Assumption 6.1: a decaying mode needs no regulation)";
        return fail(os.str());
      }
    if (ControllabilityRank(exo.S.transpose(), exo.R.transpose()) < r)
      return fail("(exo.S, exo.R) is not observable (Assumption 6.1)");
  }
  const Eigen::Index m = exo.R.rows();
  for (int i = 0; i < N; ++i) {
    const RegulatedVehicle& v = vehicles[static_cast<size_t>(i)];
    const std::string tag = "vehicle " + std::to_string(lap.ids[static_cast<size_t>(i)]) + ": ";
    if (v.A.rows() != v.A.cols() || v.A.rows() == 0) return fail(tag + "A is " + Dims(v.A) + ", expected n x n");
    const Eigen::Index n = v.A.rows();
    if (v.B.rows() != n || v.B.cols() == 0)
      return fail(tag + "B is " + Dims(v.B) + ", expected " + std::to_string(n) + " x p with p >= 1");
    if (v.C.rows() != m || v.C.cols() != n)
      return fail(tag + "C is " + Dims(v.C) + ", expected " + std::to_string(m) + " x " + std::to_string(n) +
                  " (the exchanged output has the dimension of v = R w, m = " + std::to_string(m) + ")");
    for (const auto& [X, name] : {std::pair{&v.A, "A"}, std::pair{&v.B, "B"}, std::pair{&v.C, "C"}})
      if (auto why = CheckFinite(*X, tag + name); !why.empty()) return fail(why);
  }
  out.team.ids = lap.ids;
  out.team.vehicles = vehicles;
  out.team.exo = exo;
  out.team.LL = lap.L22;
  out.team.pinning = -lap.L21;
  if (out.team.pinning.sum() == 0.0)
    return fail("graph: the exo-system is heard by no vehicle (no edge from the exo node " +
                std::to_string(*graph.leader) + ")");
  Eigen::EigenSolver<MatrixXd> es(out.team.LL, false);
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) out.LL_eigenvalues.push_back(es.eigenvalues()(k));
  for (const auto& lam : out.LL_eigenvalues)
    if (!(lam.real() > 1e-9)) {
      std::ostringstream os;
      os << "graph: L + diag(g_i0) has the eigenvalue " << lam
         << ": some vehicle is not reached from the exo node (Assumption 6.4)";
      return fail(os.str());
    }
  out.status = RegulationStatus::kOk;
  return out;
}

FaultedInput AnalyseFaultedInput(const RegulatedVehicle& vehicle, const std::vector<ActuatorFault>& faults) {
  FaultedInput out;
  const int p = static_cast<int>(vehicle.B.cols());
  try {
    out.channels = AnalyseFaults(p, faults, 1.0);
  } catch (const DesignError& e) {
    out.reason = std::string("faults: ") + e.what();
    return out;
  }
  const Eigen::Index n = vehicle.B.rows();
  const Eigen::Index pr = static_cast<Eigen::Index>(out.channels.usable.size());
  out.Br.resize(n, pr);
  for (Eigen::Index c = 0; c < pr; ++c) {
    const int k = out.channels.usable[static_cast<size_t>(c)];
    out.Br.col(c) = vehicle.B.col(k) * out.channels.gamma_hat(k);
  }
  out.stuck_input = vehicle.B * out.channels.stuck_value;
  out.ur = VectorXd::Zero(pr);
  if (!out.channels.stuck.empty()) out.ur = out.Br.completeOrthogonalDecomposition().solve(-out.stuck_input);
  out.residual = out.stuck_input + out.Br * out.ur;
  out.residual_norm = out.residual.norm();
  out.exact = out.residual_norm <= 1e-10 * std::max(1.0, out.stuck_input.norm());
  if (out.exact) out.residual.setZero();
  out.status = RegulationStatus::kOk;
  return out;
}

VehicleRegulatorSolution SolveVehicleRegulatorEquations(const Eigen::Ref<const MatrixXd>& A,
                                                        const Eigen::Ref<const MatrixXd>& Br,
                                                        const Eigen::Ref<const MatrixXd>& C, const ExoSystem& exo,
                                                        const Eigen::Ref<const VectorXd>& disturbance) {
  VehicleRegulatorSolution out;
  const Eigen::Index n = A.rows(), r = exo.S.rows(), m = exo.R.rows();
  if (A.cols() != n || n == 0) {
    out.reason = "A is " + Dims(A) + ", expected n x n";
    return out;
  }
  if (Br.rows() != n || C.rows() != m || C.cols() != n || disturbance.size() != n || exo.S.cols() != r ||
      exo.R.cols() != r) {
    out.reason = "dimension mismatch: A " + Dims(A) + ", B^r " + Dims(Br) + ", C " + Dims(C) + ", S " +
                 Dims(exo.S) + ", R " + Dims(exo.R) + ", disturbance " + std::to_string(disturbance.size());
    return out;
  }
  const Eigen::Index pr = Br.cols();
  out.augmented = disturbance.norm() > 0.0;
  const Eigen::Index ra = r + (out.augmented ? 1 : 0);
  MatrixXd Sa = MatrixXd::Zero(ra, ra), Ra = MatrixXd::Zero(m, ra), D = MatrixXd::Zero(n, ra);
  Sa.topLeftCorner(r, r) = exo.S;
  Ra.leftCols(r) = exo.R;
  if (out.augmented) D.col(r) = disturbance;

  // Assumption 6.3 at every eigenvalue of S_a: the reason for a missing solution.
  Eigen::EigenSolver<MatrixXd> es(Sa, false);
  std::ostringstream failing;
  for (Eigen::Index k = 0; k < ra; ++k) {
    const std::complex<double> lam = es.eigenvalues()(k);
    Eigen::MatrixXcd Mk = Eigen::MatrixXcd::Zero(n + m, n + pr);
    Mk.topLeftCorner(n, n) = A.cast<std::complex<double>>() - lam * Eigen::MatrixXcd::Identity(n, n);
    Mk.topRightCorner(n, pr) = Br.cast<std::complex<double>>();
    Mk.bottomLeftCorner(m, n) = C.cast<std::complex<double>>();
    const int rank = NumericalRank(Mk);
    if (rank < n + m) {
      if (out.rank_deficient_count++ == 0)
        failing << "rank [[A - lambda I, B^r], [C, 0]] = " << rank << " < n + m = " << (n + m)
                << " at lambda = " << lam << " of S" << (out.augmented ? "_a" : "");
    }
  }
  // vec(X S_a - A X - B^r U) = vec(D), vec(C X) = vec(R_a); unknowns [vec X; vec U].
  const MatrixXd In = MatrixXd::Identity(n, n), Ira = MatrixXd::Identity(ra, ra);
  MatrixXd K = MatrixXd::Zero(n * ra + m * ra, n * ra + pr * ra);
  K.topLeftCorner(n * ra, n * ra) = internal::Kron(Sa.transpose(), In) - internal::Kron(Ira, A);
  K.topRightCorner(n * ra, pr * ra) = -internal::Kron(Ira, Br);
  K.bottomLeftCorner(m * ra, n * ra) = internal::Kron(Ira, C);
  VectorXd rhs(n * ra + m * ra);
  rhs << Eigen::Map<const VectorXd>(D.data(), n * ra), Eigen::Map<const VectorXd>(Ra.data(), m * ra);
  const VectorXd sol = K.completeOrthogonalDecomposition().solve(rhs);
  out.X = Eigen::Map<const MatrixXd>(sol.data(), n, ra);
  out.U = Eigen::Map<const MatrixXd>(sol.data() + n * ra, pr, ra);
  out.residual = (K * sol - rhs).norm();
  if (!(out.residual <= 1e-8 * std::max(1.0, rhs.norm()))) {
    std::ostringstream os;
    os << "the regulator equations X S = A X + B^r U + D, C X = R have no solution (residual "
       << out.residual << ")";
    if (out.rank_deficient_count) os << ": " << failing.str() << " (Assumption 6.3)";
    out.status = RegulationStatus::kNoSolution;
    out.reason = os.str();
    return out;
  }
  out.status = RegulationStatus::kOk;
  return out;
}

void DesignLocalGain(const RegulatedVehicle& vehicle, const ExoSystem& exo, const RegulationWeights& weights,
                     const RegulationOptions& options, VehicleRegulatorDesign& d) {
  const Eigen::Index n = vehicle.A.rows(), r = exo.S.rows(), m = exo.R.rows();
  const MatrixXd& Br = d.input.Br;
  const Eigen::Index pr = Br.cols();
  d.Bc2 = options.Bc2.size() ? options.Bc2 : DefaultBc2(static_cast<int>(r), static_cast<int>(m));
  if (d.Bc2.rows() != r || d.Bc2.cols() != m) {
    d.status = RegulationStatus::kBadInput;
    d.reason = "options.Bc2 is " + Dims(d.Bc2) + ", expected " + std::to_string(r) + " x " + std::to_string(m);
    return;
  }
  if (ControllabilityRank(exo.S, d.Bc2) < r) {
    d.status = RegulationStatus::kBadInput;
    d.reason = "(S, B_c^2) is not controllable: the internal model cannot be driven by e_i";
    return;
  }
  d.Aa = MatrixXd::Zero(n + r, n + r);
  d.Aa.topLeftCorner(n, n) = vehicle.A;
  d.Aa.bottomLeftCorner(r, n) = d.degree * d.Bc2 * vehicle.C;
  d.Aa.bottomRightCorner(r, r) = exo.S;
  d.Ba = MatrixXd::Zero(n + r, pr);
  d.Ba.topRows(n) = Br;
  MatrixXd Qa = MatrixXd::Zero(n + r, n + r);
  Qa.topLeftCorner(n, n) = vehicle.C.transpose() * weights.Q * vehicle.C;
  Qa += weights.q * MatrixXd::Identity(n + r, n + r);
  const MatrixXd Rr = RestrictedR(weights, d.input.channels);
  try {
    d.P = SolveCare(d.Aa, d.Ba, Qa, Rr).P;
  } catch (const DesignError& e) {
    d.status = RegulationStatus::kNoSolution;
    d.reason = std::string("P1: no stabilising solution of Ric(A^a, B^a, Q^a, R) (the internal model is not "
                           "stabilisable with the usable channels): ") + e.what();
    return;
  }
  const MatrixXd Cc = -Rr.llt().solve(d.Ba.transpose() * d.P);
  d.Cc1 = Cc.leftCols(n);
  d.Cc2 = Cc.rightCols(r);
  d.status = RegulationStatus::kOk;
}

namespace {

// -F(X) for the P2 LMI F(X) <= 0 (2n x 2n), affine in X; kappa enters through `kappa`.
MatrixXd ObserverLmiNegated(const MatrixXd& A, const MatrixXd& C, const MatrixXd& X, double kappa, double eta1,
                            double eta2, ObserverLmiForm form) {
  const Eigen::Index n = A.rows();
  MatrixXd F(2 * n, 2 * n);
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd top = A.transpose() * X + X * A;
  if (form == ObserverLmiForm::kCorrected)
    top += -kappa * C.transpose() * C + eta2 * I;
  else
    top += -(C.transpose() * C + eta2 * I);  // literal (6.30)
  F << top, X, X, -I / eta1;
  return -internal::Symmetrize(F);
}

double Eta2(const MatrixXd& Cc1, const MatrixXd& Rr, double s) {
  const MatrixXd W = Cc1.transpose() * Rr * Cc1;
  return s * 2.0 * Eigen::JacobiSVD<MatrixXd>(W).singularValues()(0);
}

}  // namespace

void DesignObserverGain(const RegulatedVehicle& vehicle, const RegulationWeights& weights,
                        const RegulationOptions& options, VehicleRegulatorDesign& d) {
  const MatrixXd& A = vehicle.A;
  const MatrixXd& C = vehicle.C;
  const int n = static_cast<int>(A.rows());
  d.cost_scale = options.cost_scale;
  d.eta2 = Eta2(d.Cc1, RestrictedR(weights, d.input.channels), options.cost_scale);
  const double kappa = options.kappa, eta1 = options.eta1, eta2 = d.eta2;
  const ObserverLmiForm form = options.observer_form;
  SymmetricBasis basis(n);
  SdpProblem sdp(basis.size());
  AddAffineMatrixBlock(sdp, basis, 0, [&](const MatrixXd& X) {
    return ObserverLmiNegated(A, C, X, kappa, eta1, eta2, form);
  });
  const double eps = options.lmi_epsilon;
  AddAffineMatrixBlock(sdp, basis, 0, [&](const MatrixXd& X) { return MatrixXd(X - eps * MatrixXd::Identity(n, n)); });
  sdp.SetObjective(basis.TraceObjective());  // maximal trace: the maximal Riccati solution
  std::ostringstream os;
  try {
    d.observer_sdp = sdp.Solve(options.sdp);
  } catch (const DesignError& e) {
    d.status = RegulationStatus::kBadInput;
    d.reason = std::string("P2: ") + e.what();
    return;
  }
  if (!d.observer_sdp.ok()) {
    os << "P2: the observer LMI (" << (form == ObserverLmiForm::kCorrected ? "corrected" : "thesis (6.30)")
       << " form) at kappa = " << kappa << ", eta_1 = " << eta1 << ", eta_2 = " << eta2 << " (cost scale s = "
       << options.cost_scale << ") has no solution: " << d.observer_sdp.message
       << "; raise kappa or lower the cost scale";
    d.status = RegulationStatus::kNoSolution;
    d.reason = os.str();
    return;
  }
  d.X2 = basis.Assemble(d.observer_sdp.y);
  const MatrixXd F = -ObserverLmiNegated(A, C, d.X2, kappa, eta1, eta2, form);
  d.observer_lmi_max_eig = -internal::MinEigSym(-F);
  const double tol = 1e-6 * std::max(1.0, F.cwiseAbs().maxCoeff());
  Eigen::LLT<MatrixXd> llt(d.X2);
  if (llt.info() != Eigen::Success || !(d.observer_lmi_max_eig <= tol)) {
    os << "P2: the SDP point violates the observer LMI (lambda_max = " << d.observer_lmi_max_eig
       << ", tolerance " << tol << ") or X_2 is not positive definite (" << d.observer_sdp.message << ")";
    d.status = RegulationStatus::kNoSolution;
    d.reason = os.str();
    return;
  }
  d.Bc1 = d.mu * llt.solve(C.transpose());
  d.status = RegulationStatus::kOk;
}

ObserverScaleResult MinimumObserverScale(const RegulatedVehicle& vehicle, const Eigen::Ref<const MatrixXd>& Cc1,
                                         const Eigen::Ref<const MatrixXd>& Rr, const RegulationOptions& options) {
  ObserverScaleResult out;
  const MatrixXd A = vehicle.A, C = vehicle.C;
  const int n = static_cast<int>(A.rows());
  if (Cc1.cols() != n || Rr.rows() != Cc1.rows() || Rr.cols() != Cc1.rows()) {
    out.reason = "MinimumObserverScale: C_c^1 is " + Dims(Cc1) + " and R " + Dims(Rr) + " for n = " + std::to_string(n);
    return out;
  }
  const double eta1 = options.eta1, eta2 = Eta2(Cc1, Rr, options.cost_scale);
  SymmetricBasis basis(n);
  const int kv = basis.size();
  SdpProblem sdp(kv + 1);
  const int b = AddAffineMatrixBlock(sdp, basis, 0, [&](const MatrixXd& X) {
    return ObserverLmiNegated(A, C, X, 0.0, eta1, eta2, ObserverLmiForm::kCorrected);
  });
  MatrixXd Fk = MatrixXd::Zero(2 * n, 2 * n);
  Fk.topLeftCorner(n, n) = C.transpose() * C;  // -F grows by kappa C'C
  sdp.SetCoefficient(b, kv, Fk);
  const double eps = options.lmi_epsilon;
  AddAffineMatrixBlock(sdp, basis, 0, [&](const MatrixXd& X) { return MatrixXd(X - eps * MatrixXd::Identity(n, n)); });
  const int lp = sdp.AddLinearBlock(1);
  sdp.SetCoefficient(lp, kv, MatrixXd::Ones(1, 1));
  VectorXd c = VectorXd::Zero(kv + 1);
  c(kv) = 1.0;
  sdp.SetObjective(c);
  SdpSolution sol;
  try {
    sol = sdp.Solve(options.sdp);
  } catch (const DesignError& e) {  // ill-posed: C = 0
    out.reason = std::string("MinimumObserverScale: ") + e.what();
    return out;
  }
  if (!sol.ok()) {
    out.status = RegulationStatus::kNoSolution;
    // Off range(C') the LMI does not depend on kappa: infeasible there means infeasible for all kappa.
    out.reason = "MinimumObserverScale: the observer LMI is infeasible for every kappa at eta_1 = " +
                 std::to_string(eta1) + ", eta_2 = " + std::to_string(eta2) + " (" + sol.message +
                 "): lower the cost scale s";
    return out;
  }
  out.kappa_min = sol.y(kv);
  out.status = RegulationStatus::kOk;
  return out;
}

PinningScaleResult SolvePinningScale(const Eigen::Ref<const MatrixXd>& LL, double kappa) {
  PinningScaleResult out;
  const int N = static_cast<int>(LL.rows());
  if (LL.cols() != N || N == 0) {
    out.reason = "SolvePinningScale: LL is " + Dims(LL) + ", expected N x N";
    return out;
  }
  if (!(kappa > 0.0) || !std::isfinite(kappa)) {
    out.reason = "SolvePinningScale: kappa = " + std::to_string(kappa) + ", expected finite > 0";
    return out;
  }
  SdpProblem sdp(N);
  const int b = sdp.AddMatrixBlock(N);
  sdp.SetConstant(b, -kappa * MatrixXd::Identity(N, N));
  for (int i = 0; i < N; ++i) {
    MatrixXd Fi = MatrixXd::Zero(N, N);
    Fi.row(i) += LL.row(i);
    Fi.col(i) += LL.row(i).transpose();
    sdp.SetCoefficient(b, i, Fi);
  }
  sdp.SetObjective(VectorXd::Ones(N));
  SdpSolution sol;
  try {
    sol = sdp.Solve();
  } catch (const DesignError& e) {  // ill-posed: a vehicle with an empty row of LL
    out.reason = std::string("SolvePinningScale: ") + e.what();
    return out;
  }
  if (!sol.ok()) {
    out.status = RegulationStatus::kNoSolution;
    out.reason = "(6.31) LL' mu + mu LL >= kappa I has no diagonal solution: " + sol.message +
                 " (LL is not a nonsingular M-matrix: Assumption 6.4)";
    return out;
  }
  out.mu = sol.y;
  auto min_eig = [&](const VectorXd& mu) {
    return internal::MinEigSym(MatrixXd(LL.transpose() * mu.asDiagonal() + mu.asDiagonal() * LL));
  };
  out.min_eig = min_eig(out.mu);
  // (6.31) is homogeneous in mu: scale the interior-point solution onto the constraint exactly.
  if (out.min_eig > 0.0 && out.min_eig < kappa && out.mu.minCoeff() > 0.0) {
    out.mu *= kappa / out.min_eig;
    out.min_eig = min_eig(out.mu);
  }
  if (!(out.min_eig >= kappa * (1.0 - 1e-6)) || !(out.mu.minCoeff() > 0.0)) {
    out.status = RegulationStatus::kNoSolution;
    out.reason = "(6.31): the SDP point gives lambda_min = " + std::to_string(out.min_eig) + " < kappa = " +
                 std::to_string(kappa);
    return out;
  }
  out.status = RegulationStatus::kOk;
  return out;
}

namespace {

std::string ValidateDesignInputs(const RegulationTeam& team, int index, const RegulationWeights& w,
                                 const RegulationOptions& o) {
  if (index < 0 || index >= team.size()) return "vehicle index " + std::to_string(index) + " out of range";
  const RegulatedVehicle& v = team.vehicles[static_cast<size_t>(index)];
  const std::string tag = "vehicle " + std::to_string(team.ids[static_cast<size_t>(index)]) + ": ";
  if (auto why = CheckSpd(w.Q, team.m(), tag + "weights.Q"); !why.empty()) return why;
  if (auto why = CheckSpd(w.R, v.B.cols(), tag + "weights.R"); !why.empty()) return why;
  if (!(w.R - MatrixXd(w.R.diagonal().asDiagonal())).isZero(0.0)) return tag + "weights.R must be diagonal";
  if (!(w.q > 0.0) || !std::isfinite(w.q)) return tag + "weights.q = " + std::to_string(w.q) + ", expected > 0";
  if (!(o.kappa > 0.0) || !std::isfinite(o.kappa)) return "options.kappa = " + std::to_string(o.kappa) + ", expected > 0";
  if (!(o.eta1 > 0.0) || !std::isfinite(o.eta1)) return "options.eta1 = " + std::to_string(o.eta1) + ", expected > 0";
  if (!(o.cost_scale > 0.0 && o.cost_scale <= 1.0))
    return "options.cost_scale = " + std::to_string(o.cost_scale) + ", expected in (0, 1]";
  if (!(o.lmi_epsilon > 0.0)) return "options.lmi_epsilon must be > 0";
  return {};
}

}  // namespace

VehicleRegulatorDesign DesignVehicleRegulator(const RegulationTeam& team, int index,
                                              const std::vector<ActuatorFault>& faults,
                                              const RegulationWeights& weights, double mu,
                                              const RegulationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  VehicleRegulatorDesign d;
  auto finish = [&](RegulationStatus status, std::string reason) {
    d.status = status;
    if (!reason.empty()) d.reason = std::move(reason);
    d.solve_us = Elapsed(t0, 1e6);
    return d;
  };
  if (auto why = ValidateDesignInputs(team, index, weights, options); !why.empty())
    return finish(RegulationStatus::kBadInput, why);
  if (!(mu > 0.0) || !std::isfinite(mu))
    return finish(RegulationStatus::kBadInput, "mu_i = " + std::to_string(mu) + ", expected > 0 (6.31)");
  const RegulatedVehicle& v = team.vehicles[static_cast<size_t>(index)];
  const std::string tag = "vehicle " + std::to_string(team.ids[static_cast<size_t>(index)]) + ": ";
  d.mu = mu;
  d.degree = team.LL(index, index);
  d.input = AnalyseFaultedInput(v, faults);
  if (d.input.status != RegulationStatus::kOk) return finish(d.input.status, tag + d.input.reason);
  if (ControllabilityRank(v.A.transpose(), v.C.transpose()) < v.A.rows())
    return finish(RegulationStatus::kBadInput, tag + "(A, C) is not observable (Assumption 6.2): no observer gain");
  d.regulator = SolveVehicleRegulatorEquations(v.A, d.input.Br, v.C, team.exo, d.input.stuck_input);
  if (d.regulator.status != RegulationStatus::kOk) return finish(d.regulator.status, tag + d.regulator.reason);
  DesignLocalGain(v, team.exo, weights, options, d);
  if (d.status != RegulationStatus::kOk) return finish(d.status, tag + d.reason);
  DesignObserverGain(v, weights, options, d);
  if (d.status != RegulationStatus::kOk) return finish(d.status, tag + d.reason);
  return finish(RegulationStatus::kOk, "");
}

RegulationController MakeRegulationController(const RegulatedVehicle& vehicle, const VehicleRegulatorDesign& d) {
  RegulationController c;
  if (d.status != RegulationStatus::kOk) return c;
  const Eigen::Index n = vehicle.A.rows(), r = d.Bc2.rows(), m = vehicle.C.rows(), p = vehicle.B.cols();
  c.n = static_cast<int>(n);
  c.r = static_cast<int>(r);
  const MatrixXd& Br = d.input.Br;
  c.Ac = MatrixXd::Zero(n + r, n + r);
  c.Ac.topLeftCorner(n, n) = vehicle.A + Br * d.Cc1 - d.degree * d.Bc1 * vehicle.C;
  c.Ac.topRightCorner(n, r) = Br * d.Cc2;
  c.Ac.bottomRightCorner(r, r) = d.Aa.bottomRightCorner(r, r);
  c.Be.resize(n + r, m);
  c.Be << d.Bc1, d.Bc2;
  c.Bn = MatrixXd::Zero(n + r, m);
  c.Bn.topRows(n) = d.Bc1;
  c.Cc = MatrixXd::Zero(p, n + r);
  c.ur = VectorXd::Zero(p);
  for (size_t k = 0; k < d.input.channels.usable.size(); ++k) {
    const Eigen::Index ch = d.input.channels.usable[k];
    c.Cc.block(ch, 0, 1, n) = d.Cc1.row(static_cast<Eigen::Index>(k));
    c.Cc.block(ch, n, 1, r) = d.Cc2.row(static_cast<Eigen::Index>(k));
    c.ur(ch) = d.input.ur(static_cast<Eigen::Index>(k));
  }
  c.Chat = MatrixXd::Zero(m, n + r);
  c.Chat.leftCols(n) = vehicle.C;
  return c;
}

TeamRegulationDesign DesignTeamRegulation(const RegulationTeam& team,
                                          const std::vector<std::vector<ActuatorFault>>& faults,
                                          const std::vector<RegulationWeights>& weights,
                                          const RegulationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  TeamRegulationDesign out;
  auto finish = [&](RegulationStatus status, std::string reason) {
    out.status = status;
    out.reason = std::move(reason);
    out.solve_ms = Elapsed(t0, 1e3);
    return out;
  };
  const int N = team.size();
  if (N == 0) return finish(RegulationStatus::kBadInput, "team has no vehicles");
  if (static_cast<int>(faults.size()) != N || static_cast<int>(weights.size()) != N)
    return finish(RegulationStatus::kBadInput, "faults (" + std::to_string(faults.size()) + ") and weights (" +
                                                   std::to_string(weights.size()) + ") must have one entry per vehicle (" +
                                                   std::to_string(N) + ")");
  out.kappa = options.kappa;
  if (!(options.kappa > 0.0) || !std::isfinite(options.kappa))
    return finish(RegulationStatus::kBadInput, "options.kappa = " + std::to_string(options.kappa) + ", expected > 0");
  out.mu = SolvePinningScale(team.LL, options.kappa);
  if (out.mu.status != RegulationStatus::kOk) return finish(out.mu.status, out.mu.reason);
  for (int i = 0; i < N; ++i) {
    out.designs.push_back(DesignVehicleRegulator(team, i, faults[static_cast<size_t>(i)], weights[static_cast<size_t>(i)],
                                                 out.mu.mu(i), options));
    const auto& d = out.designs.back();
    if (!d.ok()) return finish(d.status, d.reason);
    out.controllers.push_back(MakeRegulationController(team.vehicles[static_cast<size_t>(i)], d));
  }
  // Literal Gershgorin test of Theorem 6.1 (informative).
  double beta = std::numeric_limits<double>::infinity();
  for (const auto& d : out.designs) beta = std::min(beta, internal::MinEigSym(d.P));
  for (int i = 0; i < N; ++i) {
    const auto& d = out.designs[static_cast<size_t>(i)];
    const Eigen::Index pr = d.Ba.cols();
    const MatrixXd Rr = RestrictedR(weights[static_cast<size_t>(i)], d.input.channels);
    const MatrixXd G = d.Ba * Rr.llt().solve(d.Ba.transpose());
    (void)pr;
    const double gamma = Eigen::JacobiSVD<MatrixXd>(G).singularValues()(0) / d.degree;
    const double alpha = -internal::MinEigSym(MatrixXd(-d.P));
    GershgorinRow row;
    row.lhs = weights[static_cast<size_t>(i)].q / alpha;  // lambda_min(blkdiag(C'QC, 0)) = 0 for m < n + r
    for (int j = 0; j < N; ++j) {
      if (j == i || team.LL(i, j) == 0.0) continue;
      const MatrixXd BC = d.Bc2 * team.vehicles[static_cast<size_t>(j)].C;
      const double s = Eigen::JacobiSVD<MatrixXd>(BC).singularValues()(0);
      row.rhs += s * s;
    }
    row.rhs /= gamma * beta;
    row.holds = row.lhs > row.rhs;
    out.gershgorin.push_back(row);
  }
  std::vector<int> all(static_cast<size_t>(N));
  for (int i = 0; i < N; ++i) all[static_cast<size_t>(i)] = i;
  out.certificate = CertifyRegulation(team, out.designs, all, options.min_decay);
  if (!out.certificate.certified()) return finish(out.certificate.status, out.certificate.reason);
  return finish(RegulationStatus::kOk, "");
}

KappaChoice ChooseObserverScale(const RegulationTeam& team,
                                const std::vector<std::vector<std::vector<ActuatorFault>>>& configurations,
                                const std::vector<RegulationWeights>& weights, const RegulationOptions& options,
                                double factor) {
  KappaChoice out;
  const int N = team.size();
  if (static_cast<int>(weights.size()) != N) {
    out.reason = "weights must have one entry per vehicle";
    return out;
  }
  if (!(factor >= 1.0)) {
    out.reason = "kappa factor = " + std::to_string(factor) + ", expected >= 1";
    return out;
  }
  std::vector<std::vector<std::vector<ActuatorFault>>> configs = configurations;
  configs.insert(configs.begin(), std::vector<std::vector<ActuatorFault>>(static_cast<size_t>(N)));  // healthy
  for (size_t k = 0; k < configs.size(); ++k) {
    if (static_cast<int>(configs[k].size()) != N) {
      out.reason = "fault configuration " + std::to_string(k) + " has " + std::to_string(configs[k].size()) +
                   " entries, expected one per vehicle";
      return out;
    }
    for (int i = 0; i < N; ++i) {
      if (k > 0 && configs[k][static_cast<size_t>(i)].empty()) continue;  // healthy: already done
      RegulationOptions o = options;
      o.kappa = 1.0;  // P1 does not depend on kappa
      if (auto why = ValidateDesignInputs(team, i, weights[static_cast<size_t>(i)], o); !why.empty()) {
        out.reason = why;
        return out;
      }
      VehicleRegulatorDesign d;
      d.degree = team.LL(i, i);
      d.input = AnalyseFaultedInput(team.vehicles[static_cast<size_t>(i)], configs[k][static_cast<size_t>(i)]);
      if (d.input.status != RegulationStatus::kOk) {
        out.status = d.input.status;
        out.reason = d.input.reason;
        return out;
      }
      DesignLocalGain(team.vehicles[static_cast<size_t>(i)], team.exo, weights[static_cast<size_t>(i)], o, d);
      if (!d.ok()) {
        out.status = d.status;
        out.reason = d.reason;
        return out;
      }
      const auto s = MinimumObserverScale(team.vehicles[static_cast<size_t>(i)], d.Cc1,
                                          RestrictedR(weights[static_cast<size_t>(i)], d.input.channels), o);
      if (s.status != RegulationStatus::kOk) {
        out.status = s.status;
        out.reason = s.reason;
        return out;
      }
      out.kappa_min = std::max(out.kappa_min, s.kappa_min);
    }
  }
  out.kappa = factor * out.kappa_min;
  out.status = RegulationStatus::kOk;
  return out;
}

RegulationReconfiguration ReconfigureRegulationVehicle(const RegulationTeam& team, const TeamRegulationDesign& current,
                                                       int index, const std::vector<ActuatorFault>& faults,
                                                       const RegulationWeights& weights,
                                                       const RegulationOptions& options, double h) {
  const auto t0 = std::chrono::steady_clock::now();
  RegulationReconfiguration out;
  auto finish = [&](RegulationStatus status, std::string reason) {
    out.status = status;
    out.reason = std::move(reason);
    out.solve_us = Elapsed(t0, 1e6);
    return out;
  };
  if (static_cast<int>(current.designs.size()) != team.size() || current.mu.mu.size() != team.size())
    return finish(RegulationStatus::kBadInput, "current design does not match the team (" +
                                                   std::to_string(current.designs.size()) + " designs for " +
                                                   std::to_string(team.size()) + " vehicles)");
  if (index < 0 || index >= team.size())
    return finish(RegulationStatus::kBadInput, "vehicle index " + std::to_string(index) + " out of range");
  RegulationOptions o = options;
  o.kappa = current.kappa;  // fault-independent, fixed offline together with mu
  out.design = DesignVehicleRegulator(team, index, faults, weights, current.mu.mu(index), o);
  if (!out.design.ok()) return finish(out.design.status, out.design.reason);
  std::vector<VehicleRegulatorDesign> designs = current.designs;
  designs[static_cast<size_t>(index)] = out.design;
  const std::vector<int> members = LocalMembers(team, index);
  out.certificate = CertifyRegulation(team, designs, members, options.min_decay);
  if (!out.certificate.certified()) return finish(out.certificate.status, out.certificate.reason);
  out.controller = MakeRegulationController(team.vehicles[static_cast<size_t>(index)], out.design);
  if (h > 0.0) {
    std::vector<RegulationController> controllers = current.controllers;
    controllers[static_cast<size_t>(index)] = out.controller;
    std::vector<TruePlantInput> plants;
    for (int i = 0; i < team.size(); ++i)
      plants.push_back(PlantAssumedBy(team.vehicles[static_cast<size_t>(i)], designs[static_cast<size_t>(i)]));
    out.sampled = CheckControlPeriod(team, controllers, plants, members, h);
    if (!out.sampled.certified()) return finish(out.sampled.status, out.sampled.reason);
  }
  return finish(RegulationStatus::kOk, "");
}

}  // namespace fdir::supervisor_free
