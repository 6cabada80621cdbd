// Distributed team certificate (issue 14, docs/design/ch3.md §12): the team itself computes the spectral
// abscissa of its closed loop with a proposed gain, by messages between neighbours only.
//
// Matrix. The team error obeys e' = M e (certification.h, docs/design/ch3.md §8 V) with
//   M = I_N (x) A + (L_alpha (x) I_n) blkdiag(D_1, ..., D_N),   D_j = B_j^eff K_j   (Nn x Nn),
// L_alpha = L22 (LF) or L (LL). Block row i of M v is
//   (M v)_i = A v_i + l_ii D_i v_i + sum_{j in N_i} l_ij D_j v_j,
// so vehicle i needs only y_j = D_j v_j (n numbers) from its in-neighbours j per product: it holds
// its own block row (A, l_ii, l_ij, D_i) and nothing else of the team. In LL the certificate is the
// spectrum of M on the invariant subspace range(L (x) I_n) (the consensus mode is excluded), as in
// CertifyTeam.
//
// Method: Arnoldi with distributed inner products, run to an invariant Krylov subspace.
//   v_0 = z (LF) or (L (x) I) z (LL; one extra neighbour exchange puts v_0 in range(L (x) I)),
//   z_i a fixed pseudo-random vector seeded by vehicle id (never orthogonal to an eigenvector
//   except on a null set). Step k: w = M q_k (one neighbour exchange of y_j), then classical
//   Gram-Schmidt twice (CGS2): h1 = Q' w, w -= Q h1; h2 = Q' w, w -= Q h2; H(:, k) = h1 + h2,
//   beta = H(k+1, k) = sqrt(max(0, |w|^2 - |h2|^2)) (exact for orthonormal Q), q_{k+1} = w / beta.
//   Each Q' w with |w|^2 is one global sum: a convergecast up a BFS spanning tree rooted at the
//   proposer, the total broadcast back down. Every vehicle then holds the same H (the totals are
//   the same numbers at every vehicle), so every vehicle computes the same eigenvalues of H.
// Convergence test (finite, no Ritz heuristics: the abscissa of a non-normal matrix is not a
//   quantity Ritz values approach monotonically): the run stops at the first step k with
//   beta <= krylov_tol * max_k' |M q_k'| (breakdown: span(Q) is invariant under M, so eig(H_k) are
//   eigenvalues of M; with a generic start vector they are all its distinct eigenvalues, as the
//   Krylov space has the dimension of the minimal polynomial), or when k + 1 reaches the dimension
//   bound (N n in LF, (N - 1) n in LL, N counted in the first convergecast): Q is then a basis of the
//   whole space (LL: of range(L (x) I)) and H = Q' M Q has the spectrum CertifyTeam checks. Near
//   breakdown |w|^2 - |h2|^2 cancels to sqrt(eps) accuracy, so every vehicle (the test is on
//   replicated totals) then asks for one more sum, |w|^2 itself. With a step budget max_steps below
//   the bound, reaching it without breakdown means the round has NOT converged and certifies
//   nothing; so does any non-finite total.
//   margin = max Re eig(H_k); certified iff converged and margin < -min_decay.
// Cost per step: one neighbour exchange (n doubles per link and direction) and two (near breakdown
//   three) convergecasts of k + 2 doubles, each 2 depth(tree) rounds.
//
// Steady-error query (issue 14 item 3). With a stuck channel the proposer injects a constant residual
// Pi and the team error settles at e_s = -M^-1 (L_alpha(:, p) (x) Pi) (stuck_compensation.h). The
// same machinery solves it: the Arnoldi run starts from b = L_alpha(:, p) (x) Pi (vehicle i's slice
// l_ip Pi, known from its own row), which lies in range(L (x) I) in LL; on the invariant Krylov
// space of b, x = Q H^-1 (|b| e_1) exactly (GMRES at full dimension), each vehicle holding its
// slice x_i, and the steady cost rate 1/2 sum_i (e_si' Q e_si + u_si' R u_si) (u_si = K_i e_si, the
// feedback part of J, team_cost.h) is one more global sum (carried with the votes). Nothing is committed
// (state Answered). ChooseStuckCompensation uses it.
//
// Transient query under actuator limits (issue 14 item 4). Each vehicle holds its current consensus
// error e_i(k) (SetCurrentError) and its limits u_max_i (TeamCertNodeConfig::u_max). The Arnoldi run
// starts from v_0 = e(k) - e_s (e_s: the slices of an answered steady-error query of the same loops,
// TeamProposal::steady_session, or 0); on its invariant Krylov space the team's linear prediction is
//   e(t) = e_s + |v_0| Q exp(H t) e_1   exactly (every vehicle holds its slice Q_i and the same H),
// so each vehicle computes its own predicted command u_i(t) = K_i e_i(t) + ubar_i (ubar: the proposer's
// constant compensation, TeamProposal::offset_u) with no further messages, at t = 0, dt, ..., T
// (TeamProposal::transient_horizon T, transient_dt), and bounds it for every t >= T: with P solving
// H'P + PH = -I (H Hurwitz), |y(t)|^2 <= y(T)'P y(T) / lambda_min(P), y = exp(H t) e_1, hence
// |u_ik(t) - u_ik(inf)| <= |v_0| |K_ik Q_i| |y(t)|. Its peak ratio max_t |u_ik(t)| / u_max_ik on the
// grid and its tail bound ratio are combined by a convergecast max (with the votes; ties to the lower
// vehicle id, so the same at every vehicle whatever the tree). Nothing is committed (state Answered).
// Not covered: the leader's feedforward FF_i u_0, noise, the current, the sampling between grid points
// (the commands are taken at them), the other vehicles' own FDI reports during T.
//
// Propose / verify / commit. The proposer (the faulty vehicle) floods a proposal (id, commit step,
// the loops it proposes: its own and possibly re-tuned neighbours') over the links; the first link
// a vehicle hears it from (lowest id on a tie) becomes its tree parent. After the Arnoldi run each
// vehicle computes the margin itself and votes (ok = converged, certified, commit step still
// ahead); the votes are summed up the tree and the proposer broadcasts commit or reject. A vehicle
// applies the proposed loop from the commit step (LoopAt) only after it received "commit"; on
// reject, abort or timeout it keeps the loop in force. Links are used both ways for the tree
// (a directed team needs its communication links to be bidirectional for the certificate even
// if the control uses only in-edges).
//
// Cooperative re-tuning (issue 14 item 2): a proposal may re-tune vehicles by a factor c of their own
// gain in force (TeamProposal::retune; the proposer need not know their gains). A re-tuned vehicle
// accepts only within its retune_bound and with its own block A + l_jj B_eff_j c K_j stable (its local
// certificate); a refusal is summed with the votes and refuses the proposal, trials included.
// Lost vehicles: SetRows replaces a vehicle's row and links by those of the graph without them.
//
// Bad input: a proposal whose commit step is not after the current step (late), a vehicle silent
// for timeout_rounds rounds during a session (lost), a round that does not converge: the session
// ends Dropped or Rejected with the reason, the abort is flooded, the gain in force is kept.
//
// Execution model: synchronous rounds; Round() consumes the messages delivered this round and
// returns those to send (delivered next round). TeamCertNetwork runs N nodes in one process
// (unit tests, bench); the agent maps the same messages onto a topic. Pure: no I/O, no clocks.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/certification.h"
#include "supervisor_free/graph.h"

