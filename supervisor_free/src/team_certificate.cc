#include "supervisor_free/team_certificate.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <set>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Abort codes carried by kAbort (data = [origin, code]) and the decision (data = [commit, code, margin, ok, N]).
enum Code : int { kOk = 0, kLate = 1, kSilent = 2, kNotConverged = 3, kNotCertified = 4, kRefused = 5, kBadProposal = 6, kAnswered = 7,
                 kRetuneRefused = 8 };

std::string CodeText(int code) {
  switch (code) {
    case kLate: return "the proposal arrived for a step already past";
    case kSilent: return "a vehicle lost (no message within the timeout)";
    case kNotConverged: return "the certificate round did not converge";
    case kNotCertified: return "the team margin is not below -min_decay";
    case kRefused: return "a vehicle refused the commit (its commit step had passed)";
    case kBadProposal: return "the proposal's loops do not match the vehicle's dimensions";
    case kAnswered: return "query or trial answered (nothing committed)";
    case kRetuneRefused: return "a re-tuned vehicle refused its gain (beyond its bound or its own block not stable)";
    default: return "unknown";
  }
}

// splitmix64: a fixed start vector per vehicle, identical on every machine.
double SeedEntry(int id, Eigen::Index k) {
  std::uint64_t x = static_cast<std::uint64_t>(id) * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(k) + 1;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

// Exact global sums. Every partial travels up the tree as fixed-point numbers (units of 2^-kFixedShift in
// 128-bit integers, each sent as four 32-bit limbs, every limb exact in a double); integer addition is
// associative, so the total does not depend on the tree's shape or on the order in which the children's
// partials arrive. Over DDS the tree is whichever links the proposal reached first, so this is what makes
// the certificate (and every gain chosen from it) the same in every run and on either vendor.
// Range: |entry| < 2^(126 - kFixedShift) / kMaxSummands per vehicle (2^40 ~ 1.1e12 with 64 vehicles);
// resolution 2^-80 ~ 8e-25 (the Gram-Schmidt sums are O(1) for unit q_k). An entry out of range or
// not finite marks the partial invalid, and the total becomes NaN (a round that does not converge).
constexpr int kFixedShift = 80;
constexpr double kFixedMax = 1099511627776.0;  // 2^40

std::vector<double> ToFixedLimbs(const VectorXd& v) {
  std::vector<double> d;
  d.reserve(static_cast<size_t>(1 + 4 * v.size()));
  bool valid = true;
  for (Eigen::Index k = 0; k < v.size(); ++k) valid = valid && std::isfinite(v(k)) && std::abs(v(k)) < kFixedMax;
  d.push_back(valid ? 1.0 : 0.0);
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    const __int128 x = valid ? static_cast<__int128>(std::nearbyint(std::ldexp(v(k), kFixedShift))) : 0;
    const auto u = static_cast<unsigned __int128>(x);
    for (int limb = 0; limb < 4; ++limb) d.push_back(static_cast<double>(static_cast<std::uint32_t>(u >> (32 * limb))));
  }
  return d;
}

// Decodes limbs into `acc` (adding); false on a malformed partial (size or limb values).
bool AddFixedLimbs(const std::vector<double>& d, std::vector<__int128>& acc, bool& valid) {
  if (d.empty() || (d.size() - 1) % 4 != 0 || (d.size() - 1) / 4 != acc.size()) return false;
  valid = valid && d[0] == 1.0;
  for (size_t k = 0; k < acc.size(); ++k) {
    unsigned __int128 u = 0;
    for (int limb = 0; limb < 4; ++limb) {
      const double l = d[1 + 4 * k + static_cast<size_t>(limb)];
      if (!(l >= 0 && l <= 4294967295.0 && l == std::floor(l))) return false;
      u |= static_cast<unsigned __int128>(static_cast<std::uint32_t>(l)) << (32 * limb);
    }
    acc[k] += static_cast<__int128>(u);
  }
  return true;
}

VectorXd FromFixed(const std::vector<__int128>& acc, bool valid) {
  VectorXd v(static_cast<Eigen::Index>(acc.size()));
  for (size_t k = 0; k < acc.size(); ++k)
    v(static_cast<Eigen::Index>(k)) =
        valid ? std::ldexp(static_cast<double>(acc[k]), -kFixedShift) : std::numeric_limits<double>::quiet_NaN();
  return v;
}

std::vector<double> EncodeLoops(const std::map<int, AgentLoop>& loops) {
  std::vector<double> d{static_cast<double>(loops.size())};
  for (const auto& [id, l] : loops) {
    d.push_back(id);
    d.push_back(static_cast<double>(l.K.rows()));
    d.insert(d.end(), l.B_eff.data(), l.B_eff.data() + l.B_eff.size());
    d.insert(d.end(), l.K.data(), l.K.data() + l.K.size());
  }
  return d;
}

std::vector<double> EncodeProposal(const TeamProposal& p) {
  std::vector<double> d = EncodeLoops(p.loops);
  d.push_back(static_cast<double>(p.residual.size()));
  d.insert(d.end(), p.residual.data(), p.residual.data() + p.residual.size());
  d.push_back(static_cast<double>(p.retune.size()));
  for (const auto& [id, c] : p.retune) {
    d.push_back(id);
    d.push_back(c);
  }
  d.push_back(p.transient_horizon);
  d.push_back(p.transient_dt);
  d.push_back(static_cast<double>(p.steady_session));
  d.push_back(static_cast<double>(p.barrier_step));
  d.push_back(p.trial ? 1.0 : 0.0);
  return d;
}

// The transient query's fields of an encoded proposal (before the barrier step; DecodeResidual checked the
// size): horizon T, grid dt, steady session. T = 0: no transient query.
struct TransientFields {
  double horizon = 0.0, dt = 0.0;
  long steady_session = -1;
};
TransientFields DecodeTransient(const std::vector<double>& d) {
  TransientFields f;
  f.horizon = d.at(d.size() - 5);
  f.dt = d.at(d.size() - 4);
  const double s = d.at(d.size() - 3);
  if (!(f.horizon >= 0) || !std::isfinite(f.horizon) || (f.horizon > 0 && !(f.dt > 0 && f.dt <= f.horizon)) ||
      f.horizon / std::max(f.dt, 1e-300) > 1e7)
    throw DesignError("TeamCertNode: proposal transient horizon " + std::to_string(f.horizon) + " s with grid " +
                      std::to_string(f.dt) + " s (need T >= 0 and, for T > 0, 0 < dt <= T, at most 1e7 points)");
  if (!(s >= -1) || s > 9.2e18 || s != std::floor(s)) throw DesignError("TeamCertNode: proposal steady session " + std::to_string(s));
  f.steady_session = static_cast<long>(s);
  return f;
}

// Solves H'P + PH = -I (H Hurwitz, d x d) by Bartels-Stewart on the complex Schur form H = U T U*:
// T* X + X T = -I, P = U X U*. Returns the real symmetric part (empty on a non-finite result).
MatrixXd LyapunovOfHurwitz(const MatrixXd& H) {
  const Eigen::Index d = H.rows();
  Eigen::ComplexSchur<MatrixXd> schur(H);
  const Eigen::MatrixXcd& T = schur.matrixT();
  const Eigen::MatrixXcd& U = schur.matrixU();
  Eigen::MatrixXcd X = Eigen::MatrixXcd::Zero(d, d);
  for (Eigen::Index j = 0; j < d; ++j)
    for (Eigen::Index i = 0; i < d; ++i) {
      std::complex<double> r = i == j ? -1.0 : 0.0;
      for (Eigen::Index k = 0; k < i; ++k) r -= std::conj(T(k, i)) * X(k, j);
      for (Eigen::Index k = 0; k < j; ++k) r -= X(i, k) * T(k, j);
      X(i, j) = r / (std::conj(T(i, i)) + T(j, j));
    }
  const MatrixXd P = (U * X * U.adjoint()).real();
  if (!P.allFinite()) return MatrixXd();
  return 0.5 * (P + P.transpose());
}

// A transient ratio sent up the tree: finite (an unbounded tail is this large).
constexpr double kUnbounded = 1e300;
// The vote's max-combined entries of a transient query: [ratio, -vehicle, channel, t, tail].
constexpr Eigen::Index kPeakEntries = 5;

