// NeighbourSetTracker: sets arrive ahead of time and out of order; the set in
// force is the one the plant names; older ones are dropped.
#include <gtest/gtest.h>

#include "fdir/agent/neighbour_set_tracker.h"

namespace fdir::agent {
namespace {

transport::NeighbourSet Message(int vehicle, int seq, long step_from, bool pinned, std::vector<int> in) {
  transport::NeighbourSet m;
  m.vehicle = vehicle;
  m.seq = seq;
  m.step_from = step_from;
  m.t_switch = 0.05 * static_cast<double>(step_from);
  m.pinned = pinned ? 1 : 0;
  m.count = static_cast<int32_t>(in.size());
  for (size_t k = 0; k < in.size(); ++k) m.in_neighbours[k] = in[k];
  return m;
}

TEST(NeighbourSetTracker, AnswersForEachSeqOutOfOrder) {
  NeighbourSetTracker t(1);
  EXPECT_TRUE(t.Add(Message(1, 2, 4000, false, {2})));
  EXPECT_TRUE(t.Add(Message(1, 0, 0, true, {6})));
  EXPECT_TRUE(t.Add(Message(1, 1, 2000, true, {2})));
  EXPECT_TRUE(t.Has(0) && t.Has(1) && t.Has(2));
  EXPECT_FALSE(t.Has(3));
  EXPECT_EQ(t.For(3), nullptr);
  const NeighbourSet* s = t.For(0);
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(s->pinned);
  EXPECT_EQ(s->in_neighbours, std::vector<int>{6});
  EXPECT_EQ(s->step_from, 0);
  EXPECT_DOUBLE_EQ(s->t_switch, 0.0);
  EXPECT_EQ(t.InForce(), s);
  s = t.For(2);
  ASSERT_NE(s, nullptr);
  EXPECT_FALSE(s->pinned);
  EXPECT_EQ(s->in_neighbours, std::vector<int>{2});
}

TEST(NeighbourSetTracker, DropsSetsOlderThanTheOneInForce) {
  NeighbourSetTracker t(3);
  for (int seq = 0; seq < 4; ++seq) t.Add(Message(3, seq, 2000L * seq, false, {seq + 1}));
  ASSERT_NE(t.For(2), nullptr);
  EXPECT_FALSE(t.Has(0));
  EXPECT_FALSE(t.Has(1));
  EXPECT_TRUE(t.Has(2));
  EXPECT_TRUE(t.Has(3));
  // A late copy of an older set cannot come back into force.
  EXPECT_FALSE(t.Add(Message(3, 1, 2000, false, {9})));
  EXPECT_FALSE(t.Has(1));
  EXPECT_EQ(t.size(), 2u);
}

TEST(NeighbourSetTracker, OperatorSetWithHigherSeqButEarlierStepIsOrderedByStep) {
  // Schedule seq 0 (step 0), 1 (step 2000); operator seq 2 from step 1500:
  // in force at 1500..1999 is seq 2, then seq 1 from 2000 on.
  NeighbourSetTracker t(2);
  t.Add(Message(2, 0, 0, true, {}));
  t.Add(Message(2, 1, 2000, false, {1}));
  t.Add(Message(2, 2, 1500, false, {3, 4}));
  ASSERT_NE(t.For(0), nullptr);
  ASSERT_NE(t.For(2), nullptr);
  EXPECT_EQ(t.For(2)->in_neighbours, (std::vector<int>{3, 4}));
  EXPECT_TRUE(t.Has(1));  // its step_from is later: still to come
  ASSERT_NE(t.For(1), nullptr);
  EXPECT_FALSE(t.Has(2));
  // Same step_from, higher seq (an operator switch onto a scheduled instant) wins and is kept.
  t.Add(Message(2, 3, 2000, true, {5}));
  ASSERT_NE(t.For(3), nullptr);
  EXPECT_FALSE(t.Has(1));
  EXPECT_TRUE(t.For(3)->pinned);
}

TEST(NeighbourSetTracker, IgnoresOtherVehiclesAndMalformedSets) {
  NeighbourSetTracker t(1);
  EXPECT_FALSE(t.Add(Message(2, 0, 0, true, {3})));
  auto bad = Message(1, 0, 0, true, {3});
  bad.count = transport::kMaxVehicles + 1;
  EXPECT_FALSE(t.Add(bad));
  bad.count = -1;
  EXPECT_FALSE(t.Add(bad));
  EXPECT_FALSE(t.Has(0));
  EXPECT_EQ(t.InForce(), nullptr);
}

TEST(NeighbourSetTracker, InNeighboursAroundAStepIncludeTheGraphsAnnouncedWithinTheLead) {
  NeighbourSetTracker t(2);
  EXPECT_TRUE(t.InNeighboursAround(0, 9).empty());
  t.Add(Message(2, 0, 0, false, {1}));
  t.Add(Message(2, 1, 100, false, {3, 4}));
  t.Add(Message(2, 2, 200, true, {1, 5}));
  EXPECT_EQ(t.InNeighboursAround(0, 9), std::vector<int>{1});
  EXPECT_EQ(t.InNeighboursAround(90, 9), std::vector<int>{1});          // 100 is 10 steps ahead
  EXPECT_EQ(t.InNeighboursAround(91, 9), (std::vector<int>{1, 3, 4}));  // within the lead
  EXPECT_EQ(t.InNeighboursAround(100, 9), (std::vector<int>{3, 4}));    // 1 is dropped at the switch
  EXPECT_EQ(t.InNeighboursAround(195, 9), (std::vector<int>{1, 3, 4, 5}));
  EXPECT_EQ(t.InNeighboursAround(200, 0), (std::vector<int>{1, 5}));
}

TEST(NeighbourSetTracker, APendingOperatorSwitchIsSubscribedNotInForceUntilItGetsItsStep) {
  NeighbourSetTracker t(3);
  EXPECT_TRUE(t.Add(Message(3, 0, 0, true, {1})));
  ASSERT_NE(t.For(0), nullptr);
  EXPECT_TRUE(t.Add(Message(3, 4, transport::kPendingStep, false, {2, 5})));
  EXPECT_EQ(t.Pending(), std::vector<int>{4});
  EXPECT_EQ(t.PendingInNeighbours(4), (std::vector<int>{2, 5}));
  EXPECT_FALSE(t.Has(4));  // not a set the plant can name yet
  EXPECT_EQ(t.InNeighboursAround(100, 0), (std::vector<int>{1, 2, 5}));
  // Given its step: an ordinary announced set.
  EXPECT_TRUE(t.Add(Message(3, 4, 130, false, {2, 5})));
  EXPECT_TRUE(t.Pending().empty());
  EXPECT_TRUE(t.Has(4));
  EXPECT_EQ(t.InNeighboursAround(100, 9), std::vector<int>{1});
  EXPECT_EQ(t.InNeighboursAround(121, 9), (std::vector<int>{1, 2, 5}));
  // A late copy of the pending one changes nothing once it has its step.
  EXPECT_FALSE(t.Add(Message(3, 4, transport::kPendingStep, false, {2, 5})));
  EXPECT_TRUE(t.Pending().empty());
}

TEST(NeighbourSetTracker, AWithdrawnOperatorSwitchIsForgotten) {
  NeighbourSetTracker t(3);
  EXPECT_TRUE(t.Add(Message(3, 0, 0, true, {1})));
  ASSERT_NE(t.For(0), nullptr);
  EXPECT_TRUE(t.Add(Message(3, 4, transport::kPendingStep, false, {2})));
  EXPECT_TRUE(t.Add(Message(3, 4, transport::kWithdrawnStep, false, {2})));
  EXPECT_TRUE(t.Pending().empty());
  EXPECT_FALSE(t.Has(4));
  EXPECT_EQ(t.InNeighboursAround(100, 9), std::vector<int>{1});
  EXPECT_FALSE(t.Add(Message(3, 5, -7, false, {2})));  // no other negative step
}

}  // namespace
}  // namespace fdir::agent
