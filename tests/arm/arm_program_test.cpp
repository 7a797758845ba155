// axo-arm's control loop (arm_program.hpp) against a scripted link: every way of stopping ends in
// zero current, each fault is named and gives exit 2, a trajectory that does not start at the arm
// is refused before anything moves, a damaged pack on reload is refused while the loop runs on.
#include "axo/arm/arm_program.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "support/allocation_counter.hpp"
#include "support/process.hpp"

using namespace axo::arm;

namespace {

const std::string kPack = AXO_TEST_SOURCE_DIR "/datasets/synthetic/truth.pack.json";

/// A link that plays back a script of measurements and records every command.
class ScriptedLink final : public ArmLink {
 public:
  struct Step {
    ArmLink::Wait what{ArmLink::Wait::sample};
    std::array<double, 2> theta{0.2, 0.5}, dtheta{0.0, 0.0};
    std::array<int, 2> velocity_counts{511, 511};
    double time_s{-1};  ///< the link's clock; -1: 10 ms after the previous step
  };
  std::vector<Step> script;
  std::function<void(std::size_t)> on_step;  ///< called before step k is returned
  std::vector<std::array<double, 2>> sent;   ///< every command's currents (zero commands apart)
  std::vector<std::array<bool, 2>> enabled;  ///< every command's enable flags
  std::size_t zeros{0};
  bool last_was_zero{false};
  std::string describe() const override { return "scripted link"; }
  double period_s() const override { return 0.01; }
  Wait wait(LinkSample& out, double timeout_s, std::string& error) override {
    // A silent link: the whole timeout passes, and it stays silent (the step is not consumed).
    if (k_ >= script.size() || script[k_].what == Wait::timeout) {
      std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, timeout_s)));
      return Wait::timeout;
    }
    if (on_step) on_step(k_);
    const Step& s = script[k_++];
    if (s.what == Wait::malformed) error = "line 7: garbage";
    if (s.what != Wait::sample) return s.what;
    out.time_s = s.time_s >= 0 ? s.time_s : 0.01 * static_cast<double>(k_);
    for (int j = 0; j < 2; ++j) {
      out.joint[j] = {s.theta[j], s.dtheta[j], 0.0};
      out.counts[j] = {500, s.velocity_counts[j], 512};
    }
    return Wait::sample;
  }
  LinkEcho send(const LinkCommand& c) override {
    sent.push_back(c.current_A);
    enabled.push_back(c.enable);
    last_was_zero = false;
    LinkEcho e;
    e.current_A = c.current_A;
    return e;
  }
  bool send_zero() noexcept override {
    ++zeros;
    last_was_zero = true;
    return true;
  }

 private:
  std::size_t k_{0};
};

ArmRunResult run(ScriptedLink& link, ArmProgramOptions o, const axo::test::TempDir& d,
                 const std::string& pack = kPack) {
  o.log_dir = d / "log";
  clear_arm_requests();
  const PackPaths paths{pack, "", std::nullopt};
  return run_arm(link, paths, load_packs(paths), o);
}

std::vector<ScriptedLink::Step> steady(int n) { return std::vector<ScriptedLink::Step>(n); }

}  // namespace

TEST(ArmProgram, HoldsThePostureForTheDurationAndEndsOnZero) {
  axo::test::TempDir d("prog-hold");
  ScriptedLink link;
  link.script = steady(60);
  ArmProgramOptions o;
  o.mode = ArmMode::hold;
  o.duration_s = 0.3;
  const ArmRunResult r = run(link, o, d);
  EXPECT_EQ(r.reason, StopReason::finished);
  EXPECT_EQ(r.exit_code(), 0);
  EXPECT_TRUE(link.last_was_zero);
  ASSERT_GE(link.sent.size(), 29u);
  EXPECT_GT(std::abs(link.sent[5][0]), 0.05);  // the shoulder held against gravity
  // Every tick is in the log, then the stop row.
  const std::string log = axo::test::slurp(d / "log/arm.log");
  EXPECT_EQ(static_cast<long>(std::count(log.begin(), log.end(), '\n')),
            2 /*header*/ + 1 /*start note*/ + r.stats.ticks + 1 /*stop row*/ + 1 /*stop note*/);
  EXPECT_NE(log.find("# stop: finished"), std::string::npos);
}