// The barrier step of an encoded proposal (before the trial flag; DecodeResidual checked the size).
long DecodeBarrier(const std::vector<double>& d) {
  const double b = d.at(d.size() - 2);
  if (!(b >= -1) || b > 1e15 || b != std::floor(b)) throw DesignError("TeamCertNode: proposal barrier step " + std::to_string(b));
  return static_cast<long>(b);
}

// Start of the residual field (after the loops).
size_t ResidualField(const std::vector<double>& d, Eigen::Index n) {
  size_t p = 1;
  const size_t count = static_cast<size_t>(d.at(0));
  for (size_t c = 0; c < count; ++c) {
    const size_t m = static_cast<size_t>(d.at(p + 1));
    p += 2 + 2 * static_cast<size_t>(n) * m;
  }
  return p;
}

// The re-tuning factor of vehicle `id` (after the residual); nullopt if not listed; throws on a malformed field.
std::optional<double> DecodeRetune(const std::vector<double>& d, int id, Eigen::Index n) {
  size_t p = ResidualField(d, n);
  p += 1 + static_cast<size_t>(d.at(p));
  const double count = d.at(p);
  if (!(count >= 0) || count > 1e6 || count != std::floor(count))
    throw DesignError("TeamCertNode: proposal retune count " + std::to_string(count));
  std::optional<double> out;
  for (size_t k = 0; k < static_cast<size_t>(count); ++k) {
    const double vid = d.at(p + 1 + 2 * k), c = d.at(p + 2 + 2 * k);
    if (!std::isfinite(c) || !(c > 0)) throw DesignError("TeamCertNode: proposal retune factor " + std::to_string(c));
    if (static_cast<int>(vid) == id) out = c;
  }
  return out;
}

// The residual Pi of a query (empty for a certification), after the loops.
VectorXd DecodeResidual(const std::vector<double>& d, Eigen::Index n) {
  const size_t p = ResidualField(d, n);
  if (p >= d.size()) throw DesignError("TeamCertNode: truncated proposal (no residual field)");
  const double r = d[p];
  if (r != 0 && r != static_cast<double>(n))
    throw DesignError("TeamCertNode: proposal residual has " + std::to_string(r) + " entries, expected 0 or " +
                      std::to_string(n));
  const size_t retune = p + 1 + static_cast<size_t>(r);
  if (retune >= d.size()) throw DesignError("TeamCertNode: truncated proposal (no retune field)");
  const double pairs = d[retune];
  if (!(pairs >= 0) || pairs > 1e6 || retune + 1 + 2 * static_cast<size_t>(pairs) + 5 != d.size())
    throw DesignError("TeamCertNode: proposal has " + std::to_string(d.size()) + " doubles, expected " +
                      std::to_string(retune + 6 + 2 * static_cast<size_t>(std::max(0.0, std::min(pairs, 1e6)))) +
                      " (loops, residual, retune, transient horizon, grid and steady session, barrier step, trial flag)");
  if (d.back() != 0.0 && d.back() != 1.0) throw DesignError("TeamCertNode: proposal trial flag " + std::to_string(d.back()));
  VectorXd res = Eigen::Map<const VectorXd>(d.data() + p + 1, static_cast<Eigen::Index>(r));
  if (!res.allFinite()) throw DesignError("TeamCertNode: non-finite proposal residual");
  return res;
}

// The loop of vehicle `id` in an encoded proposal; nullopt if not listed; throws on a malformed payload.
std::optional<AgentLoop> DecodeLoop(const std::vector<double>& d, int id, Eigen::Index n) {
  size_t p = 0;
  auto take = [&]() {
    if (p >= d.size()) throw DesignError("TeamCertNode: truncated proposal");
    return d[p++];
  };
  const double count = take();
  if (!(count >= 0) || count > 1e6) throw DesignError("TeamCertNode: proposal loop count " + std::to_string(count));
  for (int c = 0; c < static_cast<int>(count); ++c) {
    const double vid = take(), m = take();
    if (!(m >= 1) || m > 1e4 || m != std::floor(m)) throw DesignError("TeamCertNode: proposal m " + std::to_string(m));
    const Eigen::Index mi = static_cast<Eigen::Index>(m);
    if (p + static_cast<size_t>(2 * n * mi) > d.size()) throw DesignError("TeamCertNode: truncated proposal");
    if (static_cast<int>(vid) == id) {
      AgentLoop l;
      l.B_eff = Eigen::Map<const MatrixXd>(d.data() + p, n, mi);
      l.K = Eigen::Map<const MatrixXd>(d.data() + p + n * mi, mi, n);
      if (!l.B_eff.allFinite() || !l.K.allFinite()) throw DesignError("TeamCertNode: non-finite proposed loop");
      return l;
    }
    p += static_cast<size_t>(2 * n * mi);
  }
  return std::nullopt;
}

}  // namespace

const char* ToString(TeamCertState state) {
  switch (state) {
    case TeamCertState::kIdle: return "idle";
    case TeamCertState::kRunning: return "running";
    case TeamCertState::kCommitted: return "committed";
    case TeamCertState::kRejected: return "rejected";
    case TeamCertState::kDropped: return "dropped";
    case TeamCertState::kAnswered: return "answered";
  }
  return "unknown";
}

TeamCertNode::TeamCertNode(TeamCertNodeConfig config) : cfg_(std::move(config)) {
  const std::string where = "TeamCertNode(vehicle " + std::to_string(cfg_.id) + ")";
  internal::RequireSquare(cfg_.A, where, "A");
  internal::RequireFinite(cfg_.A, where, "A");
  n_ = cfg_.A.rows();
  if (n_ == 0) throw DesignError(where + ": A is empty");
  if (cfg_.loop.B_eff.rows() != n_ || cfg_.loop.K.cols() != n_ || cfg_.loop.B_eff.cols() != cfg_.loop.K.rows())
    throw DesignError(where + ": loop has B_eff " + std::to_string(cfg_.loop.B_eff.rows()) + " x " +
                      std::to_string(cfg_.loop.B_eff.cols()) + " and K " + std::to_string(cfg_.loop.K.rows()) +
                      " x " + std::to_string(cfg_.loop.K.cols()) + ", expected n x m and m x n with n = " +
                      std::to_string(n_));
  internal::RequireFinite(cfg_.loop.B_eff, where, "loop.B_eff");
  internal::RequireFinite(cfg_.loop.K, where, "loop.K");
  CheckRows(cfg_, where);
  if (cfg_.u_max.size() && cfg_.u_max.size() != cfg_.loop.K.rows())
    throw DesignError(where + ": u_max has " + std::to_string(cfg_.u_max.size()) + " entries, expected empty or m = " +
                      std::to_string(cfg_.loop.K.rows()));
  for (Eigen::Index k = 0; k < cfg_.u_max.size(); ++k)
    if (!(cfg_.u_max(k) > 0) || !std::isfinite(cfg_.u_max(k)))
      throw DesignError(where + ": u_max[" + std::to_string(k) + "] is " + std::to_string(cfg_.u_max(k)) +
                        ", expected a finite limit > 0");
  if (!(cfg_.retune_bound >= 0)) throw DesignError(where + ": retune_bound is " + std::to_string(cfg_.retune_bound));
  if (cfg_.Q.size() && (cfg_.Q.rows() != n_ || cfg_.Q.cols() != n_))
    throw DesignError(where + ": Q is " + std::to_string(cfg_.Q.rows()) + " x " + std::to_string(cfg_.Q.cols()) +
                      ", expected empty or n x n");
  if (cfg_.R.size() && (cfg_.R.rows() != cfg_.loop.K.rows() || cfg_.R.cols() != cfg_.loop.K.rows()))
    throw DesignError(where + ": R is " + std::to_string(cfg_.R.rows()) + " x " + std::to_string(cfg_.R.cols()) +
                      ", expected empty or m x m");
  const TeamCertOptions& o = cfg_.options;
  if (!(o.krylov_tol > 0 && o.krylov_tol < 1)) throw DesignError(where + ": krylov_tol " + std::to_string(o.krylov_tol));
  if (o.max_steps < 0) throw DesignError(where + ": max_steps " + std::to_string(o.max_steps));
  if (o.timeout_rounds < 1) throw DesignError(where + ": timeout_rounds " + std::to_string(o.timeout_rounds));
  committed_ = cfg_.loop;
}

