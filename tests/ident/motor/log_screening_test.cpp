// Log screening on the thesis's real logs (../shared/data/exo-arm-logs): every problem its data
// README lists is found, with its time span within 0.2 s of the README's (or, where the README
// gives no time, of the rows that show it, found here by reading the file independently); the
// thesis's fit sets, given with no hand-typed window, reach the thesis's fit NMSE; and the
// command line refuses a swapped pair, a wrong joint and a failed validation run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

using namespace axo;
using namespace axo::ident;

namespace {

const std::string kLogs = "data/exo-arm-logs/";

std::string real(const std::string& rel) { return (test::shared_dir() / kLogs / rel).string(); }

LogScreening screen(const std::string& rel, models::JointId joint) {
  return screen_motor_log(read_motor_log(real(rel)), joint, load_motor_fit_config());
}

std::vector<ScreeningFinding> of_kind(const LogScreening& s, FindingKind k) {
  std::vector<ScreeningFinding> out;
  for (const auto& f : s.findings)
    if (f.kind == k) out.push_back(f);
  return out;
}

constexpr auto kElbow = models::JointId::elbow;
constexpr auto kShoulder = models::JointId::shoulder;

}  // namespace

TEST(Screening, EndStopContactsOfTheElbow) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  // README: "one touch in rs_60_0.3 at 33.9 s"; sw_60_0.3 "from 58.5 s, as the notes say".
  const auto rs = of_kind(screen("elbow/motor1_rs_60_0.3.log", kElbow), FindingKind::end_stop);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_NEAR(rs[0].start_s, 33.9, 0.2);
  const auto sw = of_kind(screen("elbow/motor1_sw_60_0.3.log", kElbow), FindingKind::end_stop);
  ASSERT_FALSE(sw.empty());
  EXPECT_NEAR(sw[0].start_s, 58.5, 0.2);
  // e_sq_0.4 and sw_60_0.5 run into both stops (about -3 and 146 deg).
  for (const char* f : {"elbow/motor1_e_sq_0.4.log", "elbow/motor1_sw_60_0.5.log"})
    EXPECT_FALSE(of_kind(screen(f, kElbow), FindingKind::end_stop).empty()) << f;
  // A log that stays clear of the stops has none.
  EXPECT_TRUE(of_kind(screen("elbow/motor1_rs_60_0.2.log", kElbow), FindingKind::end_stop).empty());
}

TEST(Screening, TheStallAtTheEndOfElbowSw02) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  // README: "elbow sw_60_0.2 stalls (stiction) at 19 deg for its last 1.5 s".
  const LogScreening s = screen("elbow/motor1_sw_60_0.2.log", kElbow);
  const auto st = of_kind(s, FindingKind::stall);
  ASSERT_EQ(st.size(), 1u);
  const MotorLog log = read_motor_log(real("elbow/motor1_sw_60_0.2.log"));
  const double end = log.time_s.back() - log.time_s.front();
  EXPECT_NEAR(st[0].start_s, end - 1.5, 0.2);
  EXPECT_NEAR(st[0].end_s, end, 0.2);
  EXPECT_NE(st[0].reason.find("19"), std::string::npos) << st[0].reason;
}

TEST(Screening, ShoulderAngleOutOfRangeKeepsTheVelocity) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  for (const char* f : {"shoulder/motor1_rs_60_0.3.log", "shoulder/motor1_rs_60_0.5.log",
                        "shoulder/motor1_s_sin_no_0.3.log", "shoulder/motor1_sw_60_0.3.log"}) {
    // Independently: the first and last rows reading the ADC's rail (-98.8 deg).
    const MotorLog log = read_motor_log(real(f));
    double first = NAN, last = NAN;
    for (std::size_t k = 1; k < log.size(); ++k)
      if (log.angle_joint_rad[k] * 180 / M_PI < -90) {
        if (std::isnan(first)) first = log.time_s[k] - log.time_s[0];
        last = log.time_s[k] - log.time_s[0];
      }
    ASSERT_FALSE(std::isnan(first)) << f;
    const auto out = of_kind(screen(f, kShoulder), FindingKind::angle_out_of_range);
    ASSERT_FALSE(out.empty()) << f;
    EXPECT_NEAR(out.front().start_s, first, 0.2) << f;
    EXPECT_NEAR(out.back().end_s, last, 0.2) << f;
    for (const auto& o : out) EXPECT_FALSE(o.excludes_velocity) << f;
  }
}

