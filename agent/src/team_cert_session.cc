#include "fdir/agent/team_cert_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "fdir/scenario/graph_checks.h"
#include "fdir/transport/topics.h"
#include "supervisor_free/graph.h"

namespace fdir::agent {
namespace {

namespace sf = supervisor_free;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// The bounded search (docs/design/team_certificate.md): it stops at the first gain whose team margin
// reaches kSearchTarget (a decay rate of 0.1 /s: a time constant of 10 s, a tenth of the reference's
// legs), or after kSearchEvaluations team certificates, keeping the best.
constexpr double kSearchTarget = -0.1;
constexpr int kSearchEvaluations = 60;
// Cooperative stages (the links re-tuned x1.5, 2, 3): this many team certificates each.
constexpr int kRetuneEvaluations = 30;
constexpr int kMaxMessageDoubles = 1 << 20;  // a longer message is malformed (N = 64, n = 12 needs < 2^14)
// Same-step proposals: a pre-empted proposal is retried once no session has run here for this long;
// the session ids of one decision (counter below 1024, see NextId) bound the retries.
constexpr auto kRetryQuiet = 50ms;
constexpr long kMaxSessions = 1000;
// TeamCertChunk::to of a message for every link of the sender (its topic is read by its links only):
// a product and a total sent down the tree carry the same data to several links, so they go once
// (Send), not once per link; a vehicle that is not the sender's child ignores a total (not its parent).
constexpr int32_t kEveryLink = -1;
// Actuator limits (docs/design/team_certificate.md §7): the transient query's horizon (the grid is the
// control period; a Lyapunov bound covers every t beyond it), and the factors tried on a certified gain
// whose predicted command exceeds the limits, in this order (each team-certified by a trial first).
constexpr double kTransientHorizon = 60.0;
constexpr double kLimitScales[] = {1.0, 0.8, 0.64, 0.5, 0.4, 0.32, 0.25};

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::string Fixed(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.4f", x);
  return buf;
}

bool ValidKind(int32_t k) { return k >= 0 && k <= static_cast<int32_t>(sf::TeamCertKind::kAbort); }
bool ValidPhase(int32_t p) { return p >= 0 && p <= static_cast<int32_t>(sf::TeamCertPhase::kOrth3); }

}  // namespace

bool TeamCertSession::AppliesTo(const scenario::Scenario& scenario) {
  if (scenario.design.method != "ch3_cost" || scenario.topology.Switching() ||
      scenario.timing.mode != scenario::TimeMode::kLockstep)
    return false;
  const std::vector<int> followers = scenario.FollowerIds();
  if (followers.empty()) return false;
  const scenario::Model& first = scenario.ModelOf(followers.front());
  for (int id : followers) {
    const scenario::Model& m = scenario.ModelOf(id);
    if (m.A != first.A || m.B != first.B) return false;  // MakeTeamCertConfigs: one A for the team
  }
  return true;
}

TeamCertSession::TeamCertSession(const scenario::Scenario& scenario, int vehicle_id, transport::Participant* participant,
                                 const sf::AgentLoop& loop, const Eigen::MatrixXd& K_healthy)
    : id_(vehicle_id),
      timeout_(std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::duration<double>(scenario.timing.lost_timeout / 2.0))),
      A_(scenario.ModelOf(vehicle_id).A),
      design_(scenario.design.team_certificate),
      period_(scenario.timing.control_period),
      participant_(participant) {
  const sf::Graph graph = scenario::GraphOf(scenario);
  const std::vector<int> followers = sf::FollowerIds(graph);
  // Every vehicle's row of the team matrix is its own: MakeTeamCertConfigs builds each from its
  // LocalRowsOf; this vehicle keeps its own only (the others' loops here are placeholders).
  sf::TeamCertOptions options;
  options.timeout_rounds = std::numeric_limits<int>::max();  // the wall clock times a session out (Service)
  options.min_decay = design_.min_decay;
  const std::vector<sf::AgentLoop> loops(followers.size(), loop);
  for (sf::TeamCertNodeConfig& c : sf::MakeTeamCertConfigs(A_, graph, loops, options))
    if (c.id == vehicle_id) {
      c.retune_bound = K_healthy.size() ? design_.retune_limit * K_healthy.cwiseAbs().maxCoeff() : 0.0;
      // The weights of J: a steady-error query's cost rate is the rate at which J grows at steady state.
      c.Q = scenario.design.Q;
      c.R = scenario.design.R;
      c.u_max = scenario.ModelOf(vehicle_id).u_max;
      links_ = c.links;
      node_ = std::make_unique<sf::TeamCertNode>(std::move(c));
    }
  for (int f : followers) limits_ = limits_ || scenario.ModelOf(f).u_max.size() > 0;
  if (!node_) throw std::invalid_argument("TeamCertSession: vehicle " + std::to_string(vehicle_id) + " is not a follower");
  writer_ = participant_->CreateWriter<transport::TeamCertChunk>(transport::TeamCertTopic(id_));
  for (int j : links_) readers_[j] = participant_->CreateReader<transport::TeamCertChunk>(transport::TeamCertTopic(j));
  last_heard_ = Clock::now();
}

