// The lockstep barrier of one agent (agent/include/fdir/agent/step_inbox.h), without DDS.
#include "fdir/agent/step_inbox.h"

#include <gtest/gtest.h>

namespace fdir::agent {
namespace {

// Vehicle 2 hears the leader 0 and follower 1 (whose FDIR reports it applies).
InboxSources Sources(bool fault_log = false, bool neighbour_sets = false) {
  InboxSources s;
  s.states = {0, 1};
  s.fdir = {1};
  s.fault_log = fault_log;
  s.neighbour_sets = neighbour_sets;
  return s;
}

transport::VehicleState State(int vehicle, long step, int32_t fdir_reports = 0, double x0 = 0.0) {
  transport::VehicleState s;
  s.vehicle = vehicle;
  s.step = step;
  s.n = 4;
  s.x[0] = x0;
  s.fdir_reports = fdir_reports;
  return s;
}

transport::Measurement Step(long step, int32_t faults_applied = 0, int32_t graph_seq = 0) {
  transport::Measurement m;
  m.vehicle = 2;
  m.step = step;
  m.faults_applied = faults_applied;
  m.graph_seq = graph_seq;
  return m;
}

transport::FdirStatus Report(int vehicle, int32_t event) {
  transport::FdirStatus s;
  s.vehicle = vehicle;
  s.event = event;
  s.n = 4;
  s.m = 2;
  return s;
}

transport::NeighbourSet Set(int seq, long step_from, std::vector<int> in, bool pinned) {
  transport::NeighbourSet s;
  s.vehicle = 2;
  s.seq = seq;
  s.step_from = step_from;
  s.pinned = pinned ? 1 : 0;
  s.count = static_cast<int32_t>(in.size());
  for (size_t k = 0; k < in.size(); ++k) s.in_neighbours[k] = in[k];
  return s;
}

TEST(StepInbox, CompleteWhenEverySourceHasSentTheStep) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  EXPECT_TRUE(inbox.AddState(0, State(0, 5)));
  EXPECT_TRUE(inbox.AddState(1, State(1, 5, 0, 3.0)));
  const StepGaps gaps = inbox.Gaps(Step(5));
  EXPECT_TRUE(gaps.complete());
  ASSERT_NE(inbox.StateAt(1, 5), nullptr);
  EXPECT_EQ(inbox.StateAt(1, 5)->x[0], 3.0);
}

TEST(StepInbox, IncompleteNamesTheMissingSource) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.AddState(0, State(0, 5));
  inbox.AddState(1, State(1, 4));  // an older step does not count for step 5
  const StepGaps gaps = inbox.Gaps(Step(5));
  EXPECT_FALSE(gaps.complete());
  EXPECT_EQ(gaps.states, std::vector<int>{1});
  EXPECT_FALSE(gaps.graph);
  EXPECT_TRUE(gaps.fdir.empty());
}

TEST(StepInbox, StateOnAnotherSendersTopicOrFromAStrangerIsIgnored) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  EXPECT_FALSE(inbox.AddState(1, State(0, 5)));  // vehicle 0's state on vehicle 1's topic
  EXPECT_FALSE(inbox.AddState(7, State(7, 5)));  // not a source
  EXPECT_EQ(inbox.Gaps(Step(5)).states, (std::vector<int>{0, 1}));
}

TEST(StepInbox, LateStateOfAComputedStepIsIgnored) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.AddState(0, State(0, 6));
  inbox.AddState(1, State(1, 6));
  inbox.Prune(6);  // steps before 6 were computed
  EXPECT_FALSE(inbox.AddState(1, State(1, 5, 0, 9.0)));
  EXPECT_EQ(inbox.StateAt(1, 5), nullptr);
  // ... and never replaces the newest state used in realtime.
  ASSERT_NE(inbox.Newest(1), nullptr);
  EXPECT_EQ(inbox.Newest(1)->step, 6);
}