namespace fdir::supervisor_free {

enum class TeamCertKind : int {
  kTree = 0,      ///< proposal flood / tree construction; data = encoded proposal loops
  kJoin = 1,      ///< "you are my parent"
  kNotChild = 2,  ///< reply to a kTree from a non-parent
  kSeed = 3,      ///< LL: z_j for v_0 = (L (x) I) z; data = z_j (n)
  kProduct = 4,   ///< y_j = D_j q_k,j (n), step = k
  kUp = 5,        ///< partial sums towards the root
  kDown = 6,      ///< totals from the root
  kAbort = 7,     ///< flooded: the session is dropped
};

enum class TeamCertPhase : int { kNone = 0, kNorm = 1, kOrth1 = 2, kOrth2 = 3, kOrth3 = 6, kVote = 4, kDecision = 5 };

struct TeamCertMessage {
  long session = 0;   ///< proposal id
  int from = 0;
  int to = 0;
  TeamCertKind kind = TeamCertKind::kTree;
  TeamCertPhase phase = TeamCertPhase::kNone;
  int step = 0;       ///< Arnoldi step of kProduct / kUp / kDown
  long commit_step = 0;
  int proposer = 0;
  std::vector<double> data;
};

struct TeamCertOptions {
  double min_decay = kDefaultMinDecay;
  double krylov_tol = 1e-9;  ///< breakdown: beta <= krylov_tol * max |M q|
  int max_steps = 0;         ///< 0: the dimension bound (N n LF, (N-1) n LL)
  int timeout_rounds = 64;   ///< rounds without any message in a running session -> dropped
};

/// What vehicle i holds: its block row of M and its links.
struct TeamCertNodeConfig {
  int id = 0;
  Eigen::MatrixXd A;                         ///< n x n
  double l_self = 0.0;                       ///< l_ii of L_alpha
  std::vector<std::pair<int, double>> in_weights;  ///< (j, l_ij != 0), j an in-neighbour
  std::vector<int> links;                    ///< communication neighbours (both directions), ascending
  AgentLoop loop;                            ///< the loop in force (B_eff n x m, K m x n)
  Eigen::MatrixXd Q;                         ///< n x n weight of e in a steady-error query (empty: I)
  Eigen::MatrixXd R;                         ///< m x m weight of u = K e in a query (empty: no u term)
  /// Actuator limits of this vehicle's channels (m entries > 0; empty: no limits, its ratio is 0 in a
  /// transient query).
  Eigen::VectorXd u_max;
  /// Cooperative re-tuning (TeamProposal::retune): the largest |entry| this vehicle accepts for its
  /// re-tuned gain c K (0: it accepts no re-tuning and votes against any proposal that re-tunes it).
  double retune_bound = 0.0;
  bool leader_follower = true;
  TeamCertOptions options;
};

/// A proposal: the loops that change (the proposer's own, and re-tuned neighbours').
struct TeamProposal {
  long id = 0;
  int proposer = 0;
  long commit_step = 0;  ///< the first step the new loops act; must be > the current step
  std::map<int, AgentLoop> loops;
  /// Non-empty (n): a steady-error query instead of a certification (see the header comment):
  /// the constant residual Pi the proposer injects; nothing is committed.
  Eigen::VectorXd residual;
  /// True: a trial (one evaluation of a gain search): the team computes and reports the margin
  /// (state Answered at every vehicle) and commits nothing.
  bool trial = false;
  /// Cooperative re-tuning (issue 14 item 2): vehicle j -> c, j's candidate loop is its loop in force
  /// with the gain scaled, (B_eff_j, c K_j). Vehicle j holds K_j (the proposer need not know it) and
  /// accepts only if it may: max |c K_j| <= its retune_bound and its own block A + l_jj B_eff_j c K_j
  /// has max Re eig < -min_decay (its local certificate with its neighbours' errors as inputs);
  /// otherwise it votes no and the team refuses (also in a trial). A vehicle listed in both loops
  /// and retune takes the loop. c must be finite and > 0.
  std::map<int, double> retune = {};
  /// Same-step barrier (docs/design/team_certificate.md §4): the control step at which the proposer
  /// made this proposal (-1: none). A vehicle votes in such a session only once it has declared that
  /// step (TeamCertNode::SetStepStatus), and a vehicle that proposes at that step too with a lower id
  /// pre-empts it: the proposals of one step are decided in ascending proposer id.
  long barrier_step = -1;
  /// Transient query (> 0, seconds; see the header comment): the team predicts every vehicle's command
  /// from its current error over [0, T] on a grid of transient_dt and bounds it beyond T; answered,
  /// nothing committed. Needs barrier_step >= 0: a vehicle starts only once it has declared that step
  /// (its error of that step is set, SetCurrentError).
  double transient_horizon = 0.0;
  double transient_dt = 0.0;
  /// Transient query: the steady-error query session whose slices e_s the prediction settles to (-1: 0).
  long steady_session = -1;
  /// Transient query: the proposer's constant command ubar (m; empty: 0). Not sent: used at the proposer.
  Eigen::VectorXd offset_u = {};
};

enum class TeamCertState { kIdle, kRunning, kCommitted, kRejected, kDropped, kAnswered };
const char* ToString(TeamCertState state);

/// Outcome of the last session at one vehicle.
struct TeamCertOutcome {
  TeamCertState state = TeamCertState::kIdle;
  long session = 0;
  int proposer = -1;
  long commit_step = 0;
  double margin = 0.0;      ///< max Re eig(H) (meaningful when converged)
  bool converged = false;
  bool certified = false;   ///< converged && margin < -min_decay
  int krylov_dim = 0;       ///< size of H
  int team_size = 0;        ///< N from the first convergecast
  int rounds = 0;           ///< rounds from the proposal to the end of the session at this vehicle
  long messages_sent = 0;   ///< by this vehicle in this session
  std::string reason;       ///< why rejected / dropped (empty when committed)
  int retune_refused = 0;   ///< vehicles that refused their re-tuned gain (a global sum, with the votes)
  double retune_scale = 1.0;  ///< this vehicle re-tuned by the proposal: its factor c (1: not re-tuned)
  bool preempted = false;   ///< dropped because a lower-id vehicle proposes at the same step (retry it later)
  double steady_cost_rate = 0.0;   ///< query: 1/2 sum_i (e_si' Q e_si + u_si' R u_si), u_si = K_i e_si:
                                   ///< the rate at which J grows at steady state (a global sum)
  Eigen::VectorXd steady_error;    ///< query: this vehicle's slice of e_s (n)
  /// Transient query (TeamProposal::transient_horizon): max over the team, channels and the grid of
  /// |u_ik(t)| / u_max_ik (0: no vehicle has limits), where (vehicle, channel from 0, t) it is, and the
  /// largest bound of the same ratio for t beyond the horizon (+inf: H not Hurwitz on the Krylov space).
  double transient_peak = 0.0;
  int transient_vehicle = -1;
  int transient_channel = -1;
  double transient_time = 0.0;
  double transient_tail = 0.0;
  /// Transient query answered with every ratio (grid and tail) <= 1.
  bool WithinLimits() const {
    return state == TeamCertState::kAnswered && converged && transient_peak <= 1.0 && transient_tail <= 1.0;
  }
};

class TeamCertNode {
 public:
  /// @throws DesignError on inconsistent dimensions, non-finite entries or an unsorted/duplicate
  /// link list (naming the field and the value).
  explicit TeamCertNode(TeamCertNodeConfig config);