bool TeamCertSession::Matched(uint64_t lost) const {
  int live = 0;
  for (int j : links_)
    if (!(lost & (uint64_t{1} << j))) ++live;
  if (writer_->MatchedReaders() < live) return false;
  for (const auto& [j, reader] : readers_)
    if (!(lost & (uint64_t{1} << j)) && reader->MatchedWriters() < 1) return false;
  return true;
}

std::vector<sf::TeamCertMessage> TeamCertSession::TakeInbox() {
  std::vector<sf::TeamCertMessage> inbox;
  transport::TeamCertChunk c;
  for (auto& [j, reader] : readers_) {
    while (reader->Take(&c)) {
      if (c.to != id_ && c.to != kEveryLink) continue;  // to another link of j
      if (c.vehicle != j || c.length < 0 || c.length > kMaxMessageDoubles || c.count < 0 ||
          c.count > transport::kTeamCertChunkDoubles || c.offset < 0 || c.offset + c.count > c.length ||
          !ValidKind(c.kind) || !ValidPhase(c.phase)) {
        spdlog::warn("vehicle {}: malformed team-certificate chunk on the topic of vehicle {} (vehicle {}, kind {}, phase {}, "
                     "length {}, offset {}, count {}); dropped",
                     id_, j, c.vehicle, c.kind, c.phase, c.length, c.offset, c.count);
        partial_.erase(j);
        continue;
      }
      sf::TeamCertMessage& m = partial_[j];
      if (c.offset == 0) {
        m = sf::TeamCertMessage{};
        m.session = c.session;
        m.from = c.vehicle;
        m.to = id_;
        m.kind = static_cast<sf::TeamCertKind>(c.kind);
        m.phase = static_cast<sf::TeamCertPhase>(c.phase);
        m.step = c.step;
        m.commit_step = c.commit_step;
        m.proposer = c.proposer;
        m.data.reserve(static_cast<size_t>(c.length));
      } else if (static_cast<int32_t>(m.data.size()) != c.offset || m.session != c.session) {
        spdlog::warn("vehicle {}: team-certificate chunk of vehicle {} out of order (offset {}, have {}); message dropped", id_,
                     j, c.offset, m.data.size());
        partial_.erase(j);
        continue;
      }
      m.data.insert(m.data.end(), c.data.begin(), c.data.begin() + c.count);
      if (static_cast<int32_t>(m.data.size()) == c.length) {
        inbox.push_back(std::move(m));
        partial_.erase(j);
      }
    }
  }
  return inbox;
}

void TeamCertSession::Send(const std::vector<sf::TeamCertMessage>& messages) {
  for (size_t k = 0; k < messages.size(); ++k) {
    const sf::TeamCertMessage& m = messages[k];
    // The node sends a product to every link and a total to every child, one after the other with the
    // same data: one sample for all of them (kEveryLink).
    bool every = false;
    if (m.kind == sf::TeamCertKind::kProduct || m.kind == sf::TeamCertKind::kDown) {
      auto same = [&](const sf::TeamCertMessage& o) {
        return o.kind == m.kind && o.session == m.session && o.phase == m.phase && o.step == m.step &&
               o.commit_step == m.commit_step && o.proposer == m.proposer && o.data == m.data;
      };
      while (k + 1 < messages.size() && same(messages[k + 1])) {
        every = true;
        ++k;
      }
    }
    transport::TeamCertChunk c;
    c.vehicle = id_;
    c.to = every ? kEveryLink : m.to;
    c.session = m.session;
    c.kind = static_cast<int32_t>(m.kind);
    c.phase = static_cast<int32_t>(m.phase);
    c.step = m.step;
    c.commit_step = m.commit_step;
    c.proposer = m.proposer;
    c.length = static_cast<int32_t>(m.data.size());
    size_t offset = 0;
    do {  // an empty message is one chunk of no doubles
      const size_t count = std::min<size_t>(transport::kTeamCertChunkDoubles, m.data.size() - offset);
      c.seq = seq_++;
      c.offset = static_cast<int32_t>(offset);
      c.count = static_cast<int32_t>(count);
      std::copy(m.data.begin() + static_cast<long>(offset), m.data.begin() + static_cast<long>(offset + count), c.data.begin());
      writer_->Write(c);
      ++timing_.chunks_sent;
      offset += count;
    } while (offset < m.data.size());
  }
}

