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
constexpr int kMaxMessageDoubles = 1 << 20;  // a longer message is malformed (N = 64, n = 12 needs < 2^14)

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
                                 const sf::AgentLoop& loop)
    : id_(vehicle_id),
      timeout_(std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::duration<double>(scenario.timing.lost_timeout / 2.0))),
      participant_(participant) {
  const sf::Graph graph = scenario::GraphOf(scenario);
  const std::vector<int> followers = sf::FollowerIds(graph);
  // Every vehicle's row of the team matrix is its own: MakeTeamCertConfigs builds each from its
  // LocalRowsOf; this vehicle keeps its own only (the others' loops here are placeholders).
  sf::TeamCertOptions options;
  options.timeout_rounds = std::numeric_limits<int>::max();  // the wall clock times a session out (Service)
  const std::vector<sf::AgentLoop> loops(followers.size(), loop);
  for (sf::TeamCertNodeConfig& c : sf::MakeTeamCertConfigs(scenario.ModelOf(vehicle_id).A, graph, loops, options))
    if (c.id == vehicle_id) {
      links_ = c.links;
      node_ = std::make_unique<sf::TeamCertNode>(std::move(c));
    }
  if (!node_) throw std::invalid_argument("TeamCertSession: vehicle " + std::to_string(vehicle_id) + " is not a follower");
  writer_ = participant_->CreateWriter<transport::TeamCertChunk>(transport::TeamCertTopic(id_));
  for (int j : links_) readers_[j] = participant_->CreateReader<transport::TeamCertChunk>(transport::TeamCertTopic(j));
  last_heard_ = Clock::now();
}

bool TeamCertSession::Matched() const {
  if (writer_->MatchedReaders() < static_cast<int>(links_.size())) return false;
  for (const auto& [j, reader] : readers_)
    if (reader->MatchedWriters() < 1) return false;
  return true;
}