  int id() const { return cfg_.id; }

  /// Starts a session rooted here (this vehicle is the proposer). Returns the first messages.
  /// Ignored (outcome Dropped, reason given) if a session is running or the commit step is past.
  std::vector<TeamCertMessage> Propose(const TeamProposal& proposal, long now_step);

  /// One synchronous round at control step now_step: consumes the delivered messages, returns the
  /// messages to send. Messages of a session never joined here wait until the running one has
  /// ended, then the oldest such session starts; those of sessions joined before are dropped (a late
  /// kTree of an ended session is answered, not joined). A kTree of an older session of another
  /// proposer pre-empts the running one (lower ids first, TeamProposal::barrier_step).
  std::vector<TeamCertMessage> Round(const std::vector<TeamCertMessage>& inbox, long now_step);

  bool Running() const { return outcome_.state == TeamCertState::kRunning; }

  /// Ends the running session here as Dropped with `reason` (the runtime's wall-clock timeout: a
  /// vehicle lost during the session) and returns the abort messages for the links. No-op when idle.
  /// `preempted`: the abort says the session is pre-empted (its proposer retries it later).
  std::vector<TeamCertMessage> Abandon(const std::string& reason, bool preempted = false);

  /// The same-step barrier (TeamProposal::barrier_step): this vehicle has run its FDI of `step` and
  /// proposes at it (`proposing`) or not. Until it is called the first time, every session gets this
  /// vehicle's vote without waiting (no barrier). `now_step` as in Round. Returns the messages to send
  /// (a vote that waited for it, or the abort of a session it pre-empts).
  std::vector<TeamCertMessage> SetStepStatus(long step, bool proposing, long now_step);

