// Every real log of the thesis experiments (../shared/data/exo-arm-logs) loads, with the channel
// roles and units its README states.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <numbers>

#include "axo/ident/io/controller_log.hpp"
#include "axo/ident/io/input_log.hpp"
#include "axo/ident/io/log_summary.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "support/golden.hpp"

namespace fs = std::filesystem;
using namespace axo::ident;

TEST(RealLogs, EveryLogLoadsWithTheDocumentedChannelsAndUnits) {
  AXO_REQUIRE_SHARED("data/exo-arm-logs/README.md");
  const fs::path root = axo::test::shared_dir() / "data/exo-arm-logs";
  int motor = 0, input = 0;
  for (const char* folder : {"elbow", "shoulder", "both"}) {
    for (const auto& e : fs::directory_iterator(root / folder)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("input_", 0) == 0) {
        const InputLog log = read_input_log(e.path().string());
        std::cout << folder << "/" << summarize(log) << "\n";
        ++input;
        continue;
      }
      const MotorLog log = read_motor_log(e.path().string(), AngleUnitChoice::detect);
      std::cout << folder << "/" << summarize(log) << "\n";
      ++motor;
      const bool bench = std::string(folder) != "both";
      const bool motor2 = name.rfind("motor2_", 0) == 0;
      // Bench logs: motor2 is an unconnected input (README "Layout and channels").
      EXPECT_EQ(looks_unconnected(log), bench && motor2) << name;
      // Units (README "Units and timing"): radians only in both_new* and both_march_*.
      const bool radians = name.find("both_new") != std::string::npos ||
                           name.find("both_march") != std::string::npos;
      if (!(bench && motor2)) {
        EXPECT_EQ(log.angle_unit, radians ? AngleUnit::radians : AngleUnit::degrees) << name;
      }
    }
  }
  EXPECT_EQ(motor, 2 * input);
  EXPECT_GT(input, 30);
}

TEST(RealLogs, TimingAndQuantisationAreAsTheReadmeSays) {
  AXO_REQUIRE_SHARED("data/exo-arm-logs/elbow/motor1_rs_60_0.1.log");
  const fs::path root = axo::test::shared_dir() / "data/exo-arm-logs";
  const MotorLog log = read_motor_log((root / "elbow/motor1_rs_60_0.1.log").string());
  const MotorLogStats s = motor_log_stats(log);
  EXPECT_NEAR(s.median_interval_s, 0.010, 1e-12);
  EXPECT_NEAR(s.angle_joint_rad.quantum * 180 / std::numbers::pi, 0.296, 0.001);
  EXPECT_NEAR(s.velocity_motor_rad_s.quantum, 0.614, 0.001);
  EXPECT_NEAR(s.current_A.quantum, 0.005865, 1e-6);
  EXPECT_EQ(log.size(), 5999u);  // wc -l says 6000 with the header
}

TEST(RealLogs, TheThesisControllersClosedLoopLogsLoad) {
  AXO_REQUIRE_SHARED("data/exo-arm-logs/controller/pid_100Hz.log");
  const fs::path root = axo::test::shared_dir() / "data/exo-arm-logs/controller";
  int files = 0;
  for (const auto& e : fs::directory_iterator(root)) {
    if (e.path().extension() != ".log") continue;  // minjerk.csv is the replayed reference
    const ControllerLog log = read_controller_log(e.path().string());
    ++files;
    std::cout << e.path().filename().string() << ": " << log.size() << " rows over "
              << log.time_s.back() - log.time_s.front() << " s\n";
    // The data README: short runs of 28-50 rows, shoulder id 0 then elbow id 1.
    EXPECT_GE(log.size(), 28u);
    EXPECT_LE(log.size(), 50u);
    for (const auto& row : log.joint) {
      EXPECT_EQ(row[0].id, 0);
      EXPECT_EQ(row[1].id, 1);
    }
  }
  EXPECT_EQ(files, 4);
  // Row 1 of pid_100Hz.log is the startup sample: theta_d 1.57 and PWM 230 on both joints.
  const ControllerLog pid = read_controller_log((root / "pid_100Hz.log").string());
  EXPECT_DOUBLE_EQ(pid.joint[0][0].theta_ref_rad, 1.57);
  EXPECT_EQ(pid.joint[0][0].pwm, 230);
  EXPECT_EQ(pid.joint[0][1].pwm, 230);
}