TEST(StepInbox, DuplicateStateReplacesAndCountsOnce) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.AddState(0, State(0, 5));
  inbox.AddState(1, State(1, 5, 1, 1.0));
  inbox.AddState(1, State(1, 5, 1, 2.0));
  inbox.AddFdir(1, Report(1, transport::kFdirReconfigured), 2);
  EXPECT_TRUE(inbox.Gaps(Step(5)).complete());
  EXPECT_EQ(inbox.StateAt(1, 5)->x[0], 2.0);
  EXPECT_EQ(inbox.TakeFdir(5).size(), 1u);
}

TEST(StepInbox, LostNeighbourIsNotWaitedForAndNotUsed) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.AddState(0, State(0, 5));
  inbox.AddState(1, State(1, 5));
  EXPECT_EQ(inbox.DropLost(uint64_t{1} << 1), std::vector<int>{1});
  EXPECT_TRUE(inbox.DropLost(uint64_t{1} << 1).empty());  // dropped once
  EXPECT_EQ(inbox.StateAt(1, 5), nullptr);
  inbox.AddState(0, State(0, 6));
  EXPECT_TRUE(inbox.Gaps(Step(6)).complete());
  EXPECT_TRUE(inbox.dropped(1));
}

TEST(StepInbox, SilentNeighbourIsSkippedAtThatStepOnlyAndTakenBack) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.AddState(0, State(0, 5));
  EXPECT_FALSE(inbox.Gaps(Step(5)).complete());
  EXPECT_EQ(inbox.SkipMissing(5), std::vector<int>{1});
  EXPECT_TRUE(inbox.Gaps(Step(5)).complete());
  inbox.AddState(1, State(1, 5));  // late: not used at the step it was skipped at
  EXPECT_EQ(inbox.StateAt(1, 5), nullptr);
  EXPECT_FALSE(inbox.dropped(1));
  inbox.Prune(6);
  inbox.AddState(0, State(0, 6));
  EXPECT_EQ(inbox.Gaps(Step(6)).states, std::vector<int>{1});  // waited for again
  inbox.AddState(1, State(1, 6));
  EXPECT_TRUE(inbox.Gaps(Step(6)).complete());
  ASSERT_NE(inbox.StateAt(1, 6), nullptr);  // taken back
}

TEST(StepInbox, WaitsForTheFdirReportsAStateAnnounces) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.AddState(0, State(0, 5));
  inbox.AddState(1, State(1, 5, 2));  // vehicle 1 has published two reports before its state of step 5
  inbox.AddFdir(1, Report(1, transport::kFdirDetected), 2);
  StepGaps gaps = inbox.Gaps(Step(5));
  EXPECT_EQ(gaps.fdir, std::vector<int>{1});
  EXPECT_FALSE(inbox.AddFdir(1, Report(3, transport::kFdirReconfigured), 2));  // wrong sender
  EXPECT_FALSE(inbox.AddFdir(1, Report(1, transport::kFdirReconfigured), 3));  // wrong input count
  inbox.AddFdir(1, Report(1, transport::kFdirReconfigured), 2);
  EXPECT_TRUE(inbox.Gaps(Step(5)).complete());
}

TEST(StepInbox, ReportPublishedAfterTheStatesStepWaitsForTheNextStep) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.AddState(0, State(0, 5));
  inbox.AddState(1, State(1, 5, 1));
  inbox.AddFdir(1, Report(1, transport::kFdirDetected), 2);
  inbox.AddFdir(1, Report(1, transport::kFdirReconfigured), 2);  // published during step 5, after its state
  const auto at5 = inbox.TakeFdir(5);
  ASSERT_EQ(at5.size(), 1u);
  EXPECT_EQ(at5[0].event, transport::kFdirDetected);
  inbox.AddState(1, State(1, 6, 2));
  const auto at6 = inbox.TakeFdir(6);
  ASSERT_EQ(at6.size(), 1u);
  EXPECT_EQ(at6[0].event, transport::kFdirReconfigured);
  EXPECT_TRUE(inbox.TakeFdir(std::nullopt).empty());
}