  /// The loop in force changed outside a session (this vehicle applied a committed gain, or a
  /// re-design that needs no team certificate). @throws DesignError during a session or on a
  /// loop of the wrong dimensions.
  void SetLoop(const AgentLoop& loop);
  const TeamCertOutcome& outcome() const { return outcome_; }

  /// This vehicle's consensus error at control step `step` (n; a transient query of barrier step
  /// `step` starts from it). @throws DesignError on a wrong size or non-finite entries.
  void SetCurrentError(long step, const Eigen::VectorXd& e);

  /// Vehicles were lost (issue 14): this vehicle's row of the remaining graph replaces its own, from
  /// `rows` (MakeTeamCertConfigs of the graph without them, this vehicle's entry): l_ii, the
  /// in-neighbour weights and the links. A lost vehicle is then no link: no session waits for it
  /// and the tree and the global sums (N among them) are of the remaining team. Loops are kept.
  /// @throws DesignError during a session, for another vehicle's rows or an inconsistent row.
  void SetRows(const TeamCertNodeConfig& rows);

  /// The loop this vehicle applies at `step`: the committed proposal's from its commit step on,
  /// the loop in force before.
  const AgentLoop& LoopAt(long step) const;
  /// The commit step of the last committed proposal here (-1: none since the last SetLoop).
  long CommittedFrom() const { return commit_from_; }

