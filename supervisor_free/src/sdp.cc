#include "supervisor_free/sdp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <string>

#include "linalg.h"
#include "supervisor_free/design_error.h"

extern "C" {
#include <csdp/declarations.h>
}

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

// CSDP frees what it allocates with free(); we allocate its inputs with malloc for free_prob.
template <typename T>
T* CAlloc(size_t count) {
  void* p = std::calloc(count, sizeof(T));
  if (!p) throw std::bad_alloc();
  return static_cast<T*>(p);
}

// Frees a CSDP linked list of sparse blocks (allocated with malloc, as CSDP expects).
void FreeSparseBlocks(sparseblock* p) {
  while (p) {
    sparseblock* next = p->next;
    std::free(p->entries);
    std::free(p->iindices);
    std::free(p->jindices);
    std::free(p);
    p = next;
  }
}

// Owns every CSDP structure of one solve; the destructor releases them whatever happens.
class CsdpWorkspace {
 public:
  CsdpWorkspace() = default;
  CsdpWorkspace(const CsdpWorkspace&) = delete;
  CsdpWorkspace& operator=(const CsdpWorkspace&) = delete;
  ~CsdpWorkspace() { Release(); }

  int n = 0;  // total matrix size
  int k = 0;  // number of variables / constraints
  blockmatrix C{};
  double* a = nullptr;
  constraintmatrix* constraints = nullptr;
  blockmatrix X{}, Z{};
  double* y = nullptr;
  bool have_solution = false;  // initsoln ran: X, y, Z are allocated

 private:
  void Release() {
    if (have_solution) {
      // free_prob frees C, a, constraints (with their blocks), X, y and Z.
      free_prob(n, k, C, a, constraints, X, y, Z);
      return;
    }
    if (constraints) {
      for (int i = 1; i <= k; ++i) {
        FreeSparseBlocks(constraints[i].blocks);
      }
      std::free(constraints);
    }
    if (C.blocks) {
      for (int b = 1; b <= C.nblocks; ++b) std::free(C.blocks[b].data.mat);
      std::free(C.blocks);
    }
    std::free(a);
  }
};

// Working storage that sdp() expects from its caller (the part easy_sdp would allocate).
struct SdpWork {
  explicit SdpWork(const blockmatrix& C, int n, int k) {
    alloc_mat(C, &work1);
    alloc_mat(C, &work2);
    alloc_mat(C, &work3);
    alloc_mat(C, &Zi);
    alloc_mat(C, &dZ);
    alloc_mat(C, &dX);
    alloc_mat_packed(C, &bestx);
    alloc_mat_packed(C, &bestz);
    alloc_mat_packed(C, &cholxinv);
    alloc_mat_packed(C, &cholzinv);
    const size_t nk = static_cast<size_t>(std::max(n, k)) + 1;
    for (auto*& w : workvec) w = CAlloc<double>(nk);
    diagO = CAlloc<double>(nk);
    besty = CAlloc<double>(k + 1);
    rhs = CAlloc<double>(k + 1);
    dy = CAlloc<double>(k + 1);
    dy1 = CAlloc<double>(k + 1);
    Fp = CAlloc<double>(k + 1);
    ldam = (k % 2 == 0) ? k + 1 : k;  // odd leading dimension, as CSDP does for cache reasons
    O = CAlloc<double>(static_cast<size_t>(ldam) * ldam);
    byblocks = CAlloc<sparseblock*>(C.nblocks + 1);
  }
  ~SdpWork() {
    for (blockmatrix* m : {&work1, &work2, &work3, &Zi, &dZ, &dX}) free_mat(*m);
    for (blockmatrix* m : {&bestx, &bestz, &cholxinv, &cholzinv}) free_mat_packed(*m);
    for (auto* w : workvec) std::free(w);
    for (double* v : {diagO, besty, rhs, dy, dy1, Fp, O}) std::free(v);
    std::free(byblocks);
    FreeSparseBlocks(fill.blocks);
  }
  SdpWork(const SdpWork&) = delete;
  SdpWork& operator=(const SdpWork&) = delete;