TEST(Screening, FailedRunsAndTheUnconnectedChannel) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  for (const char* f : {"shoulder/motor1_s_sin_no_2.log", "shoulder/motor1_s_sin_no_3.log",
                        "shoulder/motor1_s_sq_1.log", "shoulder/motor1_s_sq_no_1.3.log",
                        "shoulder/motor1_s_sq_0.3.log"}) {
    const LogScreening s = screen(f, kShoulder);
    const auto failed = of_kind(s, FindingKind::failed_run);
    ASSERT_EQ(failed.size(), 1u) << f;
    EXPECT_NEAR(failed[0].end_s - failed[0].start_s, s.duration_s, 0.2) << f;
    EXPECT_GT(s.excluded_fraction(), 0.99) << f;
    // Nothing commanded and the joint still: the current channel's zero, within a count of 0.
    ASSERT_TRUE(s.current_zero.A.has_value()) << f;
    EXPECT_NEAR(*s.current_zero.A, 0.0, 0.005865) << f;
    EXPECT_TRUE(s.current_zero.warning.empty()) << f;
  }
  EXPECT_TRUE(
      of_kind(screen("shoulder/motor1_rs_60_0.1.log", kShoulder), FindingKind::failed_run).empty());
  // The bench logs' motor2 is an unconnected input.
  EXPECT_FALSE(
      of_kind(screen("elbow/motor2_rs_60_0.1.log", kElbow), FindingKind::unconnected).empty());
  try {
    prepare_joint_log(real("elbow/motor2_rs_60_0.1.log"), kElbow, load_motor_fit_config(),
                      LogRole::fit);
    ADD_FAILURE() << "an unconnected channel was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unconnected"), std::string::npos) << e.what();
  }
}

TEST(Screening, TooLittleExcitationIsFoundOnExactlyTheLogsTheReadmeNames) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  // README: "runs at or below the Coulomb level barely move (elbow rs_60_0.0, rs_60_0.05,
  // sw_60_0.1, e_sin_no_0.5; shoulder s_sin_no_1.1)". The failed runs say so instead.
  const std::set<std::string> named = {
      "elbow/motor1_rs_60_0.0.log", "elbow/motor1_rs_60_0.05.log", "elbow/motor1_sw_60_0.1.log",
      "elbow/motor1_e_sin_no_0.5.log", "shoulder/motor1_s_sin_no_1.1.log"};
  for (const char* joint : {"elbow", "shoulder"})
    for (const auto& e : std::filesystem::directory_iterator(test::shared_dir() / kLogs / joint)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("motor1_", 0) != 0) continue;
      const std::string rel = std::string(joint) + "/" + name;
      const LogScreening s = screen(rel, std::string(joint) == "elbow" ? kElbow : kShoulder);
      const auto low = of_kind(s, FindingKind::low_excitation);
      EXPECT_EQ(low.size(), named.count(rel)) << rel;
      if (low.empty()) continue;
      EXPECT_NEAR(low[0].end_s - low[0].start_s, s.duration_s, 1e-9) << rel;  // the whole log
      EXPECT_NE(low[0].reason.find("stiction"), std::string::npos) << low[0].reason;
    }
}