void TeamCertNode::CheckRows(const TeamCertNodeConfig& c, const std::string& where) {
  if (!std::isfinite(c.l_self)) throw DesignError(where + ": l_self is " + std::to_string(c.l_self));
  for (size_t k = 0; k < c.links.size(); ++k) {
    if (c.links[k] == c.id) throw DesignError(where + ": links lists the vehicle itself");
    if (k > 0 && c.links[k] <= c.links[k - 1])
      throw DesignError(where + ": links not ascending or duplicated at " + std::to_string(c.links[k]));
  }
  for (const auto& [j, l] : c.in_weights) {
    if (!std::binary_search(c.links.begin(), c.links.end(), j))
      throw DesignError(where + ": in-neighbour " + std::to_string(j) + " is not in links");
    if (!std::isfinite(l)) throw DesignError(where + ": in_weights of " + std::to_string(j) + " is " + std::to_string(l));
  }
}

void TeamCertNode::SetRows(const TeamCertNodeConfig& rows) {
  const std::string where = "TeamCertNode(vehicle " + std::to_string(cfg_.id) + ")::SetRows";
  if (Running()) throw DesignError(where + ": during session " + std::to_string(outcome_.session));
  if (rows.id != cfg_.id) throw DesignError(where + ": rows of vehicle " + std::to_string(rows.id));
  CheckRows(rows, where);
  cfg_.l_self = rows.l_self;
  cfg_.in_weights = rows.in_weights;
  cfg_.links = rows.links;
  cfg_.leader_follower = rows.leader_follower;
}

const AgentLoop& TeamCertNode::LoopAt(long step) const {
  return (commit_from_ >= 0 && step >= commit_from_) ? committed_ : cfg_.loop;
}

void TeamCertNode::Send(std::vector<TeamCertMessage>& out, int to, TeamCertKind kind, TeamCertPhase phase, int step,
                        std::vector<double> data) {
  TeamCertMessage m;
  m.session = outcome_.session;
  m.from = cfg_.id;
  m.to = to;
  m.kind = kind;
  m.phase = phase;
  m.step = step;
  m.commit_step = outcome_.commit_step;
  m.proposer = outcome_.proposer;
  m.data = std::move(data);
  out.push_back(std::move(m));
  ++outcome_.messages_sent;
}

void TeamCertNode::Drop(const std::string& reason, std::vector<TeamCertMessage>& out, bool preempted) {
  outcome_.state = TeamCertState::kDropped;
  outcome_.reason = reason;
  outcome_.preempted = preempted;
  for (int l : cfg_.links)
    Send(out, l, TeamCertKind::kAbort, TeamCertPhase::kNone, 0, {static_cast<double>(cfg_.id), preempted ? 1.0 : 0.0});
}

std::vector<TeamCertMessage> TeamCertNode::Abandon(const std::string& reason, bool preempted) {
  std::vector<TeamCertMessage> out;
  if (Running()) Drop(reason, out, preempted);
  return out;
}

std::vector<TeamCertMessage> TeamCertNode::SetStepStatus(long step, bool proposing, long now_step) {
  ready_step_ = step;
  proposing_step_ = proposing ? step : -1;
  std::vector<TeamCertMessage> out;
  if (Running()) Advance(now_step, out);  // a vote that waited for this declaration (or the pre-emption)
  return out;
}

void TeamCertNode::SetCurrentError(long step, const VectorXd& e) {
  if (e.size() != n_ || !e.allFinite())
    throw DesignError("TeamCertNode(vehicle " + std::to_string(cfg_.id) + "): SetCurrentError with " +
                      std::to_string(e.size()) + " entries (n = " + std::to_string(n_) + "), or non-finite");
  error_step_ = step;
  error_ = e;
}

void TeamCertNode::SetLoop(const AgentLoop& loop) {
  if (Running()) throw DesignError("TeamCertNode(vehicle " + std::to_string(cfg_.id) + "): SetLoop during session " +
                                   std::to_string(outcome_.session));
  if (loop.B_eff.rows() != n_ || loop.K.cols() != n_ || loop.B_eff.cols() != loop.K.rows() || !loop.B_eff.allFinite() ||
      !loop.K.allFinite())
    throw DesignError("TeamCertNode(vehicle " + std::to_string(cfg_.id) + "): SetLoop with B_eff " +
                      std::to_string(loop.B_eff.rows()) + " x " + std::to_string(loop.B_eff.cols()) + " and K " +
                      std::to_string(loop.K.rows()) + " x " + std::to_string(loop.K.cols()) + " (n = " +
                      std::to_string(n_) + "), or non-finite");
  cfg_.loop = loop;
  committed_ = loop;
  commit_from_ = -1;
}

std::vector<TeamCertMessage> TeamCertNode::Propose(const TeamProposal& proposal, long now_step) {
  std::vector<TeamCertMessage> out;
  if (Running()) {
    outcome_.reason = "proposal " + std::to_string(proposal.id) + " ignored: session " +
                      std::to_string(outcome_.session) + " is running";
    return out;
  }
  TeamCertMessage root;
  root.session = proposal.id;
  root.from = cfg_.id;
  root.to = cfg_.id;
  root.commit_step = proposal.commit_step;
  root.proposer = cfg_.id;
  root.data = EncodeProposal(proposal);
  JoinSession(root, now_step, {}, out);
  if (Running() && transient_ && proposal.offset_u.size()) {
    if (proposal.offset_u.size() != candidate_.K.rows() || !proposal.offset_u.allFinite()) {
      Drop(std::string(CodeText(kBadProposal)) + ": offset_u has " + std::to_string(proposal.offset_u.size()) +
               " entries, expected m = " + std::to_string(candidate_.K.rows()),
           out);
      return out;
    }
    offset_u_ = proposal.offset_u;
  }
  if (Running()) Advance(now_step, out);
  return out;
}

