// LMI / SDP layer over CSDP (Debian libsdp-dev).
//
// Problem (variables y in R^k):
//
//   minimise   c'y
//   subject to F_b(y) = F_b0 + sum_i y_i F_bi  >= 0   (symmetric s_b x s_b, one per matrix block b)
//              g_l(y) = g_l0 + sum_i y_i g_li  >= 0   (entrywise, one per linear (LP) block l)
//
// This is CSDP's dual form  min a'y  s.t.  sum_i y_i A_i - C = Z >= 0  with a = c, A_i = blkdiag(F_bi,
// diag g_li), C = -blkdiag(F_b0, diag g_l0). CSDP is called through its sdp() routine with explicit
// parameters and print level 0: nothing is printed and no param.csdp file is read, so the result does
// not depend on the working directory. Every Solve() owns its CSDP memory. CSDP 6.2 is not
// reentrant (op_o keeps a function-static work pointer), so Solve() serialises the CSDP part with a
// process-wide mutex: concurrent Solve() calls are safe but do not run CSDP in parallel.
//
// Status is always reported (never silently ignored): CSDP return codes map to
//   0 -> kOptimal, 3 -> kReducedAccuracy, 2 -> kInfeasible (the LMI has no solution: CSDP's "dual
//   infeasible"), 1 -> kUnbounded (CSDP's "primal infeasible"), 4..9 -> kNumericalTrouble.
// Each solution also carries the smallest eigenvalue of every block at y (the LMI residuals).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace fdir::supervisor_free {

enum class SdpStatus {
  kOptimal,           ///< CSDP code 0
  kReducedAccuracy,   ///< CSDP code 3: solved to reduced accuracy (check residuals)
  kInfeasible,        ///< CSDP code 2: no y satisfies the LMIs (certificate X found)
  kUnbounded,         ///< CSDP code 1 ("primal infeasible"): a direction d with sum d_i F_i >= 0
                      ///< and c'd < 0 exists; unbounded if the LMIs are feasible, but for weakly
                      ///< infeasible LMIs CSDP may report this instead of kInfeasible
  kNumericalTrouble,  ///< CSDP codes 4..9: max iterations, stuck, singular, NaN
};

/// "optimal", "reduced accuracy", "infeasible", "unbounded", "numerical trouble".
const char* ToString(SdpStatus status);

struct SdpOptions {
  double axtol = 1e-8;    ///< primal feasibility tolerance (CSDP axtol)
  double atytol = 1e-8;   ///< dual feasibility tolerance (CSDP atytol)
  double objtol = 1e-8;   ///< relative duality gap tolerance (CSDP objtol)
  int max_iterations = 100;
};

struct SdpSolution {
  SdpStatus status = SdpStatus::kNumericalTrouble;
  int csdp_code = -1;                 ///< raw sdp() return code
  std::string message;                ///< human-readable status incl. the CSDP code
  Eigen::VectorXd y;                  ///< k, the LMI variables (meaningful for optimal/reduced)
  double objective = 0.0;             ///< c'y (CSDP dual objective)
  double primal_objective = 0.0;      ///< CSDP primal objective (duality gap = objective - this)
  std::vector<double> block_min_eig;  ///< per matrix block: min eig F_b(y); then per LP block min g
  double solve_ms = 0.0;
  bool ok() const { return status == SdpStatus::kOptimal || status == SdpStatus::kReducedAccuracy; }
};

/// An LMI problem under construction. Blocks are added, then coefficients set; unset coefficients
/// are zero. Matrices passed in must be symmetric (they are symmetrised; an asymmetry above 1e-9
/// relative throws DesignError).
class SdpProblem {
 public:
  explicit SdpProblem(int num_variables);

  int num_variables() const { return k_; }

  /// New matrix block of size s >= 1; returns its index b.
  int AddMatrixBlock(int size);
  /// New linear (LP) block of size s >= 1: s scalar constraints g >= 0; returns its index l.
  int AddLinearBlock(int size);

  /// F_b0 (s_b x s_b). For a linear block: diag vector g_l0 given as an s_l x 1 matrix.
  void SetConstant(int block, const Eigen::MatrixXd& F0);
  /// F_bi (s_b x s_b) of variable i (0-based). Linear block: s_l x 1.
  void SetCoefficient(int block, int variable, const Eigen::MatrixXd& Fi);
  /// c (k).
  void SetObjective(const Eigen::VectorXd& c);

  /// F_b(y) (or g_l(y) as s_l x 1).
  Eigen::MatrixXd Evaluate(int block, const Eigen::VectorXd& y) const;

  /// Solves with CSDP. @throws DesignError on an ill-posed problem (a variable that appears in no
  /// block, no variables, no blocks) -- CSDP would exit() the process on those.
  SdpSolution Solve(const SdpOptions& options = {}) const;

  int num_blocks() const { return static_cast<int>(blocks_.size()); }
  int block_size(int block) const;
  bool is_linear(int block) const;

 private:
  struct Block {
    int size = 0;
    bool linear = false;
    Eigen::MatrixXd constant;
    std::vector<Eigen::MatrixXd> coeff;  // one per variable (empty = zero)
  };
  const Block& At(int block) const;
  Block& At(int block);

  int k_ = 0;
  std::vector<Block> blocks_;
  Eigen::VectorXd c_;
};

/// Helpers for LMIs in a symmetric matrix variable P (n x n): P = sum_k p_k E_k, k over the
/// n(n+1)/2 upper-triangular entries (E_k = e_i e_j' + e_j e_i' off the diagonal).
struct SymmetricBasis {
  explicit SymmetricBasis(int n);
  int n = 0;
  int size() const { return static_cast<int>(index.size()); }
  std::vector<std::pair<int, int>> index;  ///< (i, j), i <= j, per variable
  Eigen::MatrixXd E(int k) const;          ///< n x n basis matrix of variable k
  Eigen::MatrixXd Assemble(const Eigen::VectorXd& p) const;  ///< P from its entries (offset 0)
  Eigen::VectorXd TraceObjective() const;  ///< c with c'p = -trace(P) (maximise the trace)
};

/// Adds the matrix block f(P) >= 0 for an f affine in the symmetric P (variables first_variable ..
/// first_variable + basis.size() - 1): F_0 = f(0), F_k = f(E_k) - f(0). f must return a symmetric
/// s x s matrix for every P. Returns the block index.
int AddAffineMatrixBlock(SdpProblem& problem, const SymmetricBasis& basis, int first_variable,
                         const std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>& f);

}  // namespace fdir::supervisor_free