TEST(Screening, TheClockGapOfElbowESinNo06) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  // README: "one internal gap of 162 ms (elbow e_sin_no_0.6)".
  const LogScreening s = screen("elbow/motor1_e_sin_no_0.6.log", kElbow);
  const auto gaps = of_kind(s, FindingKind::clock_gap);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].end_s - gaps[0].start_s, 0.162, 0.002);
  // The record is split there; the 0.1 s before the gap is too short to simulate (under 50 rows)
  // and is dropped, so the one record left starts after the gap.
  const PreparedLog p = prepare_joint_log(real("elbow/motor1_e_sin_no_0.6.log"), kElbow,
                                          load_motor_fit_config(), LogRole::validation);
  ASSERT_EQ(p.records.size(), 1u);
  const MotorLog log = read_motor_log(real("elbow/motor1_e_sin_no_0.6.log"));
  EXPECT_GE(p.records[0].time_s.front() - log.time_s.front(), gaps[0].end_s - 1e-9);
}

TEST(Screening, VelocityZeroOfTheRealLogsIsWithinACountOfAdc509) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  // README: "zero speed reads ADC 509 (about -1.54 rad/s)" on the bench logs.
  for (const char* f : {"elbow/motor1_rs_60_0.1.log", "elbow/motor1_sw_60_0.3.log",
                        "shoulder/motor1_rs_60_0.1.log", "shoulder/motor1_s_sin_no_1.5.log"}) {
    const LogScreening s = screen(f, std::string(f).rfind("elbow", 0) == 0 ? kElbow : kShoulder);
    EXPECT_EQ(s.velocity_zero.method, "angle") << f;
    EXPECT_NEAR(s.velocity_zero.rad_s, -1.53545, 0.61418) << f;
  }
}

// Thesis Table 6.1 sets as the data README names them, with no window typed: the screening finds
// the contacts and the stall itself, and both methods reach the thesis's fit NMSE (section 6.2.4).
TEST(Screening, ThesisFitSetsWithoutWindowsReachTheThesisFitNmse) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  const MotorFitConfig c = load_motor_fit_config();
  struct Set {
    models::JointId joint;
    std::vector<std::string> logs;
    double thesis_fit_nmse;
  };
  const Set sets[2] = {
      {kElbow,
       {"elbow/motor1_rs_60_0.1.log", "elbow/motor1_rs_60_0.2.log", "elbow/motor1_rs_60_0.3.log",
        "elbow/motor1_sw_60_0.2.log", "elbow/motor1_sw_60_0.3.log"},
       0.927},
      {kShoulder,
       {"shoulder/motor1_rs_60_0.1.log", "shoulder/motor1_rs_60_0.3.log",
        "shoulder/motor1_rs_60_0.5.log", "shoulder/motor1_sw_60_0.3.log",
        "shoulder/motor1_sw_60_0.5.log"},
       0.971}};
  for (const Set& s : sets) {
    std::vector<PreparedLog> prepared;
    for (const auto& l : s.logs)
      prepared.push_back(prepare_joint_log(real(l), s.joint, c, LogRole::fit));
    const auto fit = records_of(prepared);
    const JointFitResult two = fit_joint_two_stage(s.joint, fit, {}, c);
    const OneStageResult one = fit_joint_one_stage(s.joint, fit, {}, c, &two.params.motor);
    std::printf("%s, no windows: fit NMSE two-stage %.4f, one-stage %.4f (thesis %.3f)\n",
                models::to_string(s.joint), two.fit.pooled_nmse, one.fit.pooled_nmse,
                s.thesis_fit_nmse);
    EXPECT_GE(two.fit.pooled_nmse, s.thesis_fit_nmse) << models::to_string(s.joint);
    EXPECT_GE(one.fit.pooled_nmse, s.thesis_fit_nmse) << models::to_string(s.joint);
  }
}