void TeamCertNode::JoinSession(const TeamCertMessage& tree, long now_step, const std::vector<int>& skip,
                               std::vector<TeamCertMessage>& out) {
  outcome_ = TeamCertOutcome{};
  outcome_.state = TeamCertState::kRunning;
  outcome_.session = tree.session;
  outcome_.proposer = tree.proposer;
  outcome_.commit_step = tree.commit_step;
  joined_.insert(tree.session);
  barrier_ = -1;
  parent_ = tree.from == cfg_.id ? -1 : tree.from;
  children_.clear();
  pending_replies_.clear();
  products_.clear();
  seeds_.clear();
  ups_.clear();
  own_partial_.clear();
  Q_.clear();
  step_ = -1;
  seeded_ = voted_ = tree_ready_ = query_ = trial_ = transient_ = false;
  horizon_ = grid_dt_ = 0.0;
  peak_.resize(0);
  rhs_.resize(0);
  x_.resize(0);
  norm0_ = 0.0;
  s1_ = norm_max_ = 0.0;
  idle_rounds_ = 0;
  if (parent_ >= 0) Send(out, parent_, TeamCertKind::kJoin, TeamCertPhase::kNone, 0, {});
  for (int l : cfg_.links)
    if (l != parent_ && std::find(skip.begin(), skip.end(), l) == skip.end()) {
      Send(out, l, TeamCertKind::kTree, TeamCertPhase::kNone, 0, tree.data);
      pending_replies_.push_back(l);
    }
  tree_ready_ = pending_replies_.empty();
  if (tree.commit_step <= now_step) {
    Drop("proposal " + std::to_string(tree.session) + " for step " + std::to_string(tree.commit_step) +
             " arrived at step " + std::to_string(now_step) + ": " + CodeText(kLate),
         out);
    return;
  }
  try {
    const std::optional<AgentLoop> mine = DecodeLoop(tree.data, cfg_.id, n_);
    // Its loop at the commit step, a commit pending included (also one from a later step: a same-step
    // proposal decided before this one, whose neighbours re-tune at the next step).
    candidate_ = mine ? *mine : LoopAt(std::max(tree.commit_step, commit_from_));
    const VectorXd residual = DecodeResidual(tree.data, n_);
    barrier_ = DecodeBarrier(tree.data);
    retune_refused_ = false;
    if (const std::optional<double> c = DecodeRetune(tree.data, cfg_.id, n_); c && !mine) {
      // Re-tuned by the proposal: accepted only within this vehicle's bound and with its own block
      // stable (never apply a gain this vehicle cannot certify on its own rows).
      candidate_.K *= *c;
      outcome_.retune_scale = *c;
      const double largest = candidate_.K.size() ? candidate_.K.cwiseAbs().maxCoeff() : 0.0;
      const MatrixXd own = cfg_.A + cfg_.l_self * candidate_.B_eff * candidate_.K;
      retune_refused_ = !(largest <= cfg_.retune_bound) || !(internal::MaxRealEig(own) < -cfg_.options.min_decay);
    }
    query_ = residual.size() > 0;
    trial_ = tree.data.back() == 1.0;
    const TransientFields tf = DecodeTransient(tree.data);
    transient_ = tf.horizon > 0;
    if (transient_ && (query_ || barrier_ < 0))
      throw DesignError("TeamCertNode: a transient query with a residual or without a barrier step");
    horizon_ = tf.horizon;
    grid_dt_ = tf.dt;
    offset_u_ = VectorXd::Zero(candidate_.K.rows());
    const auto es = steady_slices_.find(tf.steady_session);
    offset_e_ = transient_ && tf.steady_session >= 0 && es != steady_slices_.end() ? es->second : VectorXd::Zero(n_);
    if (transient_ && tf.steady_session >= 0 && es == steady_slices_.end())
      throw DesignError("TeamCertNode: steady session " + std::to_string(tf.steady_session) + " not answered here");
    if (query_) {
      // b = L_alpha(:, proposer) (x) Pi: this vehicle's slice is l_{i,proposer} Pi (its own row).
      double l = tree.proposer == cfg_.id ? cfg_.l_self : 0.0;
      for (const auto& [j, w] : cfg_.in_weights)
        if (j == tree.proposer) l = w;
      rhs_ = l * residual;
    }
  } catch (const DesignError& e) {
    Drop(std::string(CodeText(kBadProposal)) + ": " + e.what(), out);
    return;
  }
  if (candidate_.B_eff.rows() != n_ || candidate_.K.cols() != n_ || candidate_.B_eff.cols() != candidate_.K.rows()) {
    Drop(CodeText(kBadProposal), out);
    return;
  }
  D_ = candidate_.B_eff * candidate_.K;
  z_.resize(n_);
  for (Eigen::Index k = 0; k < n_; ++k) z_(k) = SeedEntry(cfg_.id, k);
  if (!cfg_.leader_follower && !query_ && !transient_)
    for (int l : cfg_.links) Send(out, l, TeamCertKind::kSeed, TeamCertPhase::kNone, 0, {z_.data(), z_.data() + n_});
}

bool TeamCertNode::ReducedUp(TeamCertPhase phase, int step, const VectorXd& own, std::vector<TeamCertMessage>& out) {
  const auto key = std::make_pair(static_cast<int>(phase), step);
  own_partial_[key] = own;
  if (!tree_ready_) return false;
  auto& got = ups_[key];
  for (int c : children_)
    if (!got.count(c)) return false;
  // A transient query's vote ends with kPeakEntries max-combined entries (sent as they are): the
  // largest ratio (a tie to the lower vehicle id: -vehicle is the second key) and the largest tail.
  // max is exact, associative and commutative, so, like the sums, the same whatever the tree.
  const Eigen::Index maxed = transient_ && phase == TeamCertPhase::kVote ? kPeakEntries : 0;
  const Eigen::Index sums = own.size() - maxed;
  VectorXd peak = own.tail(maxed);
  // Exact fixed-point sum (see ToFixedLimbs): the same total whatever the tree.
  std::vector<__int128> acc(static_cast<size_t>(sums), 0);
  bool valid = true;
  if (!AddFixedLimbs(ToFixedLimbs(own.head(sums)), acc, valid)) throw DesignError("TeamCertNode: own partial not encodable");
  for (int c : children_) {
    std::vector<double> limbs = got[c];
    VectorXd theirs;
    if (maxed > 0 && static_cast<Eigen::Index>(limbs.size()) >= maxed) {
      theirs = Eigen::Map<const VectorXd>(limbs.data() + limbs.size() - maxed, maxed);
      limbs.resize(limbs.size() - static_cast<size_t>(maxed));
    }
    if (!AddFixedLimbs(limbs, acc, valid) || (maxed > 0 && theirs.size() != maxed)) {
      Drop("partial sum of vehicle " + std::to_string(c) + " has " + std::to_string(got[c].size()) +
               " doubles, expected " + std::to_string(1 + 4 * sums + maxed) + " (fixed-point limbs" +
               (maxed ? std::string(", then the transient peak)") : std::string(")")),
           out);
      return false;
    }
    if (maxed > 0) {
      if (theirs(0) > peak(0) || (theirs(0) == peak(0) && theirs(1) > peak(1))) peak.head(4) = theirs.head(4);
      peak(4) = std::max(peak(4), theirs(4));
    }
  }
  own_partial_.erase(key);
  ups_.erase(key);
  if (parent_ >= 0) {
    std::vector<double> limbs(1 + 4 * acc.size());
    limbs[0] = valid ? 1.0 : 0.0;
    for (size_t k = 0; k < acc.size(); ++k) {
      const auto u = static_cast<unsigned __int128>(acc[k]);
      for (int limb = 0; limb < 4; ++limb)
        limbs[1 + 4 * k + static_cast<size_t>(limb)] = static_cast<double>(static_cast<std::uint32_t>(u >> (32 * limb)));
    }
    limbs.insert(limbs.end(), peak.data(), peak.data() + peak.size());
    Send(out, parent_, TeamCertKind::kUp, phase, step, std::move(limbs));
  } else {
    VectorXd total(sums + maxed);
    total << FromFixed(acc, valid), peak;
    OnTotal(phase, step, total, /*now_step=*/-1, out);
  }
  return true;
}

void TeamCertNode::StartProduct(std::vector<TeamCertMessage>& out) {
  const VectorXd y = D_ * Q_.back();
  products_[{step_, cfg_.id}] = y;
  for (int l : cfg_.links) Send(out, l, TeamCertKind::kProduct, TeamCertPhase::kNone, step_, {y.data(), y.data() + n_});
}

