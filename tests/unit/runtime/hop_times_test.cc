// The hop records bench/step_bench joins into per-hop latencies (runtime/hop_times.h).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "fdir/runtime/hop_times.h"

namespace fdir::runtime {
namespace {

class HopTimesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("hop_times_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    ::unsetenv("FDIR_HOP_TIMES");
    std::filesystem::remove_all(dir_);
  }
  std::filesystem::path dir_;
};

TEST_F(HopTimesTest, OffWithoutTheVariable) {
  ::unsetenv("FDIR_HOP_TIMES");
  HopTimes hops("auv_agent_3", 10);
  EXPECT_FALSE(hops.on());
  hops.Note(HopTimes::kCommandWritten, 4, 3);
  std::string error;
  EXPECT_TRUE(hops.Write(&error));
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

TEST_F(HopTimesTest, WritesEveryRecordInOrderOnTheSteadyClock) {
  ::setenv("FDIR_HOP_TIMES", dir_.c_str(), 1);
  HopTimes hops("auv_agent_3", 10);
  ASSERT_TRUE(hops.on());
  hops.Note(HopTimes::kMeasurementTaken, 7, 3);
  hops.Note(HopTimes::kStateTaken, 7, 3, 5);
  hops.Note(HopTimes::kCommandWritten, 7, 3);
  std::string error;
  ASSERT_TRUE(hops.Write(&error)) << error;
  std::ifstream in(dir_ / "hops_auv_agent_3.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "kind,step,vehicle,peer,t_ns");
  const std::string expected[] = {"m,7,3,-1,", "s,7,3,5,", "C,7,3,-1,"};
  long long previous = 0;
  for (const std::string& head : expected) {
    ASSERT_TRUE(std::getline(in, line));
    ASSERT_EQ(line.rfind(head, 0), 0u) << line;
    const long long t = std::stoll(line.substr(head.size()));
    EXPECT_GE(t, previous);  // steady clock: never backwards
    previous = t;
  }
  EXPECT_FALSE(std::getline(in, line));
}

TEST_F(HopTimesTest, RefusesAProcessNameThatIsNotAFileName) {
  ::setenv("FDIR_HOP_TIMES", dir_.c_str(), 1);
  EXPECT_THROW(HopTimes("../x", 1), std::invalid_argument);
}

TEST_F(HopTimesTest, SaysWhenTheFolderIsMissing) {
  ::setenv("FDIR_HOP_TIMES", (dir_ / "missing").c_str(), 1);
  HopTimes hops("sim_plant", 1);
  hops.Note(HopTimes::kMeasurementWritten, 0, 1);
  std::string error;
  EXPECT_FALSE(hops.Write(&error));
  EXPECT_NE(error.find("FDIR_HOP_TIMES"), std::string::npos) << error;
}

}  // namespace
}  // namespace fdir::runtime
