// The realtime plant's deadlines (sim_plant/realtime_schedule.h): on the grid while the plant keeps
// time; when the plant itself is late, a slip, never a burst of deadlines already past.
#include <chrono>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "fdir/sim_plant/realtime_schedule.h"

namespace fdir::sim_plant {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;
using Clock = RealtimeSchedule::Clock;

TEST(RealtimeSchedule, APlantOnTimeTicksOnTheGrid) {
  const Clock::time_point start{};
  RealtimeSchedule s(start, milliseconds(5), microseconds(2500));
  for (int k = 0; k < 100; ++k) {
    // Measurements of step k out 0.7 ms after step k - 1's deadline (publish time under load).
    const Clock::time_point published = start + milliseconds(5) * k + microseconds(700);
    EXPECT_EQ(s.Next(published), start + milliseconds(5) * (k + 1)) << "step " << k;
  }
  EXPECT_EQ(s.slipped_steps(), 0);
  EXPECT_EQ(s.slipped().count(), 0);
}

TEST(RealtimeSchedule, APlantLateOnItsOwnScheduleSlipsInsteadOfBursting) {
  const Clock::time_point start{};
  RealtimeSchedule s(start, milliseconds(5), microseconds(2500));
  Clock::time_point deadline = s.Next(start + microseconds(700));  // step 0 on time: 5 ms
  ASSERT_EQ(deadline, start + milliseconds(5));
  // The plant is starved for 300 ms after step 0: step 1's measurements go out at 305 ms. On the
  // grid, steps 1-60 would all be due by then (a burst, every command held); the team gets its
  // half period after each step's measurements instead.
  Clock::time_point published = start + milliseconds(305);
  for (int k = 1; k <= 60; ++k) {
    deadline = s.Next(published);
    EXPECT_GE(deadline - published, microseconds(2500)) << "step " << k;
    published = deadline + microseconds(700);  // the plant keeps time again
  }
  // It slipped once, by the starvation (305 + 2.5 - 10 ms), and then ticks one period apart.
  EXPECT_EQ(s.slipped_steps(), 1);
  EXPECT_EQ(s.slipped(), microseconds(305000 + 2500 - 10000));
  EXPECT_EQ(s.Next(published) - deadline, milliseconds(5));
}

TEST(RealtimeSchedule, BadPeriodsAreRefusedNamingTheArgument) {
  EXPECT_THROW(RealtimeSchedule(Clock::time_point{}, milliseconds(0), milliseconds(0)), std::invalid_argument);
  try {
    RealtimeSchedule(Clock::time_point{}, milliseconds(5), milliseconds(6));
    FAIL() << "accepted min_answer > period";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_answer"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdir::sim_plant