// A restarted agent (rejoin_state.h): the reports its previous process took count as taken; one
// published while it was out never comes, and is given up after the wait instead of blocking
// every later step.
TEST(StepInbox, RestartedAgentCountsTakenReportsAndGivesUpOnesThatNeverCome) {
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.CountTaken(1, 2);  // the previous process applied vehicle 1's first two reports
  inbox.AddState(0, State(0, 40));
  inbox.AddState(1, State(1, 40, 2));
  EXPECT_TRUE(inbox.Gaps(Step(40)).complete());
  inbox.Prune(41);
  inbox.AddState(0, State(0, 41));
  inbox.AddState(1, State(1, 41, 4));  // two more: the third was published while this agent was out
  inbox.AddFdir(1, Report(1, transport::kFdirReconfigured), 2);  // the fourth arrives
  EXPECT_EQ(inbox.Gaps(Step(41)).fdir, std::vector<int>{1});
  const auto missed = inbox.GiveUpMissingReports(41);
  ASSERT_EQ(missed.size(), 1u);
  EXPECT_EQ(missed[0], (std::pair<int, int32_t>{1, 1}));
  EXPECT_TRUE(inbox.Gaps(Step(41)).complete());
  EXPECT_EQ(inbox.TakeFdir(41).size(), 1u);  // the one that came is applied
  inbox.Prune(42);
  inbox.AddState(0, State(0, 42));
  inbox.AddState(1, State(1, 42, 4));
  EXPECT_TRUE(inbox.Gaps(Step(42)).complete());  // not waited for again
  EXPECT_TRUE(inbox.GiveUpMissingReports(42).empty());
}

// FDIR report writers are transient-local: a restarted agent's new reader gets every report again,
// those its previous process applied (ignored, TakenBefore), the one pending when it died and the one
// published while it was out (both applied, in order, as by the previous process).
TEST(StepInbox, RestartedAgentIgnoresReportsAppliedBeforeAndGetsTheOnesSentWhileOut) {
  auto report = [](long step, int32_t event) {
    transport::FdirStatus s = Report(1, event);
    s.step = step;
    s.t = 0.05 * static_cast<double>(step);
    return s;
  };
  const transport::FdirStatus first = report(10, transport::kFdirDetected), second = report(12, transport::kFdirReconfigured);
  const transport::FdirStatus pending = report(39, transport::kFdirDetected), while_out = report(40, transport::kFdirReconfigured);
  StepInbox inbox(2, Sources(), {0, true, {1}});
  inbox.CountTaken(1, 2);  // the replay: the previous process applied vehicle 1's first two reports
  inbox.TakenBefore(1, {first, second});
  for (const transport::FdirStatus& r : {first, second, pending, while_out}) inbox.AddFdir(1, r, 2);  // the history
  inbox.AddState(0, State(0, 41));
  inbox.AddState(1, State(1, 41, 4));
  ASSERT_TRUE(inbox.Gaps(Step(41)).complete());  // nothing to wait for: no report is given up
  const auto taken = inbox.TakeFdir(41);
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_EQ(taken[0].step, 39);
  EXPECT_EQ(taken[1].step, 40);
  // Without TakenBefore the history would be applied again: four reports, the first two twice.
  StepInbox naive(2, Sources(), {0, true, {1}});
  naive.CountTaken(1, 2);
  for (const transport::FdirStatus& r : {first, second, pending, while_out}) naive.AddFdir(1, r, 2);
  naive.AddState(0, State(0, 41));
  naive.AddState(1, State(1, 41, 4));
  ASSERT_TRUE(naive.Gaps(Step(41)).complete());
  EXPECT_EQ(naive.TakeFdir(41)[0].step, 10);
}