TEST(ArmProgram, EachFaultCommandsZeroAndExitsTwo) {
  struct Case {
    ScriptedLink::Step bad;
    StopReason reason;
    std::string words;
  };
  ScriptedLink::Step silence{ArmLink::Wait::timeout}, garbage{ArmLink::Wait::malformed},
      failed{ArmLink::Wait::failed}, nan_angle, rail, too_far, shoulder_low, repeated, restarted;
  repeated.time_s = 0.10;  // the same time as the tenth step's
  restarted.time_s = 0.0;  // a board that restarted its clock
  nan_angle.theta = {0.2, NAN};
  rail.velocity_counts = {511, 1023};
  too_far.theta = {0.2, 152.5 * M_PI / 180};  // 150 deg + 2.5: beyond the 2 deg tolerance
  shoulder_low.theta = {-62.5 * M_PI / 180, 0.5};
  const std::vector<Case> cases{
      {silence, StopReason::silence, "no complete measurement for 45 ms"},
      {garbage, StopReason::malformed, "line 7: garbage"},
      {failed, StopReason::link_error, ""},
      {nan_angle, StopReason::non_finite, "elbow: a reading is not finite"},
      {rail, StopReason::out_of_range, "elbow: velocity"},
      {too_far, StopReason::beyond_joint_range, "elbow: angle 152.5"},
      {shoulder_low, StopReason::beyond_joint_range, "shoulder: angle -62.5"},
      {repeated, StopReason::malformed,
       "the link's clock did not advance: a measurement at 0.090 s after one at 0.090 s"},
      {restarted, StopReason::malformed,
       "the link's clock did not advance: a measurement at -0.010 s after one at 0.090 s"},
  };
  for (const auto& c : cases) {
    axo::test::TempDir d("prog-fault");
    ScriptedLink link;
    link.script = steady(10);
    link.script.push_back(c.bad);
    link.script.push_back({});  // a good sample after the fault must not be used
    ArmProgramOptions o;
    o.mode = ArmMode::hold;
    const ArmRunResult r = run(link, o, d);
    EXPECT_EQ(r.reason, c.reason) << c.words;
    EXPECT_EQ(r.exit_code(), 2);
    EXPECT_NE(r.detail.find(c.words), std::string::npos) << r.detail;
    EXPECT_TRUE(link.last_was_zero);
    EXPECT_EQ(link.sent.size(), 10u);  // nothing after the fault
    EXPECT_NE(
        axo::test::slurp(d / "log/arm.log").find(std::string(",") + to_string(c.reason) + ","),
        std::string::npos);
  }
  // A reading within 2 degrees beyond the range (an end stop, quantisation) is not a fault.
  axo::test::TempDir d("prog-tol");
  ScriptedLink link;
  link.script = steady(5);
  link.script[2].theta = {0.2, -1.5 * M_PI / 180};
  ArmProgramOptions o;
  o.duration_s = 0.04;
  EXPECT_EQ(run(link, o, d).reason, StopReason::finished);
}