 private:
  static void CheckRows(const TeamCertNodeConfig& c, const std::string& where);
  std::vector<TeamCertMessage> RoundOnce(const std::vector<TeamCertMessage>& inbox, long now_step);
  void Drop(const std::string& reason, std::vector<TeamCertMessage>& out, bool preempted = false);
  void Send(std::vector<TeamCertMessage>& out, int to, TeamCertKind kind, TeamCertPhase phase, int step,
            std::vector<double> data);
  void JoinSession(const TeamCertMessage& tree_msg, long now_step, const std::vector<int>& skip,
                   std::vector<TeamCertMessage>& out);
  void Advance(long now_step, std::vector<TeamCertMessage>& out);
  void StartProduct(std::vector<TeamCertMessage>& out);
  double SteadyStage(const Eigen::VectorXd& e) const;
  void EndStep(int step, double beta, std::vector<TeamCertMessage>& out);
  bool ReducedUp(TeamCertPhase phase, int step, const Eigen::VectorXd& own, std::vector<TeamCertMessage>& out);
  void PredictTransient(const Eigen::MatrixXd& Hd);
  void OnTotal(TeamCertPhase phase, int step, const Eigen::VectorXd& total, long now_step,
               std::vector<TeamCertMessage>& out);

  TeamCertNodeConfig cfg_;
  Eigen::Index n_ = 0;
  AgentLoop committed_;           // the loop applied from commit_from_
  long commit_from_ = -1;         // -1: nothing committed pending/applied
  TeamCertOutcome outcome_;