void TeamCertNode::OnTotal(TeamCertPhase phase, int step, const VectorXd& total_in, long now_step,
                           std::vector<TeamCertMessage>& out) {
  VectorXd total = total_in;
  if (phase == TeamCertPhase::kVote && parent_ < 0) {
    // The root decides and broadcasts; data = [commit, code, margin, ok, N].
    const int ok = static_cast<int>(total(0)), n = static_cast<int>(total(1));
    int code = kOk;
    if (!outcome_.converged) code = kNotConverged;
    else if (!outcome_.certified) code = kNotCertified;
    else if (ok != n || n != outcome_.team_size) code = kRefused;
    if (query_ || trial_ || transient_) code = outcome_.converged ? kAnswered : kNotConverged;  // a query or a trial changes no loop
    const int refused = static_cast<int>(total(3));
    if (refused > 0) code = kRetuneRefused;  // also in a trial: the search must not pick a gain a vehicle refuses
    const double steady2 = total(2);
    const VectorXd peak = transient_ ? VectorXd(total.tail(kPeakEntries)) : VectorXd();
    total = VectorXd(7 + peak.size());
    total << (code == kOk ? 1.0 : 0.0), code, outcome_.margin, ok, n, steady2, refused, peak;
    phase = TeamCertPhase::kDecision;
  }
  if (!total.allFinite() && phase != TeamCertPhase::kDecision) {
    outcome_.converged = false;
    Drop(std::string(CodeText(kNotConverged)) + ": a non-finite global sum", out);
    return;
  }
  for (int c : children_) Send(out, c, TeamCertKind::kDown, phase, step, {total.data(), total.data() + total.size()});
  (void)now_step;
  const TeamCertOptions& o = cfg_.options;
  switch (phase) {
    case TeamCertPhase::kNorm: {
      const double norm = std::sqrt(total(0));
      const int N = static_cast<int>(total(1));
      outcome_.team_size = N;
      bound_ = static_cast<int>(n_) * (cfg_.leader_follower ? N : N - 1);
      max_steps_ = o.max_steps > 0 ? std::min(o.max_steps, bound_) : bound_;
      norm0_ = norm;
      if (query_ && norm == 0.0 && max_steps_ >= 1) {  // Pi = 0: e_s = 0
        outcome_.converged = true;
        outcome_.krylov_dim = 0;
        outcome_.margin = std::numeric_limits<double>::quiet_NaN();
        x_ = VectorXd::Zero(n_);
        step_ = -2;
        return;
      }
      if (transient_ && norm == 0.0 && max_steps_ >= 1) {  // e(k) = e_s: the commands stay constant
        outcome_.converged = true;
        outcome_.krylov_dim = 0;
        outcome_.margin = std::numeric_limits<double>::quiet_NaN();
        PredictTransient(MatrixXd(0, 0));
        step_ = -2;
        return;
      }
      if (!(norm > 0) || max_steps_ < 1) {
        outcome_.converged = false;
        outcome_.krylov_dim = 0;
        outcome_.reason = "empty or zero start vector";
        outcome_.margin = std::numeric_limits<double>::quiet_NaN();
        step_ = -2;  // finished
        return;
      }
      H_ = MatrixXd::Zero(max_steps_ + 1, max_steps_);
      Q_.push_back(w_ / norm);
      step_ = 0;
      StartProduct(out);
      return;
    }
    case TeamCertPhase::kOrth1: {
      const VectorXd h1 = total.head(step + 1);
      s1_ = total(step + 1);
      norm_max_ = std::max(norm_max_, std::sqrt(s1_));
      for (int k = 0; k <= step; ++k) w_ -= h1(k) * Q_[static_cast<size_t>(k)];
      H_.col(step).head(step + 1) = h1;
      VectorXd part(step + 2);
      for (int k = 0; k <= step; ++k) part(k) = Q_[static_cast<size_t>(k)].dot(w_);
      part(step + 1) = w_.squaredNorm();
      ReducedUp(TeamCertPhase::kOrth2, step, part, out);
      return;
    }
    case TeamCertPhase::kOrth2: {
      const VectorXd h2 = total.head(step + 1);
      const double s2 = total(step + 1);
      for (int k = 0; k <= step; ++k) w_ -= h2(k) * Q_[static_cast<size_t>(k)];
      H_.col(step).head(step + 1) += h2;
      const double diff = s2 - h2.squaredNorm();
      if (diff < 1e-4 * s2) {
        // Near breakdown |w|^2 - |h2|^2 cancels (sqrt(eps) accuracy): one more sum for |w|^2.
        VectorXd part(1);
        part << w_.squaredNorm();
        ReducedUp(TeamCertPhase::kOrth3, step, part, out);
        return;
      }
      EndStep(step, std::sqrt(diff), out);
      return;
    }
    case TeamCertPhase::kOrth3:
      EndStep(step, std::sqrt(total(0)), out);
      return;
    case TeamCertPhase::kDecision: {
      const bool commit = total(0) == 1.0;
      const int code = static_cast<int>(total(1));
      outcome_.margin = total(2);
      outcome_.retune_refused = total.size() > 6 ? static_cast<int>(total(6)) : 0;
      if (code == kAnswered) {
        outcome_.state = TeamCertState::kAnswered;
        outcome_.steady_cost_rate = 0.5 * total(5);
        outcome_.steady_error = -x_;
        outcome_.reason.clear();
        if (query_) {  // a transient query of the same loops may settle to it (TeamProposal::steady_session)
          steady_slices_[outcome_.session] = -x_;
          while (steady_slices_.size() > 8) steady_slices_.erase(steady_slices_.begin());
        }
        if (transient_ && total.size() == 7 + kPeakEntries) {
          outcome_.transient_peak = total(7);
          outcome_.transient_vehicle = static_cast<int>(-total(8));
          outcome_.transient_channel = static_cast<int>(total(9));
          outcome_.transient_time = total(10);
          outcome_.transient_tail = total(11) >= kUnbounded ? std::numeric_limits<double>::infinity() : total(11);
        }
      } else if (commit) {
        if (commit_from_ >= 0) cfg_.loop = committed_;  // the previous commit is the loop in force now
        committed_ = candidate_;
        commit_from_ = outcome_.commit_step;
        outcome_.state = TeamCertState::kCommitted;
        outcome_.reason.clear();
      } else {
        outcome_.state = TeamCertState::kRejected;
        std::string why = CodeText(code);
        if (code == kNotCertified) why += " (margin " + std::to_string(outcome_.margin) + ")";
        if (code == kRefused)
          why += " (" + std::to_string(static_cast<int>(total(3))) + " of " + std::to_string(static_cast<int>(total(4))) +
                 " agreed)";
        if (code == kNotConverged && !outcome_.reason.empty()) why += " (" + outcome_.reason + ")";
        if (code == kRetuneRefused) why += " (" + std::to_string(outcome_.retune_refused) + " vehicle(s))";
        outcome_.reason = why;
      }
      return;
    }
    default: return;
  }
}

void TeamCertNode::EndStep(int step, double beta, std::vector<TeamCertMessage>& out) {
  const TeamCertOptions& o = cfg_.options;
  if (beta <= o.krylov_tol * norm_max_ || step + 1 >= bound_) {
    // Breakdown (span(Q) invariant) or the space exhausted (Q a basis of R^{Nn}, LL: of range(L (x) I)).
    outcome_.converged = true;
    outcome_.krylov_dim = step + 1;
  } else if (step + 1 >= max_steps_) {
    outcome_.converged = false;
    outcome_.krylov_dim = step + 1;
    outcome_.reason = "step budget " + std::to_string(max_steps_) + " of dimension " + std::to_string(bound_) +
                      " used, residual " + std::to_string(beta / norm_max_) + " x |M|";
  } else {
    H_(step + 1, step) = beta;
    Q_.push_back(w_ / beta);
    step_ = step + 1;
    StartProduct(out);
    return;
  }
  step_ = -2;  // finished at this vehicle: its own margin, then its vote (Advance)
  if (outcome_.converged) {
    const Eigen::Index d = outcome_.krylov_dim;
    const MatrixXd Hd = H_.topLeftCorner(d, d);
    outcome_.margin = internal::MaxRealEig(Hd);
    outcome_.certified = outcome_.margin < -o.min_decay;
    if (transient_) PredictTransient(Hd);
    if (query_) {
      // M x = b on the invariant Krylov space of b: x = Q H^-1 (|b| e_1); e_s = -x.
      VectorXd rhs = VectorXd::Zero(d);
      rhs(0) = norm0_;
      const VectorXd y = Eigen::FullPivLU<MatrixXd>(Hd).solve(rhs);
      x_ = VectorXd::Zero(n_);
      for (Eigen::Index k = 0; k < d; ++k) x_ += y(k) * Q_[static_cast<size_t>(k)];
      if (!y.allFinite() || Eigen::FullPivLU<MatrixXd>(Hd).rank() < d) {
        outcome_.converged = false;
        outcome_.reason = "the closed loop is singular on the Krylov space of the residual";
      }
    }
  } else {
    outcome_.margin = std::numeric_limits<double>::quiet_NaN();
    outcome_.certified = false;
  }
}