  blockmatrix work1{}, work2{}, work3{}, Zi{}, dZ{}, dX{};
  blockmatrix bestx{}, bestz{}, cholxinv{}, cholzinv{};
  double* workvec[8] = {};
  double* diagO = nullptr;
  double* besty = nullptr;
  double* rhs = nullptr;
  double* dy = nullptr;
  double* dy1 = nullptr;
  double* Fp = nullptr;
  double* O = nullptr;
  int ldam = 0;
  sparseblock** byblocks = nullptr;
  constraintmatrix fill{};
};

// CSDP 6.2's op_o() keeps its work-matrix table in a function-static pointer that it mallocs and
// frees on every call, so two concurrent sdp() calls corrupt each other's memory. All calls into
// CSDP are serialised here; this mutex is the only static object of the library.
std::mutex& CsdpMutex() {
  static std::mutex m;
  return m;
}

SdpStatus StatusOf(int code) {
  switch (code) {
    case 0: return SdpStatus::kOptimal;
    case 1: return SdpStatus::kUnbounded;
    case 2: return SdpStatus::kInfeasible;
    case 3: return SdpStatus::kReducedAccuracy;
    default: return SdpStatus::kNumericalTrouble;
  }
}

const char* CsdpCodeText(int code) {
  switch (code) {
    case 0: return "solved";
    case 1: return "CSDP primal infeasible: the LMI objective is unbounded below";
    case 2: return "CSDP dual infeasible: the LMIs have no feasible point";
    case 3: return "solved with reduced accuracy";
    case 4: return "maximum iterations reached";
    case 5: return "stuck at the edge of primal feasibility";
    case 6: return "stuck at the edge of dual feasibility";
    case 7: return "lack of progress";
    case 8: return "X, Z or O was singular";
    case 9: return "NaN or Inf detected";
    default: return "unknown CSDP return code";
  }
}

}  // namespace

const char* ToString(SdpStatus status) {
  switch (status) {
    case SdpStatus::kOptimal: return "optimal";
    case SdpStatus::kReducedAccuracy: return "reduced accuracy";
    case SdpStatus::kInfeasible: return "infeasible";
    case SdpStatus::kUnbounded: return "unbounded";
    case SdpStatus::kNumericalTrouble: return "numerical trouble";
  }
  return "unknown";
}

SdpProblem::SdpProblem(int num_variables) : k_(num_variables), c_(Eigen::VectorXd::Zero(num_variables)) {
  if (num_variables < 1) throw DesignError("SdpProblem: at least one variable is required");
}

int SdpProblem::AddMatrixBlock(int size) {
  if (size < 1) throw DesignError("SdpProblem::AddMatrixBlock: block size must be >= 1");
  Block b;
  b.size = size;
  b.constant = MatrixXd::Zero(size, size);
  b.coeff.resize(static_cast<size_t>(k_));
  blocks_.push_back(std::move(b));
  return static_cast<int>(blocks_.size()) - 1;
}

int SdpProblem::AddLinearBlock(int size) {
  if (size < 1) throw DesignError("SdpProblem::AddLinearBlock: block size must be >= 1");
  Block b;
  b.size = size;
  b.linear = true;
  b.constant = MatrixXd::Zero(size, 1);
  b.coeff.resize(static_cast<size_t>(k_));
  blocks_.push_back(std::move(b));
  return static_cast<int>(blocks_.size()) - 1;
}

const SdpProblem::Block& SdpProblem::At(int block) const {
  if (block < 0 || block >= num_blocks())
    throw DesignError("SdpProblem: block index " + std::to_string(block) + " out of range");
  return blocks_[static_cast<size_t>(block)];
}
SdpProblem::Block& SdpProblem::At(int block) {
  return const_cast<Block&>(static_cast<const SdpProblem*>(this)->At(block));
}
int SdpProblem::block_size(int block) const { return At(block).size; }
bool SdpProblem::is_linear(int block) const { return At(block).linear; }