// Through the command line: refusals name the file and say why; nothing is written.
TEST(MotorFitRefusals, WrongJointSwappedPairAndAFailedValidationRun) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  test::TempDir dir;
  const std::string out = dir / "p.json";
  const std::string fit = test::app("axo-fit-motor");
  {
    const auto r = test::run_command(fit + " joint --joint elbow --fit " +
                                     real("shoulder/motor1_rs_60_0.1.log") + " " +
                                     real("shoulder/motor1_rs_60_0.3.log") + " --out " + out);
    EXPECT_NE(r.exit_code(), 0) << r.output;
    EXPECT_NE(r.output.find("look like the shoulder's, not the elbow's"), std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  {
    const auto r = test::run_command(fit + " joint --joint shoulder --fit " +
                                     real("elbow/motor1_rs_60_0.1.log") + " " +
                                     real("elbow/motor1_rs_60_0.2.log") + " --out " + out);
    EXPECT_NE(r.exit_code(), 0) << r.output;
    EXPECT_NE(r.output.find("look like the elbow's, not the shoulder's"), std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  {
    // A failed validation run is skipped (not scored), named in the table, and the fit goes on.
    const auto r = test::run_command(fit + " joint --joint shoulder --accept-poor --fit " +
                                     real("shoulder/motor1_rs_60_0.1.log") + " --validate " +
                                     real("shoulder/motor1_s_sin_no_2.log") + " --out " + out);
    EXPECT_EQ(r.exit_code(), 0) << r.output;
    const auto table = r.output.find("skipped logs (1):");
    ASSERT_NE(table, std::string::npos) << r.output;
    EXPECT_NE(r.output.find("motor1_s_sin_no_2.log", table), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("failed run", table), std::string::npos) << r.output;
    std::filesystem::remove(out);
  }
  // A right pairing fits; the same pair swapped is refused before any fitting. One log per joint
  // makes poor packs (the viscous term on its bound): accepted, this is about the pairing.
  const std::string sh = dir / "s.json", el = dir / "e.json";
  ASSERT_EQ(test::run_command(fit + " joint --joint shoulder --accept-poor --fit " +
                              real("shoulder/motor1_rs_60_0.1.log") + " --out " + sh)
                .exit_code(),
            0);
  ASSERT_EQ(test::run_command(fit + " joint --joint elbow --accept-poor --fit " +
                              real("elbow/motor1_rs_60_0.2.log") + " --out " + el)
                .exit_code(),
            0);
  const std::string both = real("both/");
  const auto swapped =
      test::run_command(fit + " arm --shoulder " + sh + " --elbow " + el + " --fit " + both +
                        "motor1_both_sine.log:" + both + "motor2_both_sine.log --out " + out);
  // The only pair skipped: nothing left to fit, refused with the table.
  EXPECT_EQ(swapped.exit_code(), 1) << swapped.output;
  EXPECT_NE(swapped.output.find("no fit log is usable"), std::string::npos) << swapped.output;
  EXPECT_NE(swapped.output.find("the pair looks swapped"), std::string::npos) << swapped.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto right = test::run_command(fit + " arm --accept-poor --shoulder " + sh + " --elbow " +
                                       el + " --fit " + both + "motor2_both_sine.log:" + both +
                                       "motor1_both_sine.log --out " + out);
  EXPECT_EQ(right.exit_code(), 0) << right.output;
  // axo-validate refuses the failed run too; --no-screen scores it (the user's override).
  const auto refused =
      test::run_command(test::app("axo-validate") + " --pack " + sh + " --motor-log " +
                        real("shoulder/motor1_s_sin_no_2.log") + " --out " + (dir / "rep"));
  EXPECT_EQ(refused.exit_code(), 1) << refused.output;
  EXPECT_NE(refused.output.find("failed run"), std::string::npos) << refused.output;
  const auto overridden = test::run_command(
      fit + " joint --joint shoulder --no-screen --method one-stage --accept-poor --fit " +
      real("shoulder/motor1_rs_60_0.1.log") + " --validate " +
      real("shoulder/motor1_s_sin_no_2.log") + " --out " + out);
  EXPECT_EQ(overridden.exit_code(), 0) << overridden.output;
}