  // Session state.
  AgentLoop candidate_;           // this vehicle's loop in the proposal (or its loop in force)
  Eigen::MatrixXd D_;             // B_eff K of candidate_
  int parent_ = -1;               // -1 at the root
  std::vector<int> pending_replies_;  // links that have not answered our kTree
  std::vector<int> children_;
  bool tree_ready_ = false;
  int idle_rounds_ = 0;
  std::map<std::pair<int, int>, Eigen::VectorXd> products_;  // (step, from) -> y
  std::map<int, Eigen::VectorXd> seeds_;                      // from -> z (LL)
  std::map<std::pair<int, int>, std::map<int, std::vector<double>>> ups_;  // (phase, step) -> child -> fixed-point limbs
  std::map<std::pair<int, int>, Eigen::VectorXd> own_partial_;       // waiting for the tree / children
  std::vector<Eigen::VectorXd> Q_;  // this vehicle's slices of q_0..q_k
  Eigen::VectorXd w_;               // slice of the current w
  Eigen::VectorXd z_;               // seed
  Eigen::MatrixXd H_;               // (max_steps + 1) x max_steps
  int step_ = -1;                   // Arnoldi step in progress (-1: before the norm phase)
  int max_steps_ = 0;
  int bound_ = 0;                   // the dimension bound N n (LF), (N - 1) n (LL)
  double s1_ = 0.0, norm_max_ = 0.0;
  bool seeded_ = false;
  bool query_ = false;              // steady-error query (proposal.residual given)
  bool transient_ = false;          // transient query (proposal.transient_horizon > 0)
  double horizon_ = 0.0, grid_dt_ = 0.0;
  Eigen::VectorXd offset_e_, offset_u_;  // transient: e_s slice and ubar (zero when none)
  Eigen::VectorXd peak_;            // transient: [ratio, -vehicle, channel, t, tail] of this vehicle
  long error_step_ = -1;            // SetCurrentError
  Eigen::VectorXd error_;
  std::map<long, Eigen::VectorXd> steady_slices_;  // answered steady queries: session -> e_s slice (last few)
  bool trial_ = false;              // TeamProposal::trial: answer the margin, commit nothing
  Eigen::VectorXd rhs_;             // query: b_i = l_{i,proposer} Pi
  Eigen::VectorXd x_;               // query: slice of M^-1 b
  double norm0_ = 0.0;              // |b| (query) or |v_0|
  bool voted_ = false;
  bool retune_refused_ = false;     // this vehicle refuses its re-tuned gain (TeamProposal::retune)
  std::vector<TeamCertMessage> deferred_;  // messages of sessions never joined here, kept while one runs
  std::set<long> joined_;           // every session this vehicle has joined (never joined twice)
  long barrier_ = -1;               // the running session's barrier step (-1: none)
  long ready_step_ = std::numeric_limits<long>::max();  // SetStepStatus: the last step declared
  long proposing_step_ = -1;        // SetStepStatus: the step this vehicle proposes at (-1: none)
};

/// Node configurations of every follower (LF) / agent (LL) of `graph` from their own rows
/// (LocalRowsOf): l_ii, in-neighbour weights, links = in- and out-neighbours.
/// @param loops one per FollowerIds(graph), same order. @throws DesignError on a count mismatch.
std::vector<TeamCertNodeConfig> MakeTeamCertConfigs(const Eigen::Ref<const Eigen::MatrixXd>& A, const Graph& graph,
                                                    const std::vector<AgentLoop>& loops,
                                                    const TeamCertOptions& options = {});

/// The team in one process: delivers each round's messages in the next round (lossless, in
/// order), with optional faults for tests. Counts rounds and messages.
class TeamCertNetwork {
 public:
  explicit TeamCertNetwork(const std::vector<TeamCertNodeConfig>& configs);

  TeamCertNode& node(int id);
  const TeamCertNode& node(int id) const;
  const std::vector<int>& ids() const { return ids_; }

  /// From `round` on, vehicle `id` neither runs nor receives (a vehicle lost mid-session).
  void LoseVehicle(int id, int round) { lost_[id] = round; }

  struct Run {
    int rounds = 0;
    long messages = 0;
    long doubles = 0;  ///< payload sent, in doubles
  };
  /// Proposal at its proposer, then rounds until no node is running (or max_rounds). The step
  /// advances by one every rounds_per_step rounds (0: never), starting at now_step.
  Run Certify(const TeamProposal& proposal, long now_step, int rounds_per_step = 0, int max_rounds = 100000);