namespace {
MatrixXd CheckedBlockData(bool linear, int size, const MatrixXd& F, const char* what) {
  if (linear) {
    internal::RequireSize(F, size, 1, "SdpProblem", what);
    internal::RequireFinite(F, "SdpProblem", what);
    return F;
  }
  internal::RequireSize(F, size, size, "SdpProblem", what);
  internal::RequireFinite(F, "SdpProblem", what);
  if ((F - F.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, F.cwiseAbs().maxCoeff()))
    throw DesignError(std::string("SdpProblem: ") + what + " is not symmetric");
  return internal::Symmetrize(F);
}
}  // namespace

void SdpProblem::SetConstant(int block, const MatrixXd& F0) {
  Block& b = At(block);
  b.constant = CheckedBlockData(b.linear, b.size, F0, "constant term");
}

void SdpProblem::SetCoefficient(int block, int variable, const MatrixXd& Fi) {
  Block& b = At(block);
  if (variable < 0 || variable >= k_)
    throw DesignError("SdpProblem: variable index " + std::to_string(variable) + " out of range");
  b.coeff[static_cast<size_t>(variable)] = CheckedBlockData(b.linear, b.size, Fi, "coefficient");
}

void SdpProblem::SetObjective(const Eigen::VectorXd& c) {
  if (c.size() != k_) throw DesignError("SdpProblem::SetObjective: c has the wrong length");
  if (!c.allFinite()) throw DesignError("SdpProblem::SetObjective: c is not finite");
  c_ = c;
}

MatrixXd SdpProblem::Evaluate(int block, const Eigen::VectorXd& y) const {
  const Block& b = At(block);
  if (y.size() != k_) throw DesignError("SdpProblem::Evaluate: y has the wrong length");
  MatrixXd F = b.constant;
  for (int i = 0; i < k_; ++i)
    if (b.coeff[static_cast<size_t>(i)].size()) F += y(i) * b.coeff[static_cast<size_t>(i)];
  return F;
}