void TeamCertNode::PredictTransient(const MatrixXd& Hd) {
  // e_i(t) = e_s,i + |v_0| Q_i exp(H t) e_1, u_i(t) = K_i e_i(t) + ubar_i (header comment).
  const Eigen::Index d = Hd.rows();
  const MatrixXd& K = candidate_.K;
  MatrixXd Qi(n_, d);
  for (Eigen::Index k = 0; k < d; ++k) Qi.col(k) = Q_[static_cast<size_t>(k)];
  const VectorXd u_inf = K * offset_e_ + offset_u_;
  peak_ = VectorXd(kPeakEntries);
  peak_ << 0.0, -cfg_.id, -1, 0.0, 0.0;
  if (!cfg_.u_max.size()) return;  // no limits here: ratio 0
  const long points = static_cast<long>(std::floor(horizon_ / grid_dt_ + 1e-9));
  const MatrixXd step = d ? MatrixXd((Hd * grid_dt_).exp()) : MatrixXd(0, 0);
  VectorXd y = VectorXd::Zero(d);
  if (d) y(0) = 1.0;
  const MatrixXd KQ = norm0_ * (K * Qi);  // m x d
  for (long s = 0; s <= points; ++s) {
    if (s > 0) y = step * y;
    const VectorXd u = u_inf + KQ * y;
    for (Eigen::Index k = 0; k < u.size(); ++k) {
      const double r = std::abs(u(k)) / cfg_.u_max(k);
      if (!(r <= peak_(0))) {  // strictly larger (NaN counts as unbounded)
        peak_(0) = std::isfinite(r) ? std::min(r, kUnbounded) : kUnbounded;
        peak_(2) = static_cast<double>(k);
        peak_(3) = static_cast<double>(s) * grid_dt_;
      }
    }
  }
  // Beyond T: |y(t)|^2 <= y(T)'P y(T) / lambda_min(P) for H Hurwitz (P: H'P + PH = -I).
  double reach = 0.0;
  if (d) {
    reach = kUnbounded;
    if (internal::MaxRealEig(Hd) < 0) {
      const MatrixXd P = LyapunovOfHurwitz(Hd);
      if (P.size()) {
        const double lmin = Eigen::SelfAdjointEigenSolver<MatrixXd>(P).eigenvalues()(0);
        if (lmin > 0) reach = std::sqrt(std::max(0.0, y.dot(P * y)) / lmin);
      }
    }
  }
  for (Eigen::Index k = 0; k < K.rows(); ++k) {
    const double bound = reach >= kUnbounded ? kUnbounded
                                             : (std::abs(u_inf(k)) + KQ.row(k).norm() * reach) / cfg_.u_max(k);
    peak_(4) = std::max(peak_(4), std::isfinite(bound) ? std::min(bound, kUnbounded) : kUnbounded);
  }
}

double TeamCertNode::SteadyStage(const VectorXd& e) const {
  // e' Q e + u' R u with u = K e, the feedback part of J (team_cost.h).
  const double ee = cfg_.Q.size() ? e.dot(cfg_.Q * e) : e.squaredNorm();
  if (!cfg_.R.size()) return ee;
  const VectorXd u = candidate_.K * e;
  return ee + u.dot(cfg_.R * u);
}

void TeamCertNode::Advance(long now_step, std::vector<TeamCertMessage>& out) {
  // Re-check everything that may have become complete this round (cheap: a few maps).
  for (bool progress = true; progress && Running();) {
    progress = false;
    if (!tree_ready_) break;
    // Pending own partials whose children have now all reported.
    for (auto it = own_partial_.begin(); it != own_partial_.end();) {
      const auto [phase, step] = it->first;
      const VectorXd own = it->second;
      ++it;
      if (ReducedUp(static_cast<TeamCertPhase>(phase), step, own, out)) {
        progress = true;
        break;  // the map changed
      }
    }
    if (progress || !Running()) continue;
    if (!seeded_) {
      // v_0: z (LF) or (L (x) I) z (LL, needs the in-neighbours' seeds); b for a query.
      if (query_) {
        w_ = rhs_;
      } else if (transient_) {
        // The prediction starts from this vehicle's error of the proposal's step: wait until it has
        // declared that step (its error is set before, SetCurrentError).
        if (ready_step_ != std::numeric_limits<long>::max() && ready_step_ < barrier_) break;
        if (error_step_ != barrier_) {
          Drop("no consensus error of step " + std::to_string(barrier_) + " at vehicle " + std::to_string(cfg_.id) +
                   " (has step " + std::to_string(error_step_) + ")",
               out);
          break;
        }
        w_ = error_ - offset_e_;
      } else if (cfg_.leader_follower) {
        w_ = z_;
      } else {
        bool all = true;
        for (const auto& [j, l] : cfg_.in_weights) all = all && seeds_.count(j);
        if (!all) break;
        w_ = cfg_.l_self * z_;
        for (const auto& [j, l] : cfg_.in_weights) w_ += l * seeds_[j];
      }
      seeded_ = true;
      VectorXd part(2);
      part << w_.squaredNorm(), 1.0;
      ReducedUp(TeamCertPhase::kNorm, -1, part, out);
      progress = true;
      continue;
    }
    if (step_ >= 0 && !own_partial_.count({static_cast<int>(TeamCertPhase::kOrth1), step_}) &&
        products_.count({step_, cfg_.id})) {
      bool all = true;
      for (const auto& [j, l] : cfg_.in_weights) all = all && products_.count({step_, j});
      if (all) {
        const VectorXd& y_self = products_[{step_, cfg_.id}];
        w_ = cfg_.A * Q_.back() + cfg_.l_self * y_self;
        for (const auto& [j, l] : cfg_.in_weights) w_ += l * products_[{step_, j}];
        for (const auto& [j, l] : cfg_.in_weights) products_.erase({step_, j});
        products_.erase({step_, cfg_.id});
        VectorXd part(step_ + 2);
        for (int k = 0; k <= step_; ++k) part(k) = Q_[static_cast<size_t>(k)].dot(w_);
        part(step_ + 1) = w_.squaredNorm();
        ReducedUp(TeamCertPhase::kOrth1, step_, part, out);
        progress = true;
        continue;
      }
    }
    if (step_ == -2 && !voted_) {
      // The same-step barrier: the vote waits until this vehicle has declared the proposal's step; a
      // vehicle that proposes at it with a lower id pre-empts the session (the lower id goes first).
      if (barrier_ >= 0 && ready_step_ < barrier_) break;
      if (barrier_ >= 0 && proposing_step_ == barrier_ && cfg_.id < outcome_.proposer) {
        Drop("pre-empted: vehicle " + std::to_string(cfg_.id) + " proposes at step " + std::to_string(barrier_) +
                 " too (lower id first)",
             out, true);
        break;
      }
      voted_ = true;
      VectorXd part(4 + (transient_ ? kPeakEntries : 0));
      part.head(4) << ((outcome_.converged && outcome_.certified && now_step < outcome_.commit_step && !retune_refused_) ? 1.0 : 0.0),
          1.0, (query_ && x_.size() == n_) ? SteadyStage(x_) : 0.0, retune_refused_ ? 1.0 : 0.0;
      if (transient_) {
        if (peak_.size() != kPeakEntries) {  // not converged here: no prediction (the decision says so)
          peak_ = VectorXd(kPeakEntries);
          peak_ << kUnbounded, -cfg_.id, -1, 0, kUnbounded;
        }
        part.tail(kPeakEntries) = peak_;
      }
      ReducedUp(TeamCertPhase::kVote, 0, part, out);
      progress = true;
    }
  }
}