TEST(StepInbox, OracleWaitsForThePlantsFaultLog) {
  StepInbox inbox(2, Sources(true), {0, true, {1}});
  inbox.AddState(0, State(0, 5));
  inbox.AddState(1, State(1, 5));
  EXPECT_TRUE(inbox.Gaps(Step(5, 0)).complete());
  EXPECT_TRUE(inbox.Gaps(Step(5, 1)).fault_log);
  transport::FaultApplied other;
  other.vehicle = 3;
  EXPECT_FALSE(inbox.AddFaultRecord(other));
  transport::FaultApplied mine;
  mine.vehicle = 2;
  mine.actuator = 2;
  EXPECT_TRUE(inbox.AddFaultRecord(mine));
  EXPECT_TRUE(inbox.Gaps(Step(5, 1)).complete());
  EXPECT_EQ(inbox.TakeFaultRecords(1).size(), 1u);
  EXPECT_TRUE(inbox.TakeFaultRecords(1).empty());
}

TEST(StepInbox, NeighbourSetArrivingMidStepCompletesItAndChangesTheNeighbours) {
  StepInbox inbox(2, Sources(false, true), {0, false, {}});
  inbox.AddNeighbourSet(Set(0, 0, {1}, false));
  inbox.AddState(0, State(0, 0));
  inbox.AddState(1, State(1, 0));
  EXPECT_TRUE(inbox.Gaps(Step(0, 0, 0)).complete());
  EXPECT_TRUE(inbox.TakeNeighbourhoodChange());
  EXPECT_EQ(inbox.neighbourhood().in_neighbours, std::vector<int>{1});
  EXPECT_FALSE(inbox.neighbourhood().pinned);
  inbox.Prune(0);
  // Step 10 is stamped with graph 1, whose set has not arrived yet.
  inbox.AddState(0, State(0, 10));
  inbox.AddState(1, State(1, 10));
  EXPECT_TRUE(inbox.Gaps(Step(10, 0, 1)).graph);
  EXPECT_FALSE(inbox.TakeNeighbourhoodChange());
  EXPECT_EQ(inbox.neighbourhood().graph_seq, 0);
  inbox.AddNeighbourSet(Set(1, 10, {}, true));
  EXPECT_TRUE(inbox.Gaps(Step(10, 0, 1)).complete());
  EXPECT_TRUE(inbox.TakeNeighbourhoodChange());
  EXPECT_EQ(inbox.neighbourhood().graph_seq, 1);
  EXPECT_TRUE(inbox.neighbourhood().pinned);
  EXPECT_TRUE(inbox.neighbourhood().in_neighbours.empty());
  // An older set arriving late never comes back into force.
  EXPECT_FALSE(inbox.AddNeighbourSet(Set(0, 0, {1}, false)));
}

// Switching: vehicle 2 hears the leader 0 (always waited) and followers 1 and 3; graph 0 gives
// it in-neighbour 1, graph 1 (from step 10) in-neighbour 3.
InboxSources SwitchingSources() {
  InboxSources s;
  s.states = {0, 1, 3};
  s.fdir = {1, 3};
  s.always = {0};
  s.neighbour_sets = true;
  return s;
}

transport::FdirStatus ReportAt(int vehicle, long step) {
  transport::FdirStatus s = Report(vehicle, transport::kFdirDetected);
  s.step = step;
  return s;
}

TEST(StepInbox, SwitchingWaitsOnlyForTheLeaderAndTheInNeighboursInForce) {
  StepInbox inbox(2, SwitchingSources(), {0, false, {1}});
  inbox.AddNeighbourSet(Set(0, 0, {1}, false));
  inbox.AddNeighbourSet(Set(1, 10, {3}, false));
  inbox.AddState(1, State(1, 9));
  EXPECT_EQ(inbox.Gaps(Step(9, 0, 0)).states, std::vector<int>{0});  // 3 is heard, not waited for
  inbox.AddState(0, State(0, 9));
  EXPECT_TRUE(inbox.Gaps(Step(9, 0, 0)).complete());
  EXPECT_EQ(inbox.Waited(), (std::vector<int>{0, 1}));
  inbox.Prune(9);
  inbox.AddState(0, State(0, 10));
  inbox.AddState(1, State(1, 10));
  EXPECT_EQ(inbox.Gaps(Step(10, 0, 1)).states, std::vector<int>{3});
  EXPECT_EQ(inbox.Waited(), (std::vector<int>{0, 3}));
  // Only a waited source is skipped for silence.
  EXPECT_EQ(inbox.SkipMissing(10), std::vector<int>{3});
  EXPECT_FALSE(inbox.skipped(1, 10));
}

