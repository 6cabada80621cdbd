// Bounded input (issue 12, item 5): a scenario's size, keys and numbers are checked against what a
// run can do, before any process starts; every error names the field and the limit.
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "fdir/scenario/scenario.h"
#include "scenario_text.h"

namespace fdir::scenario {
namespace {

using testing::ExpectError;

const std::string kDefault = std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml";

std::string Edited(const std::string& from, const std::string& to) { return testing::EditedFile(kDefault, from, to); }

// The message of LoadScenario(path), or "" when it loads.
std::string LoadError(const std::string& path) {
  try {
    LoadScenario(path);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()))).string();
}

TEST(InputLimits, FileOverTheLimitIsRefusedUnparsed) {
  const std::string path = TempPath("big_scenario.yaml");
  {
    std::ofstream out(path);
    out << testing::ReadFile(kDefault) << "\n#" << std::string(kMaxScenarioBytes, 'x') << "\n";
  }
  const std::string error = LoadError(path);
  EXPECT_NE(error.find("larger than 1048576 bytes"), std::string::npos) << error;
  // The same text within the limit loads: the refusal is the size, nothing else.
  {
    std::ofstream out(path);
    out << testing::ReadFile(kDefault);
  }
  EXPECT_EQ(LoadError(path), "");
  std::filesystem::remove(path);
}

TEST(InputLimits, EndlessFilesAreReadOnlyUpToTheLimit) {
  const std::string error = LoadError("/dev/zero");
  EXPECT_NE(error.find("larger than"), std::string::npos) << error;
  // A FIFO whose writer never stops: the loader stops after the limit (and closes it: the writer
  // then gets EPIPE, not a SIGPIPE that would end the test).
  std::signal(SIGPIPE, SIG_IGN);
  const std::string fifo = TempPath("scenario_fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::FILE* f = std::fopen(fifo.c_str(), "w");
    if (!f) return;
    const std::string chunk(4096, '#');
    for (int i = 0; i < 1024 && std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size(); ++i) {}
    std::fclose(f);
  });
  const std::string fifo_error = LoadError(fifo);
  writer.join();
  EXPECT_NE(fifo_error.find("larger than"), std::string::npos) << fifo_error;
  std::filesystem::remove(fifo);
  EXPECT_NE(LoadError(FDIR_SCENARIO_DIR).find("is a folder"), std::string::npos);
}

TEST(InputLimits, DuplicateKeysAreRefusedAnywhere) {
  ExpectError(Edited("  duration: 1000.0", "  duration: 1000.0\n  duration: 10.0"), "timing.duration", "duplicate key");
  ExpectError(Edited("name: ch3-leader-follower", "name: ch3-leader-follower\nname: other"), "name", "duplicate key");
  ExpectError(Edited("  Q: 100", "  Q: 100\n  Q: 1"), "design.Q", "duplicate key");
  ExpectError(Edited("{id: 1, model: sentry_diving,", "{id: 1, id: 9, model: sentry_diving,"), "vehicles[1].id", "duplicate key");
}

TEST(InputLimits, TimingIsCheckedAgainstTheRun) {
  ExpectError(Edited("  control_period: 0.05", "  control_period: 0.05\n  lost_timeout: 1e300"), "timing.lost_timeout",
              "magnitude at most 1e+12");
  ExpectError(Edited("  control_period: 0.05", "  control_period: 0.05\n  lost_timeout: 1e5"), "timing.lost_timeout",
              "must be in [0.001, 3600]");
  ExpectError(Edited("  control_period: 0.05", "  control_period: 0.05\n  start_timeout: 7200"), "timing.start_timeout",
              "3600");
  ExpectError(Edited("  control_period: 0.05\n  duration: 1000.0", "  control_period: 20\n  duration: 10"),
              "timing.control_period", "at most timing.duration");
  ExpectError(Edited("  mode: lockstep", "  mode: lockstep\n  warp: 1e9"), "timing.warp", "must be in [0.001, 10000]");
  ExpectError(Edited("  control_period: 0.05", "  control_period: 0.05\n  plant_timeout: 0.1"), "timing.plant_timeout",
              "at least 0.3");
  EXPECT_EQ(ParseScenario(Edited("  control_period: 0.05", "  control_period: 0.05\n  plant_timeout: 2.5")).timing.plant_timeout,
            2.5);
  Scenario s = ParseScenario(testing::ReadFile(kDefault));
  s.timing.warp = 0;
  EXPECT_THROW(CheckTiming(s.timing, "timing."), ScenarioError);  // the overrides of a command line too
}

TEST(InputLimits, LevelsAndInitialStatesAreBounded) {
  ExpectError(Edited("x0: [2, 0, 450, -1]", "x0: [2, 0, 1e300, -1]"), "vehicles[1].x0[2]", "magnitude at most");
  ExpectError(Edited("x0: [2, 0, 450, -1]", "x0: [2, 0, 1e7, -1]"), "vehicles[1].x0[2]", "must be in [-1e+06, 1e+06]");
  ExpectError(Edited("  mode: estimator", "  mode: oracle\n  severity_error: -5"), "fdi.severity_error", "|e| < 1");
  ExpectError(Edited("  mode: estimator", "  mode: oracle\n  severity_error: 1"), "fdi.severity_error", "|e| < 1");
  ExpectError(Edited("  mode: estimator", "  mode: oracle\n  delay: 5000"), "fdi.delay", "at most timing.duration");
  EXPECT_NO_THROW(ParseScenario(Edited("  mode: estimator", "  mode: oracle\n  severity_error: -0.5")));
  ExpectError(Edited("  mode: estimator", "  mode: oracle\n  excitation: true"), "fdi.excitation", "needs fdi.mode: estimator");
  ExpectError(Edited("  mode: estimator", "  mode: estimator\n  excitation: maybe"), "fdi.excitation", "expected true or false");
  EXPECT_TRUE(ParseScenario(Edited("  mode: estimator", "  mode: estimator\n  excitation: true")).fdi.excitation);
  EXPECT_FALSE(ParseScenario(Edited("  mode: estimator", "  mode: oracle\n  excitation: false")).fdi.excitation);
  EXPECT_FALSE(ParseScenario(Edited("  mode: estimator", "  mode: oracle")).fdi.excitation);  // the default is the estimator's
  EXPECT_TRUE(ParseScenario(testing::ReadFile(kDefault)).fdi.excitation);
  ExpectError(Edited("fdi:", "disturbance:\n  measurement_noise_std: 1e4\nfdi:"), "disturbance.measurement_noise_std",
              "must be in [0, 1000]");
}

TEST(InputLimits, WeightsMustBeSymmetricDefiniteAndBounded) {
  ExpectError(Edited("  Q: 100", "  Q: [[1e200, 1, 0, 0], [0, 1e200, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"), "design.Q[0][0]",
              "magnitude at most");
  ExpectError(Edited("  Q: 100", "  Q: [[1, 1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"), "design.Q", "symmetric");
  ExpectError(Edited("  Q: 100", "  Q: [[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"), "design.Q",
              "positive definite");
}

}  // namespace
}  // namespace fdir::scenario