 private:
  std::vector<int> ids_;
  std::map<int, TeamCertNode> nodes_;
  std::map<int, int> lost_;
  int round_ = 0;
};

/// Bounded search for a team-certified gain of one vehicle (issue 14 item 2): pattern search over
/// the entries of the rows `rows` of K (others fixed, e.g. zero rows of lost channels), each entry
/// within [-bound, bound], minimising the team margin given by `certify` (in the agent: one
/// distributed round per evaluation). Starts from every given start gain (best first), polls
/// +-step along each coordinate, halves the step when no poll improves, stops when the step falls
/// below min_step or max_evaluations is used. Deterministic.
struct TeamGainSearchOptions {
  double bound = 0.0;         ///< > 0 required: |K_ab| <= bound on the searched rows
  double initial_step = 0.0;  ///< 0: bound / 4
  double min_step = 1e-3;
  int max_evaluations = 400;
  double target_margin = -std::numeric_limits<double>::infinity();  ///< stop once reached
};
struct TeamGainSearchResult {
  Eigen::MatrixXd K;          ///< best gain found
  double margin = 0.0;        ///< its team margin (+inf if none converged)
  bool certified = false;     ///< margin < -min_decay of the certificate
  int evaluations = 0;
  std::string message;
};
/// @param certify K -> certificate of the team with this vehicle on K. @throws DesignError on an
/// empty start list, a row outside K, or bound <= 0.
TeamGainSearchResult SearchTeamGain(const std::function<Certificate(const Eigen::MatrixXd&)>& certify,
                                    const std::vector<Eigen::MatrixXd>& starts, const std::vector<int>& rows,
                                    const TeamGainSearchOptions& options);

/// Cooperative re-tuning (issue 14 item 2): when the proposer's own rows cannot reach a team-certified
/// gain, its neighbours re-tune too. Deterministic: first SearchTeamGain over the own rows alone
/// (scale 1: the neighbours keep their gains; the same evaluations as SearchTeamGain); if that finds
/// no certified gain, for each scale c of `scales` in the given order the same search again, with
/// every re-tuned neighbour on c times its gain in force (TeamProposal::retune) and the own rows
/// starting from the best gain so far, `per_scale_evaluations` certificates each. Stops at the first
/// stage whose best gain is certified (the own rows reaching target_margin end a stage early). The
/// result is the first certified stage's, or the best margin of all if none is.
/// `certify(K, c)`: the team certificate with this vehicle on K and the neighbours scaled by c (c = 1:
/// not re-tuned); a neighbour refusing its re-tuned gain makes it uncertified (+inf).
struct CooperativeSearchOptions {
  TeamGainSearchOptions own;                  ///< the own-rows search (stage c = 1) and every stage's bound
  std::vector<double> scales = {1.5, 2.0, 3.0};  ///< each finite and > 0, != 1
  int per_scale_evaluations = 30;             ///< >= 1
};
struct CooperativeSearchResult {
  TeamGainSearchResult search;  ///< the chosen stage's result (K, margin, certified); evaluations: all stages'
  double scale = 1.0;           ///< the neighbours' factor of the chosen stage (1: own rows only)
  int stages = 1;               ///< stages run
};
/// @throws DesignError on a bad scale or per_scale_evaluations < 1, and as SearchTeamGain.
CooperativeSearchResult SearchCooperativeGain(const std::function<Certificate(const Eigen::MatrixXd&, double)>& certify,
                                              const std::vector<Eigen::MatrixXd>& starts, const std::vector<int>& rows,
                                              const CooperativeSearchOptions& options);

/// Stuck compensation that minimises the team's predicted steady cost (issue 14 item 3).
/// With Pi(u) = Bu u + c (Bu = B_S Gamma_hat_S on the usable channels, n x s; c = sum_k b^k u_hat^k
/// of the stuck channels), e_s is affine in u, so the steady cost rate f(u) (TeamCertOutcome::
/// steady_cost_rate) is a convex quadratic, identified exactly from 1 + 2s + s(s-1)/2 team queries
/// (at 0, +-e_k, e_k + e_l); its minimiser over the box |u_k| <= bound (projected coordinate
/// descent) is queried too, and the candidate with the smallest queried f among {0 (no
/// compensation), the given candidates clipped to the box (e.g. the thesis' B-2 l1 solution), the
/// minimiser} is returned, so the result is never worse than no compensation. `steady_rate` maps u
/// (s) to f (in the agent: one query round; +inf if it did not converge).
/// @throws DesignError on s = 0, bound <= 0 or a candidate of another size.
struct StuckChoice {
  Eigen::VectorXd u;              ///< s, the chosen compensation on the usable channels
  double steady_rate = 0.0;       ///< its steady cost rate
  double steady_rate_none = 0.0;  ///< without compensation (u = 0)
  std::string chosen;             ///< "none" | "candidate k" | "minimiser"
  int queries = 0;
};
StuckChoice ChooseStuckCompensation(const std::function<double(const Eigen::VectorXd&)>& steady_rate, int s,
                                    const std::vector<Eigen::VectorXd>& candidates, double bound);

}  // namespace fdir::supervisor_free