TEST(StepInbox, LateHeardFollowerCountsOnlyReportsFromTheFirstStepItIsWaitedFor) {
  InboxSources sources = SwitchingSources();
  sources.states = {0, 1};
  sources.fdir = {1};
  StepInbox inbox(2, sources, {0, false, {1}});
  inbox.AddNeighbourSet(Set(0, 0, {1}, false));
  inbox.AddNeighbourSet(Set(1, 10, {3}, false));
  // Heard from step 1 on (the subscription lead): 3 published 5 reports before that; the
  // reader got the last one only, depending on discovery timing.
  inbox.SetHeard({0, 1, 3}, {1, 3});
  EXPECT_TRUE(inbox.AddFdir(3, ReportAt(3, 0), 2));
  inbox.AddState(3, State(3, 9, 5));
  inbox.AddState(0, State(0, 9));
  inbox.AddState(1, State(1, 9));
  ASSERT_TRUE(inbox.Gaps(Step(9, 0, 0)).complete());
  EXPECT_TRUE(inbox.TakeFdir(9).empty());  // 3 is not waited for at step 9: its reports wait
  inbox.Prune(9);
  inbox.AddState(0, State(0, 10));
  inbox.AddState(3, State(3, 10, 5));
  // From step 10 (first waited) its count starts at the 5 its state announces: nothing to wait for.
  ASSERT_TRUE(inbox.Gaps(Step(10, 0, 1)).complete());
  EXPECT_TRUE(inbox.TakeFdir(10).empty());  // the step-0 report predates the count: discarded
  EXPECT_FALSE(inbox.AddFdir(3, ReportAt(3, 9), 2));  // a report of before step 10 arriving late
  inbox.Prune(10);
  inbox.AddState(0, State(0, 11));
  inbox.AddState(3, State(3, 11, 6));  // one report published during step 10
  EXPECT_EQ(inbox.Gaps(Step(11, 0, 1)).fdir, std::vector<int>{3});
  EXPECT_TRUE(inbox.AddFdir(3, ReportAt(3, 10), 2));
  ASSERT_TRUE(inbox.Gaps(Step(11, 0, 1)).complete());
  const auto taken = inbox.TakeFdir(11);
  ASSERT_EQ(taken.size(), 1u);
  EXPECT_EQ(taken[0].step, 10);
}

TEST(StepInbox, SourceNoLongerHeardIsForgotten) {
  StepInbox inbox(2, SwitchingSources(), {0, false, {1}});
  inbox.AddState(1, State(1, 5));
  inbox.AddFdir(1, ReportAt(1, 4), 2);
  inbox.SetHeard({0, 3}, {3});
  EXPECT_EQ(inbox.StateAt(1, 5), nullptr);
  EXPECT_FALSE(inbox.AddState(1, State(1, 6)));
  EXPECT_FALSE(inbox.AddFdir(1, ReportAt(1, 5), 2));
  EXPECT_TRUE(inbox.TakeFdir(std::nullopt).empty());
  EXPECT_EQ(inbox.heard(), (std::vector<int>{0, 3}));
}