SdpSolution SdpProblem::Solve(const SdpOptions& options) const {
  const auto t0 = std::chrono::steady_clock::now();
  // Held for the whole solve, CSDP's allocations and frees included: CSDP is not
  // reentrant, and its workspaces are released when this scope ends.
  std::lock_guard<std::mutex> csdp_lock(CsdpMutex());
  if (blocks_.empty()) throw DesignError("SdpProblem::Solve: the problem has no blocks");
  // CSDP exit()s on a constraint matrix without entries; reject it here with a message.
  constexpr double kDrop = 0.0;  // exact zeros are not passed to CSDP
  for (int i = 0; i < k_; ++i) {
    bool any = false;
    for (const Block& b : blocks_)
      any |= b.coeff[static_cast<size_t>(i)].size() && b.coeff[static_cast<size_t>(i)].cwiseAbs().maxCoeff() > kDrop;
    if (!any)
      throw DesignError("SdpProblem::Solve: variable " + std::to_string(i) +
                        " appears in no block (the problem is ill-posed)");
  }

  CsdpWorkspace ws;
  ws.k = k_;
  const int nb = num_blocks();
  ws.C.nblocks = nb;
  ws.C.blocks = CAlloc<blockrec>(static_cast<size_t>(nb) + 1);
  for (int b = 1; b <= nb; ++b) {
    const Block& blk = blocks_[static_cast<size_t>(b - 1)];
    blockrec& r = ws.C.blocks[b];
    r.blocksize = blk.size;
    ws.n += blk.size;
    if (blk.linear) {
      r.blockcategory = DIAG;
      r.data.vec = CAlloc<double>(static_cast<size_t>(blk.size) + 1);
      for (int i = 1; i <= blk.size; ++i) r.data.vec[i] = -blk.constant(i - 1, 0);  // C = -F0
    } else {
      r.blockcategory = MATRIX;
      r.data.mat = CAlloc<double>(static_cast<size_t>(blk.size) * blk.size);
      for (int i = 1; i <= blk.size; ++i)
        for (int j = 1; j <= blk.size; ++j)
          r.data.mat[ijtok(i, j, blk.size)] = -blk.constant(std::min(i, j) - 1, std::max(i, j) - 1);
    }
  }
  ws.a = CAlloc<double>(static_cast<size_t>(k_) + 1);
  for (int i = 1; i <= k_; ++i) ws.a[i] = c_(i - 1);

  // Constraint i: its blocks in ascending block order, upper-triangular entries only (i <= j),
  // sorted column-major; cross-linked by block for sdp() (what easy_sdp would do).
  ws.constraints = CAlloc<constraintmatrix>(static_cast<size_t>(k_) + 1);
  SdpWork work(ws.C, ws.n, k_);
  std::vector<sparseblock*> last_of_block(static_cast<size_t>(nb) + 1, nullptr);
  for (int i = 1; i <= k_; ++i) {
    sparseblock* tail = nullptr;
    for (int b = 1; b <= nb; ++b) {
      const Block& blk = blocks_[static_cast<size_t>(b - 1)];
      const MatrixXd& F = blk.coeff[static_cast<size_t>(i - 1)];
      if (!F.size()) continue;
      std::vector<std::pair<int, int>> nz;
      for (int c = 1; c <= blk.size; ++c) {
        if (blk.linear) {
          if (F(c - 1, 0) != kDrop) nz.push_back({c, c});
          continue;
        }
        for (int r = 1; r <= c; ++r)
          if (F(r - 1, c - 1) != kDrop) nz.push_back({r, c});
      }
      if (nz.empty()) continue;
      sparseblock* p = CAlloc<sparseblock>(1);
      p->numentries = static_cast<int>(nz.size());
      p->entries = CAlloc<double>(nz.size() + 1);
      p->iindices = CAlloc<int>(nz.size() + 1);
      p->jindices = CAlloc<int>(nz.size() + 1);
      for (size_t e = 0; e < nz.size(); ++e) {
        p->iindices[e + 1] = nz[e].first;
        p->jindices[e + 1] = nz[e].second;
        p->entries[e + 1] = blk.linear ? F(nz[e].first - 1, 0) : F(nz[e].first - 1, nz[e].second - 1);
      }
      p->blocknum = b;
      p->blocksize = blk.size;
      p->constraintnum = i;
      // CSDP's own rule (easy_sdp): a block is handled dense once it has more than 15 entries and
      // more than a quarter of its *size* (not of its size^2): op_o's sparse-sparse path costs
      // nnz_i nnz_j per constraint pair, the dense path O(s^3) per constraint; DIAG always sparse.
      const double nnz = static_cast<double>(nz.size());
      p->issparse = (blk.linear || !(nnz > 0.25 * blk.size && nnz > 15)) ? 1 : 0;
      if (tail)
        tail->next = p;
      else
        ws.constraints[i].blocks = p;
      tail = p;
      if (last_of_block[static_cast<size_t>(b)])
        last_of_block[static_cast<size_t>(b)]->nextbyblock = p;
      else
        work.byblocks[b] = p;
      last_of_block[static_cast<size_t>(b)] = p;
    }
  }

  makefill(k_, ws.C, ws.constraints, &work.fill, work.work1, 0);
  sort_entries(k_, ws.C, ws.constraints);
  initsoln(ws.n, k_, ws.C, ws.a, ws.constraints, &ws.X, &ws.y, &ws.Z);
  ws.have_solution = true;

  paramstruc params{};
  params.axtol = options.axtol;
  params.atytol = options.atytol;
  params.objtol = options.objtol;
  params.pinftol = 1.0e8;
  params.dinftol = 1.0e8;
  params.maxiter = options.max_iterations;
  params.minstepfrac = 0.90;
  params.maxstepfrac = 0.97;
  params.minstepp = 1.0e-8;
  params.minstepd = 1.0e-8;
  params.usexzgap = 1;
  params.tweakgap = 0;
  params.affine = 0;
  params.perturbobj = 1;
  params.fastmode = 0;

  double pobj = 0.0, dobj = 0.0;
  const int code = sdp(ws.n, k_, ws.C, ws.a, 0.0, ws.constraints, work.byblocks, work.fill, ws.X,
                       ws.y, ws.Z, work.cholxinv, work.cholzinv, &pobj, &dobj, work.work1,
                       work.work2, work.work3, work.workvec[0], work.workvec[1], work.workvec[2],
                       work.workvec[3], work.workvec[4], work.workvec[5], work.workvec[6],
                       work.workvec[7], work.diagO, work.bestx, work.besty, work.bestz, work.Zi,
                       work.O, work.rhs, work.dZ, work.dX, work.dy, work.dy1, work.Fp,
                       /*printlevel=*/0, params);

  SdpSolution sol;
  sol.csdp_code = code;
  sol.status = StatusOf(code);
  sol.message = std::string(ToString(sol.status)) + " (CSDP code " + std::to_string(code) + ": " +
                CsdpCodeText(code) + ")";
  sol.y.resize(k_);
  for (int i = 1; i <= k_; ++i) sol.y(i - 1) = ws.y[i];
  sol.objective = c_.dot(sol.y);
  sol.primal_objective = pobj;
  for (int b = 0; b < nb; ++b) {
    const MatrixXd F = Evaluate(b, sol.y);
    sol.block_min_eig.push_back(blocks_[static_cast<size_t>(b)].linear ? F.minCoeff()
                                                                       : internal::MinEigSym(F));
  }
  (void)dobj;
  sol.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return sol;
}