void TeamCertSession::Service(long now_step, const sf::AgentLoop& loop) {
  std::vector<sf::TeamCertMessage> inbox = TakeInbox();
  if (inbox.empty() && !node_->Running()) return;
  const auto now = Clock::now();
  if (!inbox.empty()) last_heard_ = now;
  // A session this vehicle joins now starts from its loop in force; a commit not yet applied stays.
  if (!node_->Running() && node_->CommittedFrom() < 0) node_->SetLoop(loop);
  const auto before = node_->outcome();
  Send(node_->Round(inbox, now_step));
  if (node_->Running() && now - last_heard_ > timeout_)
    Send(node_->Abandon("silent " + std::to_string(Ms(timeout_)).substr(0, 6) + " ms: vehicle lost"));
  const sf::TeamCertOutcome& o = node_->outcome();
  if (!node_->Running() && (before.state == sf::TeamCertState::kRunning || before.session != o.session) &&
      o.state != sf::TeamCertState::kAnswered)
    spdlog::info("vehicle {}: team certificate of vehicle {}'s proposal {} for step {}: {} (margin {:.5f}){}{}", id_, o.proposer,
                 o.session, o.commit_step, sf::ToString(o.state), o.margin, o.reason.empty() ? "" : ": ", o.reason);
}

bool TeamCertSession::Holds(long step) const {
  const sf::TeamCertOutcome& o = node_->outcome();
  return node_->Running() && o.retune_scale != 1.0 && o.commit_step <= step;
}

std::optional<sf::AgentLoop> TeamCertSession::TakeCommitted(long step, const sf::AgentLoop& in_force) {
  if (node_->Running() || node_->CommittedFrom() < 0 || node_->CommittedFrom() > step) return std::nullopt;
  const sf::AgentLoop loop = node_->LoopAt(step);
  node_->SetLoop(loop);  // applied: the loop in force from now on
  if (loop.K == in_force.K && loop.B_eff == in_force.B_eff) return std::nullopt;
  return loop;
}

void TeamCertSession::OnVehiclesLost(const sf::Graph& remaining, const std::vector<int>& lost) {
  std::string names;
  for (int v : lost) names += fmt::format(" {}", v);
  if (node_->Running()) Send(node_->Abandon("vehicle(s)" + names + " lost"));
  const std::vector<int> followers = sf::FollowerIds(remaining);
  if (!std::binary_search(followers.begin(), followers.end(), id_)) return;
  const std::vector<sf::AgentLoop> loops(followers.size(), node_->LoopAt(0));
  for (const sf::TeamCertNodeConfig& c : sf::MakeTeamCertConfigs(A_, remaining, loops))
    if (c.id == id_) {
      node_->SetRows(c);
      links_ = c.links;
    }
  for (int v : lost) {
    readers_.erase(v);
    partial_.erase(v);
  }
  std::string now;
  for (int l : links_) now += fmt::format(" {}", l);
  spdlog::info("vehicle {}: team certificate links now{} (vehicle(s){} lost)", id_, now.empty() ? " none" : now, names);
}

long TeamCertSession::NextId(long step) { return ((step + 1) * 64 + id_) * 1024 + counter_++; }

void TeamCertSession::StepReady(long step) {
  if (declared_ < step) {
    declared_ = step;
    Send(node_->SetStepStatus(step, false, step - 1));
  }
}

