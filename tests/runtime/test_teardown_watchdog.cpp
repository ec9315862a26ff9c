// The teardown watchdog ends a process whose teardown hangs, with the run's exit code.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "fcs/runtime/teardown_watchdog.hpp"

using fcs::runtime::armTeardownWatchdog;

TEST(TeardownWatchdogDeathTest, EndsAHangingTeardownWithTheRunsExitCode) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // GIVEN an armed watchdog WHEN the teardown hangs (far longer than the limit)
  // THEN the process exits with the given code and says why on stderr.
  EXPECT_EXIT(
      {
        armTeardownWatchdog(0.2, 7);
        std::this_thread::sleep_for(std::chrono::seconds(30));
        std::exit(0);
      },
      testing::ExitedWithCode(7), "teardown watchdog: the DDS teardown did not end within 0.2 s");
}

TEST(TeardownWatchdogDeathTest, AProcessThatEndsInTimeKeepsItsOwnExitCode) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // GIVEN an armed watchdog WHEN the process ends before the limit THEN its own exit code stands.
  EXPECT_EXIT(
      {
        armTeardownWatchdog(5.0, 7);
        std::exit(3);
      },
      testing::ExitedWithCode(3), "");
}

TEST(TeardownWatchdogDeathTest, ALaterCallKeepsTheDeadlineAndSetsTheExitCode) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // GIVEN a watchdog armed by the run (code 0) WHEN the node then ends with its own code
  // and a longer limit THEN the first deadline stands and the node's code is the one used.
  EXPECT_EXIT(
      {
        armTeardownWatchdog(0.2, 0);
        armTeardownWatchdog(60.0, 4);
        std::this_thread::sleep_for(std::chrono::seconds(30));
        std::exit(0);
      },
      testing::ExitedWithCode(4), "within 0.2 s");
}