std::vector<TeamCertMessage> TeamCertNode::Round(const std::vector<TeamCertMessage>& inbox, long now_step) {
  std::vector<TeamCertMessage> out;
  if (Running()) {
    // An older session of another proposer that this vehicle has not joined (a lower-id vehicle's
    // proposal of the same step, made after this one started): it goes first. The running one is
    // dropped as pre-empted (its proposer retries it) and the older one is joined below.
    for (const auto& m : inbox)
      if (m.kind == TeamCertKind::kTree && m.session < outcome_.session && m.proposer != outcome_.proposer &&
          !joined_.count(m.session)) {
        Drop("pre-empted by vehicle " + std::to_string(m.proposer) + "'s proposal " + std::to_string(m.session) +
                 " (lower id first)",
             out, true);
        break;
      }
  }
  // Asynchronous delivery: the proposer's next session can reach this vehicle (over a shorter path)
  // before the decision of the previous one does, and another proposer's session can arrive while one
  // runs. Messages of a session never joined here are kept and delivered once the running one has
  // ended; then the oldest such session starts (and, if it ends at once, e.g. aborted, the next).
  std::vector<TeamCertMessage> batch = inbox;
  for (int pass = 0; pass < 64; ++pass) {
    std::vector<TeamCertMessage> more = RoundOnce(batch, now_step);
    out.insert(out.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
    for (auto& m : batch)
      if (!joined_.count(m.session)) deferred_.push_back(std::move(m));
    if (Running()) break;
    bool tree = false;
    for (const auto& m : deferred_) tree = tree || m.kind == TeamCertKind::kTree;
    if (!tree) break;
    batch = std::move(deferred_);
    deferred_.clear();
  }
  return out;
}

std::vector<TeamCertMessage> TeamCertNode::RoundOnce(const std::vector<TeamCertMessage>& inbox, long now_step) {
  std::vector<TeamCertMessage> out;
  // A new session: the oldest session's kTree among those never joined here, lowest sender id first.
  bool joined = false;
  if (!Running()) {
    const TeamCertMessage* first = nullptr;
    for (const auto& m : inbox)
      if (m.kind == TeamCertKind::kTree && !joined_.count(m.session) &&
          (!first || m.session < first->session || (m.session == first->session && m.from < first->from)))
        first = &m;
    if (first) {
      const TeamCertMessage tree = *first;
      std::vector<int> senders;  // they are in the tree already: no kTree back, a kNotChild instead
      for (const auto& m : inbox)
        if (m.kind == TeamCertKind::kTree && m.session == tree.session && m.from != tree.from) senders.push_back(m.from);
      JoinSession(tree, now_step, senders, out);
      joined = true;
      for (int f : senders) Send(out, f, TeamCertKind::kNotChild, TeamCertPhase::kNone, 0, {});
    }
  }
  bool heard = false;
  for (const auto& m : inbox) {
    if (!Running() || m.session != outcome_.session) {
      // Late tree messages of a session that ended here still get an answer, so the sender's tree completes.
      if (m.kind == TeamCertKind::kTree && m.session == outcome_.session && outcome_.state != TeamCertState::kRunning)
        Send(out, m.from, TeamCertKind::kNotChild, TeamCertPhase::kNone, 0, {});
      continue;
    }
    heard = true;
    switch (m.kind) {
      case TeamCertKind::kTree:
        if (!joined) Send(out, m.from, TeamCertKind::kNotChild, TeamCertPhase::kNone, 0, {});
        break;
      case TeamCertKind::kJoin:
      case TeamCertKind::kNotChild: {
        auto it = std::find(pending_replies_.begin(), pending_replies_.end(), m.from);
        if (it != pending_replies_.end()) {
          pending_replies_.erase(it);
          if (m.kind == TeamCertKind::kJoin) children_.insert(std::upper_bound(children_.begin(), children_.end(), m.from), m.from);
        }
        tree_ready_ = pending_replies_.empty();
        break;
      }
      case TeamCertKind::kSeed:
        if (static_cast<Eigen::Index>(m.data.size()) == n_) seeds_[m.from] = Eigen::Map<const VectorXd>(m.data.data(), n_);
        break;
      case TeamCertKind::kProduct:
        if (static_cast<Eigen::Index>(m.data.size()) == n_)
          products_[{m.step, m.from}] = Eigen::Map<const VectorXd>(m.data.data(), n_);
        break;
      case TeamCertKind::kUp:
        ups_[{static_cast<int>(m.phase), m.step}][m.from] = m.data;
        break;
      case TeamCertKind::kDown:
        if (m.from == parent_)
          OnTotal(m.phase, m.step, Eigen::Map<const VectorXd>(m.data.data(), static_cast<Eigen::Index>(m.data.size())),
                  now_step, out);
        break;
      case TeamCertKind::kAbort: {
        // Kept short: the proposer's report nests this text in a 160-character field.
        const int by = m.data.empty() ? m.from : static_cast<int>(m.data[0]);
        if (m.data.size() >= 2 && m.data[1] == 1.0)
          Drop("pre-empted (via vehicle " + std::to_string(by) + "): a lower-id vehicle proposes at the same step", out, true);
        else
          Drop("aborted by vehicle " + std::to_string(by) + ": a vehicle lost or a late proposal", out);
        break;
      }
    }
  }
  if (Running()) Advance(now_step, out);
  if (Running()) {
    ++outcome_.rounds;
    idle_rounds_ = (heard || !out.empty()) ? 0 : idle_rounds_ + 1;
    if (idle_rounds_ > cfg_.options.timeout_rounds)
      Drop("silent for " + std::to_string(idle_rounds_) + " rounds: " + CodeText(kSilent), out);
  }
  return out;
}

std::vector<TeamCertNodeConfig> MakeTeamCertConfigs(const Eigen::Ref<const Eigen::MatrixXd>& A, const Graph& graph,
                                                    const std::vector<AgentLoop>& loops,
                                                    const TeamCertOptions& options) {
  const std::vector<int> ids = FollowerIds(graph);
  if (loops.size() != ids.size())
    throw DesignError("MakeTeamCertConfigs: " + std::to_string(loops.size()) + " loops for " +
                      std::to_string(ids.size()) + " vehicles");
  std::map<int, std::set<int>> links;
  for (int id : ids)
    for (int j : InNeighbours(graph, id)) {
      links[id].insert(j);
      links[j].insert(id);
    }
  std::vector<TeamCertNodeConfig> out;
  for (size_t k = 0; k < ids.size(); ++k) {
    const LocalRows rows = LocalRowsOf(graph, ids[k]);
    TeamCertNodeConfig c;
    c.id = ids[k];
    c.A = A;
    c.l_self = rows.degree;
    for (int j : rows.neighbours) {
      const auto col = std::find(rows.columns.begin() + (rows.leader_follower ? 1 : 0), rows.columns.end(), j) -
                       rows.columns.begin();
      c.in_weights.emplace_back(j, rows.rows(0, col));
    }
    c.links.assign(links[ids[k]].begin(), links[ids[k]].end());
    c.loop = loops[k];
    c.leader_follower = rows.leader_follower;
    c.options = options;
    out.push_back(std::move(c));
  }
  return out;
}

TeamCertNetwork::TeamCertNetwork(const std::vector<TeamCertNodeConfig>& configs) {
  for (const auto& c : configs) {
    if (nodes_.count(c.id)) throw DesignError("TeamCertNetwork: vehicle " + std::to_string(c.id) + " given twice");
    nodes_.emplace(c.id, TeamCertNode(c));
    ids_.push_back(c.id);
  }
  std::sort(ids_.begin(), ids_.end());
}

TeamCertNode& TeamCertNetwork::node(int id) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) throw DesignError("TeamCertNetwork: no vehicle " + std::to_string(id));
  return it->second;
}
const TeamCertNode& TeamCertNetwork::node(int id) const {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) throw DesignError("TeamCertNetwork: no vehicle " + std::to_string(id));
  return it->second;
}

TeamCertNetwork::Run TeamCertNetwork::Certify(const TeamProposal& proposal, long now_step, int rounds_per_step,
                                              int max_rounds) {
  Run run;
  auto lost = [&](int id) {
    auto it = lost_.find(id);
    return it != lost_.end() && round_ >= it->second;
  };
  auto count = [&](const std::vector<TeamCertMessage>& msgs) {
    run.messages += static_cast<long>(msgs.size());
    for (const auto& m : msgs) run.doubles += static_cast<long>(m.data.size());
  };
  const int start_round = round_;
  auto step_now = [&]() {
    return now_step + (rounds_per_step > 0 ? (round_ - start_round) / rounds_per_step : 0);
  };
  std::vector<TeamCertMessage> flight;
  if (!lost(proposal.proposer)) flight = node(proposal.proposer).Propose(proposal, step_now());
  count(flight);
  for (int r = 0; r < max_rounds; ++r) {
    const bool running = std::any_of(ids_.begin(), ids_.end(), [&](int id) { return !lost(id) && node(id).Running(); });
    if (!running && flight.empty()) break;
    ++round_;
    ++run.rounds;
    std::map<int, std::vector<TeamCertMessage>> inbox;
    for (auto& m : flight) inbox[m.to].push_back(std::move(m));
    flight.clear();
    for (int id : ids_) {
      if (lost(id)) continue;
      std::vector<TeamCertMessage> sent = node(id).Round(inbox[id], step_now());
      count(sent);
      flight.insert(flight.end(), std::make_move_iterator(sent.begin()), std::make_move_iterator(sent.end()));
    }
  }
  return run;
}