std::vector<sf::TeamCertMessage> TeamCertSession::TakeInbox() {
  std::vector<sf::TeamCertMessage> inbox;
  transport::TeamCertChunk c;
  for (auto& [j, reader] : readers_) {
    while (reader->Take(&c)) {
      if (c.to != id_) continue;  // to another link of j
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
        m.to = c.to;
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
  for (const sf::TeamCertMessage& m : messages) {
    transport::TeamCertChunk c;
    c.vehicle = id_;
    c.to = m.to;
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
  if (!node_->Running()) node_->SetLoop(loop);  // a session this vehicle joins now starts from its loop in force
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

sf::TeamCertOutcome TeamCertSession::RunSession(const sf::TeamProposal& proposal, long now_step,
                                                const std::function<void()>& keep_alive) {
  const auto start = Clock::now();
  auto next_keep_alive = start;
  auto tick = [&] {
    if (Clock::now() >= next_keep_alive) {
      keep_alive();
      next_keep_alive = Clock::now() + 100ms;
    }
  };
  // A session of another vehicle still running here (it ends with its decision, or times out).
  while (node_->Running()) {
    tick();
    participant_->WaitForData(1ms);
    Service(now_step, node_->LoopAt(now_step));
  }
  last_heard_ = Clock::now();
  Send(node_->Propose(proposal, now_step));
  while (node_->Running()) {
    tick();
    participant_->WaitForData(1ms);
    std::vector<sf::TeamCertMessage> inbox = TakeInbox();
    const auto now = Clock::now();
    if (!inbox.empty()) last_heard_ = now;
    Send(node_->Round(inbox, now_step));
    if (node_->Running() && now - last_heard_ > timeout_)
      Send(node_->Abandon("silent " + std::to_string(Ms(timeout_)).substr(0, 6) + " ms: vehicle lost"));
  }
  const double ms = Ms(Clock::now() - start);
  ++timing_.sessions;
  timing_.wall_ms_total += ms;
  timing_.wall_ms_max = std::max(timing_.wall_ms_max, ms);
  timing_.messages_total += node_->outcome().messages_sent;
  return node_->outcome();
}

TeamDecision TeamCertSession::Decide(long step, const sf::AgentLoop& in_force, const sf::ReconfigurationResult& local,
                                     const Eigen::MatrixXd& K_healthy, const std::function<void()>& keep_alive) {
  const auto start = Clock::now();
  const long messages_before = timing_.messages_total;
  TeamDecision d;
  d.adopted = local;
  d.margin = std::numeric_limits<double>::quiet_NaN();
  auto finish = [&]() -> TeamDecision {
    d.wall_ms = Ms(Clock::now() - start);
    d.messages = timing_.messages_total - messages_before;
    return d;
  };
  if (local.status != sf::DesignStatus::kCertified) {
    d.code = transport::kTeamNone;
    d.reason = "no locally certified gain (" + local.message.substr(0, 100) + "): gain in force kept";
    return finish();
  }
  node_->SetLoop(in_force);
  long counter = 0;
  bool dropped = false;
  std::string drop_reason;
  // One session; commit at `step` (Command(step) is the first to use the gain), now = step - 1:
  // the plant has integrated up to step - 1 and cannot go further without this vehicle's command.
  auto certify = [&](const Eigen::MatrixXd& K, bool trial) {
    sf::TeamProposal p;
    p.id = ((step + 1) * 64 + id_) * 1024 + counter++;
    p.proposer = id_;
    p.commit_step = step;
    p.loops = {{id_, sf::AgentLoop{local.B_eff, K}}};
    p.trial = trial;
    ++d.evaluations;
    const sf::TeamCertOutcome o = RunSession(p, step - 1, keep_alive);
    if (o.state == sf::TeamCertState::kDropped && !dropped) {
      dropped = true;
      drop_reason = o.reason;
    }
    return o;
  };
  const sf::TeamCertOutcome first = certify(local.K, false);
  if (first.state == sf::TeamCertState::kCommitted) {
    d.code = transport::kTeamCommitted;
    d.margin = first.margin;
    d.reason = "local re-design team-certified (team margin " + Fixed(first.margin) + "), committed at step " +
               std::to_string(step);
    return finish();
  }
  d.adopted.status = sf::DesignStatus::kUncertified;  // from here on nothing is applied unless committed
  if (dropped) {
    d.code = transport::kTeamDropped;
    d.reason = "proposal dropped (" + drop_reason + "): gain in force kept";
    return finish();
  }
  // Rejected: bounded search over the usable channels' rows (zero rows stay zero).
  std::vector<int> rows;
  Eigen::MatrixXd Kh = K_healthy;
  for (Eigen::Index k = 0; k < local.B_eff.cols(); ++k)
    if (local.B_eff.col(k).norm() == 0) Kh.row(k).setZero(); else rows.push_back(static_cast<int>(k));
  sf::TeamGainSearchOptions so;
  so.bound = K_healthy.cwiseAbs().maxCoeff();
  so.max_evaluations = kSearchEvaluations;
  so.target_margin = kSearchTarget;
  const std::string rejected = "local re-design rejected (team margin " +
                               (first.converged ? Fixed(first.margin) : std::string("not converged")) + ")";
  sf::TeamGainSearchResult found;
  spdlog::info("vehicle {}: {}; searching a team-stable gain (|K| <= {:.4f}, at most {} team certificates)", id_, rejected,
               so.bound, so.max_evaluations);
  if (!rows.empty()) {
    found = sf::SearchTeamGain(
        [&](const Eigen::MatrixXd& K) {
          sf::Certificate c;
          c.margin = std::numeric_limits<double>::infinity();
          if (dropped) return c;  // a dropped trial ends the search: the gain in force is kept
          const sf::TeamCertOutcome o = certify(K, true);
          if (o.state == sf::TeamCertState::kAnswered && o.converged) {
            c.margin = o.margin;
            c.certified = o.margin < -sf::kDefaultMinDecay;
          }
          return c;
        },
        {local.K, Kh}, rows, so);
  }
  if (dropped) {
    d.code = transport::kTeamDropped;
    d.reason = rejected + "; search dropped (" + drop_reason + "): gain in force kept";
    return finish();
  }
  if (rows.empty() || !found.certified) {
    d.code = transport::kTeamRejected;
    d.reason = rejected + "; search (|K| <= " + Fixed(so.bound) + ", " + std::to_string(found.evaluations) +
               " certificates) found no team-stable gain" +
               (std::isfinite(found.margin) ? " (best " + Fixed(found.margin) + ")" : std::string()) + ": gain in force kept";
    return finish();
  }
  const sf::TeamCertOutcome final_round = certify(found.K, false);
  if (final_round.state != sf::TeamCertState::kCommitted) {
    d.code = dropped ? transport::kTeamDropped : transport::kTeamRejected;
    d.reason = rejected + "; searched gain " + sf::ToString(final_round.state) + " (" + final_round.reason +
               "): gain in force kept";
    return finish();
  }
  d.code = transport::kTeamSearched;
  d.margin = final_round.margin;
  d.adopted.status = sf::DesignStatus::kCertified;
  d.adopted.K = found.K;
  d.adopted.certificate.margin = final_round.margin;  // the team certificate is this gain's certificate
  d.adopted.certificate.certified = true;
  d.reason = rejected + "; searched gain (|K| <= " + Fixed(so.bound) + ", " + std::to_string(found.evaluations) +
             " certificates) team margin " + Fixed(final_round.margin) + ", committed at step " + std::to_string(step);
  return finish();
}

}  // namespace fdir::agent