void TeamCertSession::AwaitIdle(long id, long now_step, const std::function<void()>& tick) {
  // A session of another vehicle still running here: an older one (a lower id of this step, or an
  // earlier step) ends with its decision or times out; a newer one (a higher id proposing at this
  // step too) is pre-empted: the lower id goes first (docs/design/team_certificate.md §4).
  while (node_->Running()) {
    if (node_->outcome().session > id) {
      Send(node_->Abandon("pre-empted by vehicle " + std::to_string(id_) + "'s proposal (lower id first)", true));
      break;
    }
    tick();
    participant_->WaitForData(1ms);
    Service(now_step, node_->LoopAt(now_step));
  }
}

sf::TeamCertOutcome TeamCertSession::RunSession(const sf::TeamProposal& proposal_in, long now_step,
                                                const std::function<void()>& keep_alive) {
  const auto start = Clock::now();
  auto next_keep_alive = start;
  auto tick = [&] {
    if (Clock::now() >= next_keep_alive) {
      keep_alive();
      next_keep_alive = Clock::now() + 100ms;
    }
  };
  sf::TeamProposal proposal = proposal_in;
  bool given_up = false;
  std::optional<Clock::time_point> first_drop;  // the first drop of this proposal for a member's silence
  for (;;) {
    AwaitIdle(proposal.id, now_step, tick);
    last_heard_ = Clock::now();
    Send(node_->Propose(proposal, now_step));
    // Runs until it ends here, or until the node dropped it for an older session of a lower id.
    while (node_->Running() && node_->outcome().session == proposal.id) {
      tick();
      participant_->WaitForData(1ms);
      std::vector<sf::TeamCertMessage> inbox = TakeInbox();
      const auto now = Clock::now();
      if (!inbox.empty()) last_heard_ = now;
      Send(node_->Round(inbox, now_step));
      if (node_->Running() && now - last_heard_ > timeout_)
        Send(node_->Abandon("silent " + std::to_string(Ms(timeout_)).substr(0, 6) + " ms: vehicle lost"));
    }
    const bool preempted = node_->outcome().session != proposal.id || node_->outcome().preempted;
    if (!preempted) {
      // Dropped for a member's silence (or another vehicle's abort for it): the member may be a
      // restarting agent (docs/design/restart.md §5). Nothing was applied anywhere and the plant holds
      // the step, so the same proposal runs again, with a new id, until lost_timeout has passed since the
      // first drop (a restart must complete within it): a member back by then gives the decision the
      // undisturbed team gives, whatever the moment of the death inside the session.
      const sf::TeamCertOutcome& o = node_->outcome();
      if (o.state != sf::TeamCertState::kDropped || counter_ >= kMaxSessions) break;
      const auto now = Clock::now();
      if (!first_drop) first_drop = now;
      if (now - *first_drop >= 2 * timeout_) break;
      ++reruns_;
      spdlog::warn("vehicle {}: team-certificate session {} dropped ({}); running the same proposal again (a member may "
                   "be restarting; {:.0f} ms left)", id_, proposal.id, o.reason, Ms(2 * timeout_ - (now - *first_drop)));
      proposal.id = NextId(proposal.barrier_step);
      continue;
    }
    // Pre-empted: a lower-id vehicle proposes at this step. Take part in its sessions; retry once none
    // has run here for kRetryQuiet (its sessions follow one another closely), with a new id.
    ++preemptions_;
    if (counter_ >= kMaxSessions) {
      given_up = true;
      break;
    }
    auto quiet_since = Clock::now();
    while (Clock::now() - quiet_since < kRetryQuiet) {
      tick();
      participant_->WaitForData(1ms);
      Service(now_step, node_->LoopAt(now_step));
      if (node_->Running()) quiet_since = Clock::now();
    }
    proposal.id = NextId(proposal.barrier_step);
  }
  const double ms = Ms(Clock::now() - start);
  ++timing_.sessions;
  timing_.wall_ms_total += ms;
  timing_.wall_ms_max = std::max(timing_.wall_ms_max, ms);
  timing_.messages_total += node_->outcome().messages_sent;
  if (given_up) {  // the node may run another vehicle's session now: this proposal's outcome is its own
    sf::TeamCertOutcome o;
    o.state = sf::TeamCertState::kDropped;
    o.session = proposal.id;
    o.proposer = id_;
    o.commit_step = proposal.commit_step;
    o.reason = "pre-empted " + std::to_string(kMaxSessions) + " times at this step: given up";
    return o;
  }
  return node_->outcome();
}