TEST(ArmProgram, ATrajectoryThatDoesNotStartAtTheArmIsRefusedBeforeAnythingMoves) {
  axo::test::TempDir d("prog-traj");
  const JointTrajectory tr({0.0, 1.0}, {{{0.2, 1.0}}, {{0.3, 1.2}}});  // elbow 1.0, arm at 0.5
  ScriptedLink link;
  link.script = steady(10);
  ArmProgramOptions o;
  o.mode = ArmMode::trajectory;
  o.trajectory = &tr;
  try {
    run(link, o, d);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--trajectory starts at elbow 1.0"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(link.sent.empty());
  EXPECT_TRUE(link.last_was_zero);
}

TEST(ArmProgram, AStopRequestEndsOnZeroWithExitZero) {
  axo::test::TempDir d("prog-stop");
  ScriptedLink link;
  link.script = steady(100);
  link.on_step = [](std::size_t k) {
    if (k == 20) request_arm_stop();
  };
  ArmProgramOptions o;
  o.log_dir = d / "log";
  clear_arm_requests();
  const PackPaths paths{kPack, "", std::nullopt};
  const ArmRunResult r = run_arm(link, paths, load_packs(paths), o);
  EXPECT_EQ(r.reason, StopReason::interrupted);
  EXPECT_EQ(r.exit_code(), 0);
  EXPECT_TRUE(link.last_was_zero);
  EXPECT_EQ(link.sent.size(), 21u);  // the tick whose measurement was in flight completes
  clear_arm_requests();
}

TEST(ArmProgram, AReloadOfADamagedPackIsRefusedAndTheLoopRunsOn) {
  axo::test::TempDir d("prog-reload");
  const std::string pack = d / "arm.pack.json";
  std::filesystem::copy_file(kPack, pack);
  ScriptedLink link;
  link.script = steady(300);
  link.on_step = [&](std::size_t k) {
    if (k == 10) {
      std::ofstream(pack) << "{ \"format\": \"axo-pack\", truncated";
      request_arm_reload();
    }
    if (k > 10 && k < 250) std::this_thread::sleep_for(std::chrono::microseconds(200));
  };
  ArmProgramOptions o;
  o.duration_s = 2.5;
  const ArmRunResult r = run(link, o, d, pack);
  EXPECT_EQ(r.reason, StopReason::finished);
  EXPECT_EQ(r.stats.reloads, 0);
  EXPECT_EQ(r.stats.reloads_refused, 1);
  EXPECT_NE(
      axo::test::slurp(d / "log/arm.log")
          .find("# reload refused, the running packs stay: " + pack + ": not a JSON document"),
      std::string::npos);
  EXPECT_GT(link.sent.size(), 200u);
}

TEST(ArmProgram, RefusesAnUnwritableLogFolderBeforeAnythingMoves) {
  ScriptedLink link;
  link.script = steady(10);
  ArmProgramOptions o;
  o.log_dir = "/proc/no/such/folder";
  const PackPaths paths{kPack, "", std::nullopt};
  EXPECT_THROW(run_arm(link, paths, load_packs(paths), o), std::runtime_error);
  EXPECT_TRUE(link.sent.empty());
}

TEST(ArmProgram, TheSteadyLoopAllocatesNothing) {
  // Between tick 50 and tick 550 of a trajectory run (the log writer thread draining beside it),
  // nothing on any thread takes memory from the heap: the loop, the controller, the link's parsing
  // and the log's ring and row formatting all run in what they reserved at the start.
  axo::test::TempDir d("prog-alloc");
  std::vector<double> ts;
  std::vector<std::array<double, 2>> th;
  for (int k = 0; k <= 60; ++k) {
    ts.push_back(0.1 * k);
    th.push_back({0.2 + 0.002 * k, 0.5 + 0.004 * k});
  }
  const JointTrajectory tr(ts, th);
  ScriptedLink link;
  link.script = steady(700);
  link.sent.reserve(1000);
  link.enabled.reserve(1000);
  long at50 = 0, at550 = 0;
  link.on_step = [&](std::size_t k) {
    if (k == 50) at50 = axo::test::allocations();
    if (k == 550) at550 = axo::test::allocations();
  };
  ArmProgramOptions o;
  o.mode = ArmMode::trajectory;
  o.trajectory = &tr;
  o.duration_s = 6.5;
  const ArmRunResult r = run(link, o, d);
  EXPECT_EQ(r.reason, StopReason::finished);
  EXPECT_EQ(at550 - at50, 0);
}

TEST(ArmProgram, ABoardThatNeverSpeaksIsSilenceAfterTheStartBudget) {
  // The first measurement may take up to 3 s (an Arduino-class board resets when its port opens);
  // a board that never speaks is then a fault like any silence, with zero current throughout.
  axo::test::TempDir d("prog-mute");
  ScriptedLink link;  // empty script: every wait times out
  ArmProgramOptions o;
  const ArmRunResult r = run(link, o, d);
  EXPECT_EQ(r.reason, StopReason::silence);
  EXPECT_NE(r.detail.find("no complete measurement for 3000 ms since the start"), std::string::npos)
      << r.detail;
  EXPECT_TRUE(link.sent.empty());
  EXPECT_TRUE(link.last_was_zero);
}
