// The realtime FDI thread (agent/include/fdir/agent/fdi_worker.h): posting never waits for the FDI,
// every posted step is observed once and in order, what it found is taken as one output, and an
// exception of the monitor reaches the caller.
#include <atomic>
#include <condition_variable>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fdir/agent/fdi_worker.h"
#include "fdir/runtime/conversions.h"
#include "fdir/scenario/scenario.h"

namespace fdir::agent {
namespace {

// An estimator-like monitor that records the steps it sees, reports a "detection" per step (its step
// number in FdiEvent::t), can be held inside Observe by a gate, and throws on step `throw_at`.
class GatedMonitor final : public FaultMonitor {
 public:
  const char* mode() const override { return "estimator"; }
  bool NeedsFaultLog() const override { return false; }
  FaultMonitorOutput Observe(const transport::Measurement& m, const Eigen::VectorXd& x,
                             const std::vector<transport::FaultApplied>&) override {
    {
      std::unique_lock<std::mutex> lock(mutex);
      entered = true;
      changed.notify_all();
      changed.wait(lock, [&] { return open; });
    }
    if (m.step == throw_at) throw std::invalid_argument("Measurement.x: bad at step " + std::to_string(m.step));
    seen.push_back(m.step);
    EXPECT_EQ(x.size(), 4);
    FaultMonitorOutput out;
    fdi::FdiEvent e;
    e.t = static_cast<double>(m.step);
    out.news.push_back(e);
    return out;
  }
  Eigen::VectorXd Probe(double t, int inputs) const override { return Eigen::VectorXd::Constant(inputs, t); }

  void Open() {
    std::lock_guard<std::mutex> lock(mutex);
    open = true;
    changed.notify_all();
  }
  void WaitEntered() {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [&] { return entered; });
  }

  std::mutex mutex;
  std::condition_variable changed;
  bool open = false, entered = false;
  long throw_at = -1;
  std::vector<long> seen;  // written by the worker only, read after Flush
};

transport::Measurement Step(long k) {
  transport::Measurement m;
  m.vehicle = 1;
  m.step = k;
  m.t = 0.05 * static_cast<double>(k);
  m.n = 4;
  m.m = 2;
  m.held_step = k - 1;
  return m;
}

TEST(FdiWorker, PostingNeverWaitsForTheFdiAndEveryStepIsSeenOnceInOrder) {
  GatedMonitor monitor;
  FdiWorker worker(monitor, 4);
  // The FDI is held inside its first call; posting and taking must still return (run on another
  // thread with a deadline, so a blocking Post fails the test instead of hanging it).
  auto control = std::async(std::launch::async, [&] {
    worker.Post({}, Step(0));
    monitor.WaitEntered();
    SkippedMeasurements skipped;
    skipped.Skip(Step(2));
    skipped.Skip(Step(1));
    worker.Post(std::move(skipped), Step(3));
    worker.Post({}, Step(4));
    const FaultMonitorOutput nothing_yet = worker.Take();
    // The dither while the FDI is busy: the last value taken when it was idle (none yet: zero).
    const Eigen::VectorXd probe = worker.Probe(1.0, 2);
    return std::make_pair(nothing_yet.news.size(), probe);
  });
  ASSERT_EQ(control.wait_for(std::chrono::seconds(20)), std::future_status::ready) << "Post or Take waited for the FDI";
  const auto [news_while_busy, probe] = control.get();
  EXPECT_EQ(news_while_busy, 0u);
  EXPECT_EQ(probe, Eigen::VectorXd::Zero(2));
  monitor.Open();
  worker.Flush();
  EXPECT_EQ(monitor.seen, (std::vector<long>{0, 1, 2, 3, 4}));
  const FaultMonitorOutput found = worker.Take();
  ASSERT_EQ(found.news.size(), 5u);
  for (size_t i = 0; i < found.news.size(); ++i) EXPECT_EQ(found.news[i].t, static_cast<double>(i));
  EXPECT_TRUE(worker.Take().news.empty());  // taken once
  EXPECT_EQ(worker.Probe(2.5, 2), Eigen::VectorXd::Constant(2, 2.5));  // idle: the monitor's own
  EXPECT_GT(worker.busy().count(), 0);
  EXPECT_GE(worker.busy(), worker.longest());
}

TEST(FdiWorker, AnExceptionOfTheMonitorReachesTheCallerAndTheOracleIsRefused) {
  GatedMonitor monitor;
  monitor.throw_at = 1;
  monitor.Open();
  FdiWorker worker(monitor, 4);
  worker.Post({}, Step(0));
  worker.Post({}, Step(1));
  worker.Post({}, Step(2));
  worker.Flush();
  try {
    worker.Take();
    FAIL() << "the monitor's exception was lost";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Measurement.x"), std::string::npos) << e.what();
  }
  EXPECT_EQ(monitor.seen, (std::vector<long>{0}));  // nothing observed after the failure

  scenario::Scenario s = scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  s.fdi.mode = scenario::FdiMode::kOracle;
  const auto oracle = MakeFaultMonitor(s, 1);
  EXPECT_THROW(FdiWorker(*oracle, 4), std::invalid_argument);
  EXPECT_THROW(FdiWorker(monitor, 0), std::invalid_argument);
}

}  // namespace
}  // namespace fdir::agent