TeamDecision TeamCertSession::Decide(long step, const sf::AgentLoop& in_force, const sf::ReconfigurationResult& local,
                                     const Eigen::MatrixXd& K_healthy, const std::function<void()>& keep_alive) {
  const auto start = Clock::now();
  const long messages_before = timing_.messages_total;
  const long reruns_before = reruns_;
  TeamDecision d;
  d.adopted = local;
  d.commit_step = step;
  d.margin = std::numeric_limits<double>::quiet_NaN();
  auto finish = [&]() -> TeamDecision {
    d.wall_ms = Ms(Clock::now() - start);
    d.messages = timing_.messages_total - messages_before;
    d.reruns = static_cast<int>(reruns_ - reruns_before);
    if (d.reruns > 0)  // first: a long reason loses its middle, its end says what is in force
      d.reason = std::to_string(d.reruns) + " rerun(s) for a silent member; " + d.reason;
    return d;
  };
  if (local.status != sf::DesignStatus::kCertified) {
    d.code = transport::kTeamNone;
    d.reason = "no locally certified gain (" + local.message.substr(0, 100) + "): gain in force kept";
    return finish();
  }
  // The same-step barrier: this vehicle proposes at `step` (a higher id's session of this step is
  // pre-empted, a lower id's goes first); declared not proposing again once decided.
  counter_ = 0;
  declared_ = step;
  Send(node_->SetStepStatus(step, true, step - 1));
  struct Declare {
    TeamCertSession* self;
    long step;
    ~Declare() { self->Send(self->node_->SetStepStatus(step, false, step - 1)); }
  } declare{this, step};
  {
    auto next_keep_alive = Clock::now();
    AwaitIdle(((step + 1) * 64 + id_) * 1024, step - 1, [&] {
      if (Clock::now() >= next_keep_alive) {
        keep_alive();
        next_keep_alive = Clock::now() + 100ms;
      }
    });
  }
  node_->SetLoop(in_force);
  bool dropped = false;
  std::string drop_reason;
  // One session; commit at `step` (Command(step) is the first to use the gain), now = step - 1:
  // the plant has integrated up to step - 1 and cannot go further without this vehicle's command.
  // Every session of this decision: the proposer's loop with K (neighbours re-tuned by `retune`), and
  // the first drop's reason kept for the summary.
  auto proposal = [&](const Eigen::MatrixXd& K, const std::map<int, double>& retune, long commit) {
    sf::TeamProposal p;
    p.id = NextId(step);
    p.proposer = id_;
    p.barrier_step = step;
    p.commit_step = commit;
    p.loops = {{id_, sf::AgentLoop{local.B_eff, K}}};
    p.retune = retune;
    return p;
  };
  auto run = [&](const sf::TeamProposal& p) {
    const sf::TeamCertOutcome o = RunSession(p, step - 1, keep_alive);
    if (o.state == sf::TeamCertState::kDropped && !dropped) {
      dropped = true;
      drop_reason = o.reason;
    }
    return o;
  };
  auto certify = [&](const Eigen::MatrixXd& K, bool trial, const std::map<int, double>& retune = {}, long commit = -1) {
    sf::TeamProposal p = proposal(K, retune, commit >= 0 ? commit : step);
    p.trial = trial;
    ++d.evaluations;
    return run(p);
  };
  // Stuck channels (issue 14 item 3): the team's predicted steady cost rate with the design's ubar and
  // without it, for the gain K to commit (neighbours re-tuned by `retune`), and the choice. A query
  // commits nothing; its answer is the same figure at every vehicle.
  const bool stuck = local.stuck_method != sf::StuckMethod::kNone && local.ubar.size() == local.B_eff.cols();
  auto choose_stuck = [&](const Eigen::MatrixXd& K, const std::map<int, double>& retune, long commit) {
    const Eigen::VectorXd pi_design = local.Pi;
    const Eigen::VectorXd pi_none = local.Pi - local.B_eff * local.ubar;  // c = sum_k b^k u_hat^k
    long ids[2] = {-1, -1};  // the two queries' sessions (a transient query settles to the chosen one's e_s)
    auto rate = [&](const Eigen::VectorXd& pi) {
      sf::TeamProposal p = proposal(K, retune, commit);
      ids[d.stuck.queries] = p.id;
      p.residual = pi;
      ++d.stuck.queries;
      const sf::TeamCertOutcome o = run(p);
      return o.state == sf::TeamCertState::kAnswered && o.converged && std::isfinite(o.steady_cost_rate)
                 ? o.steady_cost_rate
                 : std::numeric_limits<double>::quiet_NaN();
    };
    d.stuck = StuckFigures{};
    d.stuck.compensated = rate(pi_design);
    d.stuck.uncompensated = rate(pi_none);
    using Policy = scenario::TeamCertificateDesign::StuckCompensation;
    // kChoose: no compensation only when the team answered both and predicts strictly less without it;
    // otherwise the design's ubar (the thesis' choice) stays.
    const bool none = design_.stuck_compensation == Policy::kNever ||
                      (design_.stuck_compensation == Policy::kChoose && std::isfinite(d.stuck.compensated) &&
                       std::isfinite(d.stuck.uncompensated) && d.stuck.uncompensated < d.stuck.compensated);
    d.stuck.choice = none ? transport::kStuckUncompensated : transport::kStuckCompensated;
    if (none) {
      d.adopted.ubar.setZero();
      d.adopted.Pi = pi_none;
    }
    spdlog::info("vehicle {}: stuck compensation: predicted steady cost rate {:.6g} with the design's ubar, {:.6g} without "
                 "({} queries); in force: {}", id_, d.stuck.compensated, d.stuck.uncompensated, d.stuck.queries,
                 none ? "none" : "the design's ubar");
    const long chosen = ids[none ? 1 : 0];
    return (none ? std::isfinite(d.stuck.uncompensated) : std::isfinite(d.stuck.compensated)) ? chosen : -1L;
  };
  // Actuator limits (docs/design/team_certificate.md §7): the team predicts every vehicle's command from
  // this step's errors with K (and the neighbours re-tuned by `retune`) in force, settling to the chosen
  // stuck compensation's steady error; the proposer adds its constant ubar.
  auto transient = [&](const Eigen::MatrixXd& K, const std::map<int, double>& retune, long commit, long steady) {
    sf::TeamProposal p = proposal(K, retune, commit);
    p.transient_horizon = kTransientHorizon;
    p.transient_dt = period_;
    p.steady_session = steady;
    if (d.adopted.ubar.size() == local.B_eff.cols()) p.offset_u = d.adopted.ubar;
    ++d.transient_queries;
    return run(p);
  };
  auto peak_text = [](const sf::TeamCertOutcome& o) {
    if (!(o.state == sf::TeamCertState::kAnswered && o.converged)) return std::string("no prediction");
    return fmt::format("|u|/u_max {:.2f} (v{} ch{} t={:.1f}s), tail {:.2f}", o.transient_peak, o.transient_vehicle,
                       o.transient_channel + 1, o.transient_time, o.transient_tail);
  };
  // The certified gain K0 (team margin margin0), else K0 scaled by kLimitScales (each certified by a
  // trial first), whose predicted command fits the limits is committed; none: refused, gain kept.
  auto fit_limits = [&](const Eigen::MatrixXd& K0, const std::map<int, double>& retune, long commit, double margin0,
                        int32_t code, const std::string& what) {
    sf::TeamCertOutcome best;  // the smallest predicted peak (reported when refused)
    best.transient_peak = std::numeric_limits<double>::infinity();
    double best_scale = 1.0;
    int uncertified = 0;
    for (double c : kLimitScales) {
      const Eigen::MatrixXd K = c * K0;
      double margin = margin0;
      if (c != 1.0) {
        const sf::TeamCertOutcome t = certify(K, true, retune, commit);
        if (dropped) break;
        if (!(t.state == sf::TeamCertState::kAnswered && t.converged && t.margin < -design_.min_decay)) {
          ++uncertified;
          continue;
        }
        margin = t.margin;
      }
      d.adopted.ubar = local.ubar;
      d.adopted.Pi = local.Pi;
      const long steady = stuck ? choose_stuck(K, retune, commit) : -1L;
      if (dropped) break;
      const sf::TeamCertOutcome tr = transient(K, retune, commit, steady);
      if (dropped) break;
      const double worst = tr.state == sf::TeamCertState::kAnswered && tr.converged
                               ? std::max(tr.transient_peak, tr.transient_tail)
                               : std::numeric_limits<double>::infinity();
      spdlog::info("vehicle {}: actuator limits: gain x{:.2f} (team margin {:+.4f}): predicted {}", id_, c, margin,
                   peak_text(tr));
      if (worst < std::max(best.transient_peak, best.transient_tail) || !std::isfinite(best.transient_peak)) {
        best = tr;
        best_scale = c;
      }
      if (!tr.WithinLimits()) continue;
      const sf::TeamCertOutcome fin = certify(K, false, retune, commit);
      d.peak_ratio = tr.transient_peak;
      d.tail_ratio = tr.transient_tail;
      d.limit_scale = c;
      if (fin.state != sf::TeamCertState::kCommitted) break;
      d.code = c != 1.0 && code == transport::kTeamCommitted ? transport::kTeamSearched : code;
      d.margin = fin.margin;
      d.commit_step = commit;
      d.adopted.status = sf::DesignStatus::kCertified;
      d.adopted.K = K;
      d.adopted.certificate.margin = fin.margin;
      d.adopted.certificate.certified = true;
      d.reason = what + (c != 1.0 ? fmt::format("; x{:.2f} for the limits", c) : std::string("; within the limits")) +
                 ": " + peak_text(tr) + fmt::format(", margin {:+.4f}, committed at step {}", fin.margin, commit);
      return finish();
    }
    // Nothing fits (or a session was dropped): the gain in force and its compensation stay.
    d.stuck = StuckFigures{};
    d.adopted.ubar = local.ubar;
    d.adopted.Pi = local.Pi;
    d.adopted.status = sf::DesignStatus::kUncertified;
    d.retune_scale = 1.0;
    d.retuned.clear();
    d.commit_step = step;
    if (dropped) {
      d.code = transport::kTeamDropped;
      d.reason = what + "; dropped (" + drop_reason + "): gain in force kept";
      return finish();
    }
    d.code = transport::kTeamRejected;
    d.peak_ratio = best.transient_peak;
    d.tail_ratio = best.transient_tail;
    d.limit_scale = best_scale;
    d.reason = what + "; refused for the limits: best x" + fmt::format("{:.2f}", best_scale) + " predicts " +
               peak_text(best) + (uncertified ? fmt::format(" ({} smaller uncertified)", uncertified) : std::string()) +
               ": gain in force kept";
    return finish();
  };
  // With limits the first certificate is a trial: nothing is committed before the transient query.
  const sf::TeamCertOutcome first = certify(local.K, limits_);
  if (limits_ && first.state == sf::TeamCertState::kAnswered && first.converged && first.margin < -design_.min_decay)
    return fit_limits(local.K, {}, step, first.margin, transport::kTeamCommitted,
                      "local re-design team-certified (" + Fixed(first.margin) + ")");
  if (first.state == sf::TeamCertState::kCommitted) {
    d.code = transport::kTeamCommitted;
    d.margin = first.margin;
    d.reason = "local re-design team-certified (team margin " + Fixed(first.margin) + "), committed at step " +
               std::to_string(step);
    // Only this vehicle's loop changed, and Command(step) is not sent yet: the queries after the commit.
    if (stuck) choose_stuck(local.K, {}, step);
    return finish();
  }
  d.adopted.status = sf::DesignStatus::kUncertified;  // from here on nothing is applied unless committed
  if (dropped) {
    d.code = transport::kTeamDropped;
    d.reason = "proposal dropped (" + drop_reason + "): gain in force kept";
    return finish();
  }
  // Rejected: bounded search over the usable channels' rows (zero rows stay zero); if the own rows
  // cannot reach a certified gain, the links re-tune too (SearchCooperativeGain: deterministic).
  std::vector<int> rows;
  Eigen::MatrixXd Kh = K_healthy;
  for (Eigen::Index k = 0; k < local.B_eff.cols(); ++k)
    if (local.B_eff.col(k).norm() == 0) Kh.row(k).setZero(); else rows.push_back(static_cast<int>(k));
  sf::CooperativeSearchOptions so;
  so.own.bound = design_.gain_bound.value_or(K_healthy.cwiseAbs().maxCoeff());
  so.own.max_evaluations = kSearchEvaluations;
  so.own.target_margin = std::min(kSearchTarget, -design_.min_decay);
  so.per_scale_evaluations = kRetuneEvaluations;
  if (links_.empty()) so.scales.clear();
  const std::string rejected = "local re-design rejected (team margin " +
                               (first.converged ? Fixed(first.margin) : std::string("not converged")) + ")";
  sf::CooperativeSearchResult found;
  found.search.margin = std::numeric_limits<double>::infinity();
  spdlog::info("vehicle {}: {}; searching a team-stable gain (|K| <= {:.4f}, at most {} team certificates, then with links "
               "re-tuned)", id_, rejected, so.own.bound, so.own.max_evaluations);
  auto retune_of = [&](double scale) {
    std::map<int, double> r;
    if (scale != 1.0)
      for (int j : links_) r[j] = scale;
    return r;
  };
  if (!rows.empty()) {
    found = sf::SearchCooperativeGain(
        [&](const Eigen::MatrixXd& K, double scale) {
          sf::Certificate c;
          c.margin = std::numeric_limits<double>::infinity();
          if (dropped) return c;  // a dropped trial ends the search: the gain in force is kept
          const sf::TeamCertOutcome o = certify(K, true, retune_of(scale));
          if (o.state == sf::TeamCertState::kAnswered && o.converged) {
            c.margin = o.margin;
            c.certified = o.margin < -design_.min_decay;
          }
          return c;
        },
        {local.K, Kh}, rows, so);
  }
  const std::string searched = "(|K| <= " + Fixed(so.own.bound) + ", " + std::to_string(found.search.evaluations) +
                               " certificates" +
                               (found.scale != 1.0 ? ", links re-tuned x" + Fixed(found.scale).substr(1) : std::string()) + ")";
  if (dropped) {
    d.code = transport::kTeamDropped;
    d.reason = rejected + "; search dropped (" + drop_reason + "): gain in force kept";
    return finish();
  }
  if (rows.empty() || !found.search.certified) {
    d.code = transport::kTeamRejected;
    d.reason = rejected + "; search " + searched + " found no team-stable gain" +
               (std::isfinite(found.search.margin) ? " (best " + Fixed(found.search.margin) + ")" : std::string()) +
               ": gain in force kept";
    return finish();
  }
  // Neighbours re-tuned: they have sent Command(step) already, so everyone commits at step + 1.
  const long commit = found.scale != 1.0 ? step + 1 : step;
  if (limits_) {
    if (found.scale != 1.0) {
      d.retune_scale = found.scale;
      d.retuned = links_;
    }
    return fit_limits(found.search.K, retune_of(found.scale), commit, found.search.margin,
                      found.scale != 1.0 ? transport::kTeamCooperative : transport::kTeamSearched,
                      rejected + "; searched gain " + searched + " " + Fixed(found.search.margin));
  }
  // The queries before the commit: a re-tuned vehicle then applies its gain at the commit step while
  // no session runs (TakeCommitted); the query re-tunes it as the commit will.
  if (stuck) choose_stuck(found.search.K, retune_of(found.scale), commit);
  const sf::TeamCertOutcome final_round = certify(found.search.K, false, retune_of(found.scale), commit);
  if (final_round.state != sf::TeamCertState::kCommitted) {
    d.stuck = StuckFigures{};  // nothing is committed: the compensation in force stays too
    d.adopted.ubar = local.ubar;
    d.adopted.Pi = local.Pi;
    d.code = dropped ? transport::kTeamDropped : transport::kTeamRejected;
    d.reason = rejected + "; searched gain " + sf::ToString(final_round.state) + " (" + final_round.reason +
               "): gain in force kept";
    return finish();
  }
  d.code = found.scale != 1.0 ? transport::kTeamCooperative : transport::kTeamSearched;
  d.margin = final_round.margin;
  d.commit_step = commit;
  d.retune_scale = found.scale;
  if (found.scale != 1.0) d.retuned = links_;
  d.adopted.status = sf::DesignStatus::kCertified;
  d.adopted.K = found.search.K;
  d.adopted.certificate.margin = final_round.margin;  // the team certificate is this gain's certificate
  d.adopted.certificate.certified = true;
  d.reason = rejected + "; searched gain " + searched + " team margin " + Fixed(final_round.margin) + ", committed at step " +
             std::to_string(commit);
  return finish();
}

}  // namespace fdir::agent
