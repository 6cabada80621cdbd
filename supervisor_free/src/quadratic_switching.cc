#include "supervisor_free/quadratic_switching.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

HealthyLocalGain DesignHealthyLocalGain(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                                        const Eigen::Ref<const MatrixXd>& Q, double lambda_bar) {
  if (!(lambda_bar >= 1.0) || !std::isfinite(lambda_bar))
    throw DesignError("DesignHealthyLocalGain: lambda_bar must be finite and >= 1");
  internal::RequireSpd(Q, "DesignHealthyLocalGain", "Q");
  HealthyLocalGain out;
  out.lambda_bar = lambda_bar;
  out.care = SolveCare(A, B, lambda_bar * Q, 0.5 * MatrixXd::Identity(B.cols(), B.cols()));
  out.P = out.care.P;
  out.K = -B.transpose() * out.P;
  out.closed_loop_eigenvalues = Eigen::EigenSolver<MatrixXd>(A + B * out.K, false).eigenvalues();
  return out;
}

SwitchingCertificate CertifyQuadraticSwitching(const AugmentedModel& model, const SwitchingTopology& topology,
                                               const std::vector<MatrixXd>& K2, const Eigen::Ref<const MatrixXd>& Pa,
                                               const Eigen::Ref<const MatrixXd>& Qa, double tolerance) {
  const Eigen::Index N = topology.num_followers();
  internal::RequireSize(Pa, model.na(), model.na(), "CertifyQuadraticSwitching", "P^a");
  internal::RequireSize(Qa, model.na(), model.na(), "CertifyQuadraticSwitching", "Q^a");
  const MatrixXd IN = MatrixXd::Identity(N, N);
  const MatrixXd IP = internal::Kron(IN, Pa), IQ = internal::Kron(IN, Qa);
  SwitchingCertificate cert;
  cert.tolerance = tolerance;
  cert.certified = true;
  for (const MatrixXd& L22 : topology.L22) {
    const MatrixXd Acl = VirtualClosedLoop(model, L22, K2);
    const MatrixXd PA = IP * Acl;
    cert.lyapunov_max_eig.push_back(-internal::MinEigSym(-(PA + PA.transpose() + IQ)));
    cert.closed_loop_max_real.push_back(internal::MaxRealEig(Acl));
    cert.certified &= cert.lyapunov_max_eig.back() <= tolerance && cert.closed_loop_max_real.back() < 0.0;
  }
  return cert;
}

QuadraticSwitchingDesign DesignQuadraticSwitching(const AugmentedModel& model, const SwitchingTopology& topology,
                                                  const Eigen::Ref<const MatrixXd>& Q,
                                                  const QuadraticSwitchingOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const char* where = "DesignQuadraticSwitching";
  if (!(options.c_bar > 0.0) || !(options.c_min > 0.0))
    throw DesignError(std::string(where) + ": c_bar and c_min must be > 0");
  const int N = topology.num_followers();
  if (N < 1 || topology.num_graphs() < 1) throw DesignError(std::string(where) + ": empty topology");
  const MatrixXd Q2 = options.Q2.size() ? options.Q2 : MatrixXd::Identity(model.p, model.p);
  QuadraticSwitchingDesign out;
  out.follower_ids = topology.follower_ids;
  out.c_bar = options.c_bar;
  out.Qa = AugmentedWeight(Q, Q2, options.epsilon2);

  // (5.28): variables c_1..c_N; one N x N block per graph, one LP block c_i - c_min >= 0.
  SdpProblem problem(N);
  for (const MatrixXd& L22 : topology.L22) {
    const int b = problem.AddMatrixBlock(N);
    problem.SetConstant(b, -2.0 * options.c_bar * MatrixXd::Identity(N, N));
    for (int i = 0; i < N; ++i) {
      MatrixXd Fi = MatrixXd::Zero(N, N);
      Fi.col(i) += L22.col(i);  // L22 E_ii + E_ii L22'
      Fi.row(i) += L22.col(i).transpose();
      problem.SetCoefficient(b, i, Fi);
    }
  }
  const int lp = problem.AddLinearBlock(N);
  problem.SetConstant(lp, MatrixXd::Constant(N, 1, -options.c_min));
  for (int i = 0; i < N; ++i) {
    MatrixXd g = MatrixXd::Zero(N, 1);
    g(i) = 1.0;
    problem.SetCoefficient(lp, i, g);
  }
  problem.SetObjective(VectorXd::Ones(N));
  out.sdp = problem.Solve(options.sdp);
  if (!out.sdp.ok())
    throw DesignError(std::string(where) + ": (5.28) L22^k C + C L22^k' >= 2 c_bar I has no solution for the " +
                      std::to_string(topology.num_graphs()) +
                      " graphs (no common diagonal Lyapunov scaling; use the convex-hull design or other "
                      "graphs): " + out.sdp.message);
  out.c = out.sdp.y;

  out.care = SolveCare(model.Aa, model.Ba, out.Qa,
                       MatrixXd::Identity(model.m, model.m) / (2.0 * options.c_bar));
  out.Pa = out.care.P;
  for (int i = 0; i < N; ++i) out.K2.push_back(-out.c(i) * model.Ba.transpose() * out.Pa);
  out.certificate =
      CertifyQuadraticSwitching(model, topology, out.K2, out.Pa, out.Qa, options.certificate_tolerance);
  out.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace fdir::supervisor_free