SymmetricBasis::SymmetricBasis(int n_) : n(n_) {
  if (n_ < 1) throw DesignError("SymmetricBasis: n must be >= 1");
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) index.push_back({i, j});
}

MatrixXd SymmetricBasis::E(int k) const {
  MatrixXd e = MatrixXd::Zero(n, n);
  const auto [i, j] = index.at(static_cast<size_t>(k));
  e(i, j) = 1.0;
  e(j, i) = 1.0;
  return e;
}

MatrixXd SymmetricBasis::Assemble(const Eigen::VectorXd& p) const {
  if (p.size() < size()) throw DesignError("SymmetricBasis::Assemble: too few entries");
  MatrixXd P(n, n);
  for (int k = 0; k < size(); ++k) {
    const auto [i, j] = index[static_cast<size_t>(k)];
    P(i, j) = P(j, i) = p(k);
  }
  return P;
}

Eigen::VectorXd SymmetricBasis::TraceObjective() const {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(size());
  for (int k = 0; k < size(); ++k)
    if (index[static_cast<size_t>(k)].first == index[static_cast<size_t>(k)].second) c(k) = -1.0;
  return c;
}

int AddAffineMatrixBlock(SdpProblem& problem, const SymmetricBasis& basis, int first_variable,
                         const std::function<MatrixXd(const MatrixXd&)>& f) {
  const MatrixXd F0 = f(MatrixXd::Zero(basis.n, basis.n));
  if (F0.rows() != F0.cols() || F0.rows() == 0)
    throw DesignError("AddAffineMatrixBlock: f must return a non-empty square matrix");
  const int b = problem.AddMatrixBlock(static_cast<int>(F0.rows()));
  problem.SetConstant(b, F0);
  for (int k = 0; k < basis.size(); ++k) {
    MatrixXd Fk = f(basis.E(k)) - F0;
    // Round-off of f's arithmetic below this is noise, not structure.
    const double scale = std::max(1.0, Fk.cwiseAbs().maxCoeff());
    Fk = (Fk.array().abs() < 1e-15 * scale).select(0.0, Fk);
    problem.SetCoefficient(b, first_variable + k, Fk);
  }
  return b;
}

}  // namespace fdir::supervisor_free
