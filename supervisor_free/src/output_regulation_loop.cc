// Chapter 6 closed loop: sampled controller, team closed loop, eigenvalue certificate, sampled-loop
// check, network regulator equations, bound (6.38) and exact cost (output_regulation.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "linalg.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/output_regulation.h"
#include "supervisor_free/riccati.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

double MaxAbsEig(const MatrixXd& X) {
  if (X.size() == 0) return 0.0;
  Eigen::EigenSolver<MatrixXd> es(X, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

std::string MembersText(const RegulationTeam& team, const std::vector<int>& members) {
  std::ostringstream os;
  os << "{";
  for (size_t k = 0; k < members.size(); ++k) os << (k ? ", " : "") << team.ids[static_cast<size_t>(members[k])];
  os << "}";
  return os.str();
}

std::string CheckMembers(const RegulationTeam& team, const std::vector<int>& members) {
  if (members.empty()) return "no members to check";
  for (size_t k = 0; k < members.size(); ++k) {
    if (members[k] < 0 || members[k] >= team.size()) return "member index " + std::to_string(members[k]) + " out of range";
    for (size_t l = 0; l < k; ++l)
      if (members[l] == members[k]) return "member index " + std::to_string(members[k]) + " repeated";
  }
  return {};
}

}  // namespace

SampledRegulationController DiscretizeRegulationController(const RegulationController& c, double h) {
  SampledRegulationController out;
  out.h = h;
  if (c.Ac.size() == 0) {
    out.reason = "DiscretizeRegulationController: empty controller (its design failed)";
    return out;
  }
  if (!(h > 0.0) || !std::isfinite(h)) {
    out.reason = "DiscretizeRegulationController: control period h = " + std::to_string(h) + ", expected > 0";
    return out;
  }
  const Eigen::Index m = c.Be.cols();
  MatrixXd Bin(c.Ac.rows(), 2 * m);
  Bin << c.Be, c.Bn;
  // One matrix exponential of the stiff controller: exact for any h (no step-size limit).
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(c.Ac, Bin, h);
  out.Phi = zoh.Ad;
  out.Ge = zoh.Bd.leftCols(m);
  out.Gn = zoh.Bd.rightCols(m);
  out.Cc = c.Cc;
  out.ur = c.ur;
  out.Chat = c.Chat;
  out.stiffness = MaxAbsEig(c.Ac);
  if (!out.Phi.allFinite()) {
    out.reason = "DiscretizeRegulationController: the matrix exponential is not finite at h = " + std::to_string(h);
    return out;
  }
  out.status = RegulationStatus::kOk;
  return out;
}

VectorXd StepRegulationController(const SampledRegulationController& c, VectorXd& xc,
                                  const Eigen::Ref<const VectorXd>& e, const Eigen::Ref<const VectorXd>& s) {
  if (c.status != RegulationStatus::kOk || xc.size() != c.Phi.rows() || e.size() != c.Ge.cols() ||
      s.size() != c.Gn.cols())
    throw std::invalid_argument("StepRegulationController: controller not usable or x_c / e / s of the wrong size");
  const VectorXd u = c.Cc * xc + c.ur;
  xc = c.Phi * xc + c.Ge * e + c.Gn * s;
  return u;
}

TruePlantInput MakeTruePlantInput(const RegulatedVehicle& vehicle, const std::vector<ActuatorFault>& faults,
                                  std::string* reason) {
  TruePlantInput out;
  out.B_eff = vehicle.B;
  out.stuck_input = VectorXd::Zero(vehicle.B.rows());
  try {
    const ChannelSets ch = AnalyseFaults(static_cast<int>(vehicle.B.cols()), faults, 1.0);
    out.B_eff = EffectiveInputMatrix(vehicle.B, ch);
    out.stuck_input = vehicle.B * ch.stuck_value;
    if (reason) reason->clear();
  } catch (const DesignError& e) {
    if (reason) *reason = e.what();
  }
  return out;
}

TruePlantInput PlantAssumedBy(const RegulatedVehicle& vehicle, const VehicleRegulatorDesign& design) {
  TruePlantInput out;
  if (design.input.channels.m != vehicle.B.cols()) {
    out.B_eff = vehicle.B;
    out.stuck_input = VectorXd::Zero(vehicle.B.rows());
    return out;
  }
  out.B_eff = EffectiveInputMatrix(vehicle.B, design.input.channels);
  out.stuck_input = vehicle.B * design.input.channels.stuck_value;
  return out;
}

std::vector<int> LocalMembers(const RegulationTeam& team, int index) {
  std::vector<int> members;
  for (int j = 0; j < team.size(); ++j)
    if (j == index || team.LL(index, j) != 0.0) members.push_back(j);
  return members;
}

RegulationClosedLoop BuildRegulationClosedLoop(const RegulationTeam& team,
                                               const std::vector<RegulationController>& controllers,
                                               const std::vector<TruePlantInput>& plants,
                                               const std::vector<int>& members) {
  RegulationClosedLoop out;
  if (static_cast<int>(controllers.size()) != team.size() || static_cast<int>(plants.size()) != team.size()) {
    out.reason = "BuildRegulationClosedLoop: one controller and one plant input per vehicle required";
    return out;
  }
  if (auto why = CheckMembers(team, members); !why.empty()) {
    out.reason = "BuildRegulationClosedLoop: " + why;
    return out;
  }
  const Eigen::Index m = team.m(), r = team.r();
  Eigen::Index dim = 0, pu = 0;
  std::vector<Eigen::Index> uoff;
  for (int i : members) {
    const auto& v = team.vehicles[static_cast<size_t>(i)];
    const auto& c = controllers[static_cast<size_t>(i)];
    const auto& pl = plants[static_cast<size_t>(i)];
    const Eigen::Index n = v.A.rows(), p = v.B.cols();
    if (c.Ac.rows() != n + r || c.Cc.rows() != p || pl.B_eff.rows() != n || pl.B_eff.cols() != p ||
        pl.stuck_input.size() != n) {
      out.reason = "BuildRegulationClosedLoop: vehicle " + std::to_string(team.ids[static_cast<size_t>(i)]) +
                   ": controller or plant input does not match its model (empty controller: its design failed)";
      return out;
    }
    out.offset.push_back(dim);
    uoff.push_back(pu);
    dim += 2 * n + r;
    pu += p;
  }
  const Eigen::Index K = static_cast<Eigen::Index>(members.size());
  out.members = members;
  out.M = MatrixXd::Zero(dim, dim);
  out.Nw = MatrixXd::Zero(dim, r);
  out.c = VectorXd::Zero(dim);
  out.Cy = MatrixXd::Zero(K * m, dim);
  out.E = MatrixXd::Zero(K * m, dim);
  out.Ew = MatrixXd::Zero(K * m, r);
  out.Cu = MatrixXd::Zero(pu, dim);
  out.uc = VectorXd::Zero(pu);
  for (Eigen::Index a = 0; a < K; ++a) {
    const int i = members[static_cast<size_t>(a)];
    const auto& v = team.vehicles[static_cast<size_t>(i)];
    const auto& c = controllers[static_cast<size_t>(i)];
    const auto& pl = plants[static_cast<size_t>(i)];
    const Eigen::Index n = v.A.rows(), rho = n + r, ox = out.offset[static_cast<size_t>(a)], oc = ox + n;
    // Plant: x' = A x + B_eff (Cc xc + ur) + B ubar.
    out.M.block(ox, ox, n, n) = v.A;
    out.M.block(ox, oc, n, rho) = pl.B_eff * c.Cc;
    out.c.segment(ox, n) = pl.B_eff * c.ur + pl.stuck_input;
    // Controller: xc' = Ac xc + Be e + Bn s.
    out.M.block(oc, oc, rho, rho) = c.Ac;
    out.Nw.block(oc, 0, rho, r) = -team.pinning(i) * c.Be * team.exo.R;
    out.Cy.block(a * m, ox, m, n) = v.C;
    out.Ew.block(a * m, 0, m, r) = -team.pinning(i) * team.exo.R;
    for (Eigen::Index b = 0; b < K; ++b) {
      const int j = members[static_cast<size_t>(b)];
      const double l = team.LL(i, j);
      if (l == 0.0) continue;
      const auto& vj = team.vehicles[static_cast<size_t>(j)];
      const Eigen::Index oxj = out.offset[static_cast<size_t>(b)], ocj = oxj + vj.A.rows();
      out.M.block(oc, oxj, rho, vj.A.rows()) += l * c.Be * vj.C;
      out.E.block(a * m, oxj, m, vj.A.rows()) += l * vj.C;
      if (j != i) out.M.block(oc, ocj, rho, controllers[static_cast<size_t>(j)].Chat.cols()) +=
          -l * c.Bn * controllers[static_cast<size_t>(j)].Chat;
    }
    out.Cu.block(uoff[static_cast<size_t>(a)], oc, v.B.cols(), rho) = c.Cc;
    out.uc.segment(uoff[static_cast<size_t>(a)], v.B.cols()) = c.ur;
  }
  out.status = RegulationStatus::kOk;
  return out;
}

RegulationCertificate CertifyRegulation(const RegulationTeam& team, const std::vector<VehicleRegulatorDesign>& designs,
                                        const std::vector<int>& members, double min_decay) {
  RegulationCertificate out;
  if (static_cast<int>(designs.size()) != team.size()) {
    out.reason = "CertifyRegulation: " + std::to_string(designs.size()) + " designs for " + std::to_string(team.size()) +
                 " vehicles";
    return out;
  }
  if (auto why = CheckMembers(team, members); !why.empty()) {
    out.reason = "CertifyRegulation: " + why;
    return out;
  }
  const Eigen::Index m = team.m(), r = team.r(), K = static_cast<Eigen::Index>(members.size());
  std::vector<MatrixXd> ABC1, BC2, Bc2, Cs, As, Bc1;
  for (int i : members) {
    const auto& d = designs[static_cast<size_t>(i)];
    const auto& v = team.vehicles[static_cast<size_t>(i)];
    if (!d.ok()) {
      out.reason = "CertifyRegulation: vehicle " + std::to_string(team.ids[static_cast<size_t>(i)]) +
                   " has no design: " + d.reason;
      return out;
    }
    ABC1.push_back(v.A + d.input.Br * d.Cc1);
    BC2.push_back(d.input.Br * d.Cc2);
    Bc2.push_back(d.Bc2);
    Bc1.push_back(d.Bc1);
    Cs.push_back(v.C);
    As.push_back(v.A);
  }
  MatrixXd Lsub(K, K);
  for (Eigen::Index a = 0; a < K; ++a)
    for (Eigen::Index b = 0; b < K; ++b) Lsub(a, b) = team.LL(members[static_cast<size_t>(a)], members[static_cast<size_t>(b)]);
  const MatrixXd Ctilde = internal::Kron(Lsub, MatrixXd::Identity(m, m)) * internal::BlockDiag(Cs);
  const Eigen::Index nx = Ctilde.cols();
  MatrixXd A1(nx + K * r, nx + K * r);
  A1 << internal::BlockDiag(ABC1), internal::BlockDiag(BC2), internal::BlockDiag(Bc2) * Ctilde,
      internal::Kron(MatrixXd::Identity(K, K), team.exo.S);
  const MatrixXd A3 = internal::BlockDiag(As) - internal::BlockDiag(Bc1) * Ctilde;
  out.abar1_margin = internal::MaxRealEig(A1);
  out.abar3_margin = internal::MaxRealEig(A3);
  out.margin = std::max(out.abar1_margin, out.abar3_margin);
  out.stiffness = std::max(MaxAbsEig(A1), MaxAbsEig(A3));
  if (!(out.margin < -min_decay)) {
    std::ostringstream os;
    os << "closed loop of vehicles " << MembersText(team, members) << " not certified: max Re eig(Abar_1) = "
       << out.abar1_margin << ", max Re eig(Abar_3) = " << out.abar3_margin << " (required < -" << min_decay << ")";
    out.status = RegulationStatus::kUncertified;
    out.reason = os.str();
    return out;
  }
  out.status = RegulationStatus::kOk;
  return out;
}

SampledLoopCheck CheckControlPeriod(const RegulationTeam& team, const std::vector<RegulationController>& controllers,
                                    const std::vector<TruePlantInput>& plants, const std::vector<int>& members,
                                    double h, double margin) {
  SampledLoopCheck out;
  out.h = h;
  if (!(h > 0.0) || !std::isfinite(h)) {
    out.reason = "control period h = " + std::to_string(h) + " s, expected finite > 0";
    return out;
  }
  const RegulationClosedLoop loop = BuildRegulationClosedLoop(team, controllers, plants, members);
  if (loop.status != RegulationStatus::kOk) {
    out.status = loop.status;
    out.reason = loop.reason;
    return out;
  }
  out.continuous_margin = internal::MaxRealEig(loop.M);
  const Eigen::Index m = team.m(), r = team.r(), K = static_cast<Eigen::Index>(members.size());
  std::vector<SampledRegulationController> sc;
  std::vector<ZeroOrderHold> plant;
  for (int i : members) {
    sc.push_back(DiscretizeRegulationController(controllers[static_cast<size_t>(i)], h));
    if (sc.back().status != RegulationStatus::kOk) {
      out.status = sc.back().status;
      out.reason = sc.back().reason;
      return out;
    }
    plant.push_back(DiscretizeZeroOrderHold(team.vehicles[static_cast<size_t>(i)].A, plants[static_cast<size_t>(i)].B_eff, h));
  }
  const Eigen::Index dim = loop.M.rows();
  MatrixXd Md = MatrixXd::Zero(dim, dim);
  for (Eigen::Index a = 0; a < K; ++a) {
    const int i = members[static_cast<size_t>(a)];
    const auto& v = team.vehicles[static_cast<size_t>(i)];
    const Eigen::Index n = v.A.rows(), rho = n + r, ox = loop.offset[static_cast<size_t>(a)], oc = ox + n;
    const auto& c = sc[static_cast<size_t>(a)];
    Md.block(ox, ox, n, n) = plant[static_cast<size_t>(a)].Ad;
    Md.block(ox, oc, n, rho) = plant[static_cast<size_t>(a)].Bd * c.Cc;
    Md.block(oc, oc, rho, rho) = c.Phi;
    for (Eigen::Index b = 0; b < K; ++b) {
      const int j = members[static_cast<size_t>(b)];
      const double l = team.LL(i, j);
      if (l == 0.0) continue;
      const auto& vj = team.vehicles[static_cast<size_t>(j)];
      const Eigen::Index oxj = loop.offset[static_cast<size_t>(b)], ocj = oxj + vj.A.rows();
      Md.block(oc, oxj, rho, vj.A.rows()) += l * c.Ge * vj.C;
      if (j != i) Md.block(oc, ocj, rho, sc[static_cast<size_t>(b)].Chat.cols()) += -l * c.Gn * sc[static_cast<size_t>(b)].Chat;
    }
  }
  (void)m;
  out.spectral_radius = MaxAbsEig(Md);
  if (!(out.spectral_radius < 1.0 - margin)) {
    std::ostringstream os;
    os << "control period h = " << h << " s too long for vehicles " << MembersText(team, members)
       << ": spectral radius of the sampled loop = " << out.spectral_radius << " >= 1 (continuous loop max Re eig = "
       << out.continuous_margin << "); shorten the control period";
    out.status = RegulationStatus::kUncertified;
    out.reason = os.str();
    return out;
  }
  out.status = RegulationStatus::kOk;
  return out;
}

TeamRegulatorSolution SolveTeamRegulatorEquations(const RegulationClosedLoop& loop, const ExoSystem& exo) {
  TeamRegulatorSolution out;
  if (loop.status != RegulationStatus::kOk) {
    out.reason = "SolveTeamRegulatorEquations: invalid closed loop: " + loop.reason;
    return out;
  }
  const double margin = internal::MaxRealEig(loop.M);
  if (!(margin < 0.0)) {
    out.status = RegulationStatus::kNoSolution;
    out.reason = "the closed loop is not Hurwitz (max Re eig = " + std::to_string(margin) + "): no steady state";
    return out;
  }
  const Eigen::Index r = exo.S.rows(), dim = loop.M.rows();
  out.augmented = loop.c.norm() > 0.0;
  const Eigen::Index ra = r + (out.augmented ? 1 : 0);
  MatrixXd Sa = MatrixXd::Zero(ra, ra), Na = MatrixXd::Zero(dim, ra);
  Sa.topLeftCorner(r, r) = exo.S;
  Na.leftCols(r) = loop.Nw;
  if (out.augmented) Na.col(r) = loop.c;
  // Z S_a - M Z = N_a column by column through S_a's (real) Schur form would be cheaper; the
  // Kronecker form is exact and small here (dim z * r_a unknowns).
  const MatrixXd K = internal::Kron(Sa.transpose(), MatrixXd::Identity(dim, dim)) -
                     internal::Kron(MatrixXd::Identity(ra, ra), loop.M);
  Eigen::PartialPivLU<MatrixXd> lu(K);
  const VectorXd z = lu.solve(Eigen::Map<const VectorXd>(Na.data(), dim * ra));
  out.Z = Eigen::Map<const MatrixXd>(z.data(), dim, ra);
  MatrixXd Ewa = MatrixXd::Zero(loop.Ew.rows(), ra);
  Ewa.leftCols(r) = loop.Ew;
  out.regulation_residual = (loop.E * out.Z + Ewa).cwiseAbs().maxCoeff();
  out.status = RegulationStatus::kOk;
  return out;
}

RegulationBound ComputeRegulationBound(const RegulationTeam& team, const std::vector<VehicleRegulatorDesign>& designs,
                                       const std::vector<RegulationWeights>& weights,
                                       const Eigen::Ref<const VectorXd>& deviation) {
  RegulationBound out;
  const int N = team.size();
  if (static_cast<int>(designs.size()) != N || static_cast<int>(weights.size()) != N) {
    out.reason = "ComputeRegulationBound: one design and one weight set per vehicle required";
    return out;
  }
  const Eigen::Index m = team.m(), r = team.r();
  std::vector<MatrixXd> ABC1, BC2, Bc2, Cs, CQC, X3;
  std::vector<MatrixXd> Cc1, Cc2, Rr;
  Eigen::Index nx = 0;
  for (int i = 0; i < N; ++i) {
    const auto& d = designs[static_cast<size_t>(i)];
    const auto& v = team.vehicles[static_cast<size_t>(i)];
    if (!d.ok()) {
      out.reason = "ComputeRegulationBound: vehicle " + std::to_string(team.ids[static_cast<size_t>(i)]) + " has no design";
      return out;
    }
    ABC1.push_back(v.A + d.input.Br * d.Cc1);
    BC2.push_back(d.input.Br * d.Cc2);
    Bc2.push_back(d.Bc2);
    Cs.push_back(v.C);
    CQC.push_back(v.C.transpose() * weights[static_cast<size_t>(i)].Q * v.C);
    X3.push_back(d.X2 / d.cost_scale);
    Cc1.push_back(d.Cc1);
    Cc2.push_back(d.Cc2);
    MatrixXd R(d.Cc1.rows(), d.Cc1.rows());
    for (Eigen::Index a = 0; a < R.rows(); ++a)
      for (Eigen::Index b = 0; b < R.cols(); ++b)
        R(a, b) = weights[static_cast<size_t>(i)].R(d.input.channels.usable[static_cast<size_t>(a)],
                                                    d.input.channels.usable[static_cast<size_t>(b)]);
    Rr.push_back(R);
    nx += v.A.rows();
  }
  if (deviation.size() != 2 * nx + N * r) {
    out.reason = "ComputeRegulationBound: deviation has " + std::to_string(deviation.size()) + " entries, expected " +
                 std::to_string(2 * nx + N * r) + " (per vehicle [dx; dx_c^1; dx_c^2])";
    return out;
  }
  const MatrixXd Ctilde = internal::Kron(team.LL, MatrixXd::Identity(m, m)) * internal::BlockDiag(Cs);
  const Eigen::Index n1 = nx + N * r;
  MatrixXd A1(n1, n1);
  A1 << internal::BlockDiag(ABC1), internal::BlockDiag(BC2), internal::BlockDiag(Bc2) * Ctilde,
      internal::Kron(MatrixXd::Identity(N, N), team.exo.S);
  if (!(internal::MaxRealEig(A1) < 0.0)) {
    out.status = RegulationStatus::kUncertified;
    out.reason = "Abar_1 is not Hurwitz: the bound (6.38) does not exist";
    return out;
  }
  // W_1 = blkdiag(C'QC, 0) + 2 C_c' R C_c over [x_1T; x_3T], C_c = [blkdiag(Cc1), blkdiag(Cc2)].
  MatrixXd Cc(0, n1);
  {
    const MatrixXd C1 = internal::BlockDiag(Cc1), C2 = internal::BlockDiag(Cc2);
    Cc.resize(C1.rows(), n1);
    Cc << C1, C2;
  }
  MatrixXd W1 = 2.0 * Cc.transpose() * internal::BlockDiag(Rr) * Cc;
  W1.topLeftCorner(nx, nx) += internal::BlockDiag(CQC);
  try {
    out.P1 = internal::Symmetrize(SolveContinuousLyapunov(A1, W1));
  } catch (const DesignError& e) {
    out.status = RegulationStatus::kNoSolution;
    out.reason = std::string("(6.34): ") + e.what();
    return out;
  }
  out.P3 = internal::BlockDiag(X3);
  // Split the deviation into a = dx, b = dx_c^1, c = dx_c^2 (stacked over vehicles).
  VectorXd a(nx), b(nx), c(N * r);
  Eigen::Index o = 0, ox = 0;
  for (int i = 0; i < N; ++i) {
    const Eigen::Index n = team.vehicles[static_cast<size_t>(i)].A.rows();
    a.segment(ox, n) = deviation.segment(o, n);
    b.segment(ox, n) = deviation.segment(o + n, n);
    c.segment(i * r, r) = deviation.segment(o + 2 * n, r);
    o += 2 * n + r;
    ox += n;
  }
  VectorXd x13(n1);
  x13 << a, c;
  const VectorXd x2 = b - a;
  out.bound = x13.dot(out.P1 * x13) + 2.0 * x2.dot(out.P3 * x2);
  const MatrixXd P11 = out.P1.topLeftCorner(nx, nx), P12 = out.P1.topRightCorner(nx, N * r),
                 P22 = out.P1.bottomRightCorner(N * r, N * r);
  out.thesis_bound = a.dot((P11 - out.P3) * a) - 2.0 * a.dot(out.P3 * b) + 2.0 * a.dot(P12 * c) +
                     2.0 * b.dot(out.P3 * b) + c.dot(P22 * c);
  out.status = RegulationStatus::kOk;
  return out;
}

RegulationCost ExactRegulationCost(const RegulationClosedLoop& loop, const std::vector<RegulationWeights>& weights,
                                   const Eigen::Ref<const VectorXd>& deviation) {
  RegulationCost out;
  if (loop.status != RegulationStatus::kOk) {
    out.reason = "ExactRegulationCost: invalid closed loop: " + loop.reason;
    return out;
  }
  if (deviation.size() != loop.M.rows()) {
    out.reason = "ExactRegulationCost: deviation has " + std::to_string(deviation.size()) + " entries, expected " +
                 std::to_string(loop.M.rows());
    return out;
  }
  std::vector<MatrixXd> Q, R;
  for (int i : loop.members) {
    if (i >= static_cast<int>(weights.size())) {
      out.reason = "ExactRegulationCost: no weights for member " + std::to_string(i);
      return out;
    }
    Q.push_back(weights[static_cast<size_t>(i)].Q);
    R.push_back(weights[static_cast<size_t>(i)].R);
  }
  const MatrixXd Qb = internal::BlockDiag(Q), Rb = internal::BlockDiag(R);
  if (Qb.rows() != loop.Cy.rows() || Rb.rows() != loop.Cu.rows()) {
    out.reason = "ExactRegulationCost: weight sizes do not match the loop's outputs and inputs";
    return out;
  }
  if (!(internal::MaxRealEig(loop.M) < 0.0)) {
    out.status = RegulationStatus::kUncertified;
    out.reason = "ExactRegulationCost: the closed loop is not Hurwitz: J is infinite";
    return out;
  }
  const MatrixXd W = loop.Cy.transpose() * Qb * loop.Cy + loop.Cu.transpose() * Rb * loop.Cu;
  const MatrixXd P = SolveContinuousLyapunov(loop.M, W);
  out.J = deviation.dot(P * deviation);
  out.status = RegulationStatus::kOk;
  return out;
}

}  // namespace fdir::supervisor_free