// A restarted agent (rejoin_state.h): an inbox restored from what another followed after step 10
// follows the graph as that one does from step 11 on: the same set in force, the same sources, the
// same report counts (a fresh inbox built from the scenario's step-0 view would wait for the wrong
// neighbours and count reports from scratch).
TEST(StepInbox, RestoredFromWhatItFollowedItGoesOnAsTheOriginal) {
  InboxSources sources = SwitchingSources();
  sources.states = {0, 1};
  sources.fdir = {1};
  StepInbox original(2, sources, {0, false, {1}});
  original.AddNeighbourSet(Set(0, 0, {1}, false));
  original.AddNeighbourSet(Set(1, 10, {3}, true));
  original.AddNeighbourSet(Set(2, transport::kPendingStep, {1, 3}, false));  // an operator switch, pending
  original.SetHeard({0, 1, 3}, {1, 3});
  original.AddState(0, State(0, 10));
  original.AddState(3, State(3, 10, 5));
  ASSERT_TRUE(original.Gaps(Step(10, 0, 1)).complete());
  original.TakeFdir(10);
  original.Prune(10);
  const FollowedGraph followed = original.Followed();
  EXPECT_EQ(followed.in_force, 1);
  EXPECT_EQ(followed.pending.size(), 1u);
  EXPECT_EQ(followed.neighbourhood, (Neighbourhood{1, true, {3}}));
  ASSERT_EQ(followed.fdir_from.size(), 1u);
  EXPECT_EQ(followed.fdir_from[0], std::make_tuple(3, 10L, 5));

  StepInbox restored(2, sources, {0, false, {1}});
  restored.Restore(followed);
  EXPECT_EQ(restored.Followed(), followed);
  EXPECT_EQ(restored.heard(), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(restored.tracker().Pending(), std::vector<int>{2});
  for (StepInbox* inbox : {&original, &restored}) {
    inbox->Prune(10);
    inbox->AddState(0, State(0, 11));
    inbox->AddState(3, State(3, 11, 6));  // one report published during step 10
    EXPECT_EQ(inbox->Gaps(Step(11, 0, 1)).fdir, std::vector<int>{3});
    EXPECT_TRUE(inbox->AddFdir(3, ReportAt(3, 10), 2));
    ASSERT_TRUE(inbox->Gaps(Step(11, 0, 1)).complete());
    EXPECT_EQ(inbox->TakeFdir(11).size(), 1u);
    EXPECT_EQ(inbox->neighbourhood(), (Neighbourhood{1, true, {3}}));
  }
  EXPECT_EQ(restored.Followed(), original.Followed());
  // A set in force that is not among the stored ones is refused.
  FollowedGraph bad = followed;
  bad.in_force = 7;
  EXPECT_THROW(restored.Restore(bad), std::invalid_argument);
}

// The plant's fault log is transient-local (issue 12): a restarted oracle agent's new reader gets every
// record of its vehicle again. The one its previous process took (the journal replayed it) is skipped;
// the one published while no process was up is taken at its step, so the step waits for nothing.
TEST(StepInbox, RestartedOracleAgentSkipsTheFaultRecordsTakenBeforeAndGetsTheOneSentWhileOut) {
  auto record = [](long step, int32_t actuator) {
    transport::FaultApplied r;
    r.vehicle = 2;
    r.step = step;
    r.actuator = actuator;
    return r;
  };
  StepInbox inbox(2, Sources(true), {0, true, {1}});
  inbox.CountFaultRecordsTaken(1);  // the replay: the previous process took the record of step 10
  inbox.SkipFaultRecordsTaken();
  EXPECT_FALSE(inbox.AddFaultRecord(record(10, 1)));  // the history: taken before, skipped
  EXPECT_TRUE(inbox.AddFaultRecord(record(40, 2)));   // published while the agent was out
  inbox.AddState(0, State(0, 40));
  inbox.AddState(1, State(1, 40));
  ASSERT_TRUE(inbox.Gaps(Step(40, 2)).complete());
  const auto taken = inbox.TakeFaultRecords(2);
  ASSERT_EQ(taken.size(), 1u);
  EXPECT_EQ(taken[0].step, 40);
  EXPECT_EQ(taken[0].actuator, 2);
  // Without the skip, the step would get the record of step 10 a second time in place of the new one.
  StepInbox naive(2, Sources(true), {0, true, {1}});
  naive.CountFaultRecordsTaken(1);
  naive.AddFaultRecord(record(10, 1));
  naive.AddFaultRecord(record(40, 2));
  EXPECT_EQ(naive.TakeFaultRecords(2).front().step, 10);
}

}  // namespace
}  // namespace fdir::agent