TeamGainSearchResult SearchTeamGain(const std::function<Certificate(const Eigen::MatrixXd&)>& certify,
                                    const std::vector<Eigen::MatrixXd>& starts, const std::vector<int>& rows,
                                    const TeamGainSearchOptions& options) {
  if (starts.empty()) throw DesignError("SearchTeamGain: no start gain given");
  if (!(options.bound > 0)) throw DesignError("SearchTeamGain: bound is " + std::to_string(options.bound) + ", must be > 0");
  if (!(options.min_step > 0)) throw DesignError("SearchTeamGain: min_step is " + std::to_string(options.min_step));
  for (int r : rows)
    if (r < 0 || r >= starts.front().rows())
      throw DesignError("SearchTeamGain: row " + std::to_string(r) + " outside K (" +
                        std::to_string(starts.front().rows()) + " rows)");
  TeamGainSearchResult best;
  best.margin = std::numeric_limits<double>::infinity();
  bool best_certified = false;
  auto eval = [&](const MatrixXd& K) {
    ++best.evaluations;
    const Certificate c = certify(K);
    const double m = std::isfinite(c.margin) ? c.margin : std::numeric_limits<double>::infinity();
    if (m < best.margin) {
      best.margin = m;
      best.K = K;
      best_certified = c.certified;
    }
    return m;
  };
  for (const MatrixXd& s : starts) {
    if (s.rows() != starts.front().rows() || s.cols() != starts.front().cols())
      throw DesignError("SearchTeamGain: start gains of different sizes");
    MatrixXd K = s;
    for (int r : rows) K.row(r) = K.row(r).cwiseMax(-options.bound).cwiseMin(options.bound);
    eval(K);
    if (best.evaluations >= options.max_evaluations) break;
  }
  MatrixXd K = best.K;
  double current = best.margin;
  double step = options.initial_step > 0 ? options.initial_step : options.bound / 4.0;
  while (step >= options.min_step && best.evaluations < options.max_evaluations && current > options.target_margin) {
    bool improved = false;
    for (int r : rows) {
      for (Eigen::Index c = 0; c < K.cols() && best.evaluations < options.max_evaluations; ++c) {
        for (double sign : {1.0, -1.0}) {
          MatrixXd trial = K;
          trial(r, c) = std::clamp(trial(r, c) + sign * step, -options.bound, options.bound);
          if (trial(r, c) == K(r, c)) continue;
          const double m = eval(trial);
          if (m < current) {
            K = trial;
            current = m;
            improved = true;
            break;
          }
          if (best.evaluations >= options.max_evaluations) break;
        }
      }
    }
    if (!improved) step /= 2.0;
  }
  best.certified = best_certified;
  best.message = std::to_string(best.evaluations) + " team certificates evaluated, best margin " +
                 std::to_string(best.margin) + (best.certified ? " (certified)" : " (not certified)");
  return best;
}

CooperativeSearchResult SearchCooperativeGain(const std::function<Certificate(const Eigen::MatrixXd&, double)>& certify,
                                              const std::vector<Eigen::MatrixXd>& starts, const std::vector<int>& rows,
                                              const CooperativeSearchOptions& options) {
  for (double c : options.scales)
    if (!std::isfinite(c) || !(c > 0) || c == 1.0)
      throw DesignError("SearchCooperativeGain: scale " + std::to_string(c) + " (each must be finite, > 0 and != 1)");
  if (options.per_scale_evaluations < 1)
    throw DesignError("SearchCooperativeGain: per_scale_evaluations is " + std::to_string(options.per_scale_evaluations));
  CooperativeSearchResult out;
  out.search = SearchTeamGain([&](const MatrixXd& K) { return certify(K, 1.0); }, starts, rows, options.own);
  int evaluations = out.search.evaluations;
  for (size_t k = 0; k < options.scales.size() && !out.search.certified; ++k) {
    const double c = options.scales[k];
    TeamGainSearchOptions so = options.own;
    so.max_evaluations = options.per_scale_evaluations;
    std::vector<MatrixXd> from = {out.search.K.size() ? out.search.K : starts.front()};
    const TeamGainSearchResult r = SearchTeamGain([&](const MatrixXd& K) { return certify(K, c); }, from, rows, so);
    evaluations += r.evaluations;
    ++out.stages;
    if (r.certified || (!out.search.certified && r.margin < out.search.margin)) {
      out.search = r;
      out.scale = c;
    }
  }
  out.search.evaluations = evaluations;
  out.search.message = std::to_string(evaluations) + " team certificates in " + std::to_string(out.stages) +
                       " stage(s), best margin " + std::to_string(out.search.margin) +
                       (out.scale != 1.0 ? " with the neighbours re-tuned x" + std::to_string(out.scale) : std::string()) +
                       (out.search.certified ? " (certified)" : " (not certified)");
  return out;
}

}  // namespace fdir::supervisor_free

namespace fdir::supervisor_free {

StuckChoice ChooseStuckCompensation(const std::function<double(const Eigen::VectorXd&)>& steady_rate, int s,
                                    const std::vector<Eigen::VectorXd>& candidates, double bound) {
  if (s < 1) throw DesignError("ChooseStuckCompensation: " + std::to_string(s) + " usable channels, need >= 1");
  if (!(bound > 0)) throw DesignError("ChooseStuckCompensation: bound is " + std::to_string(bound) + ", must be > 0");
  for (size_t k = 0; k < candidates.size(); ++k)
    if (candidates[k].size() != s)
      throw DesignError("ChooseStuckCompensation: candidate " + std::to_string(k) + " has " +
                        std::to_string(candidates[k].size()) + " entries, expected " + std::to_string(s));
  StuckChoice out;
  auto f = [&](const VectorXd& u) {
    ++out.queries;
    const double e = steady_rate(u);
    return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
  };
  // f(u) = u' G u + 2 g' u + f0 (f is |e_s|_Q^2 + |u_s|_R^2 up to 1/2, e_s affine in u): identify G, g, f0.
  const VectorXd zero = VectorXd::Zero(s);
  const double f0 = f(zero);
  out.u = zero;
  out.steady_rate_none = f0;
  out.steady_rate = f0;
  out.chosen = "none";
  MatrixXd G(s, s);
  VectorXd g(s);
  for (int k = 0; k < s; ++k) {
    const VectorXd e = VectorXd::Unit(s, k);
    const double fp = f(e), fm = f(-e);
    G(k, k) = (fp + fm) / 2 - f0;
    g(k) = (fp - fm) / 4;
  }
  for (int k = 0; k < s; ++k)
    for (int l = k + 1; l < s; ++l) {
      const double fkl = f(VectorXd::Unit(s, k) + VectorXd::Unit(s, l));
      G(k, l) = G(l, k) = (fkl - f0 - 2 * g(k) - 2 * g(l) - G(k, k) - G(l, l)) / 2;
    }
  std::vector<std::pair<std::string, VectorXd>> trial;
  for (size_t k = 0; k < candidates.size(); ++k)
    trial.emplace_back("candidate " + std::to_string(k), candidates[k].cwiseMax(-bound).cwiseMin(bound));
  if (G.allFinite() && g.allFinite() && G.diagonal().minCoeff() > 0) {
    // The box-constrained minimiser of the convex quadratic: projected coordinate descent (exact per
    // coordinate; s is the number of usable channels, a handful).
    VectorXd u = zero;
    for (int sweep = 0; sweep < 200 * s; ++sweep)
      for (int k = 0; k < s; ++k) {
        const double rest = G.row(k).dot(u) - G(k, k) * u(k) + g(k);
        u(k) = std::clamp(-rest / G(k, k), -bound, bound);
      }
    trial.emplace_back("minimiser", u);
  }
  for (const auto& [name, u] : trial) {
    if (!u.allFinite()) continue;
    const double e = f(u);
    if (e < out.steady_rate) {
      out.steady_rate = e;
      out.u = u;
      out.chosen = name;
    }
  }
  return out;
}

}  // namespace fdir::supervisor_free
