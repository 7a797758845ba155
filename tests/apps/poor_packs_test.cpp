// No useless pack is deployable: the pack the thesis's elbow runs at or below the Coulomb level
// give when fitted without screening (every identifiable ratio without a standard error, the
// fit's NMSE below the requirement) is not written without --accept-poor (exit 3); written with
// it, it is marked poor, an arm refit on it is poor too, and axo-arm refuses that arm pack (exit
// 1) unless given --allow-poor-pack.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/golden.hpp"
#include "support/process.hpp"

using namespace axo;

namespace {
const std::string kLogs = "data/exo-arm-logs/";
std::string real(const std::string& rel) { return (test::shared_dir() / kLogs / rel).string(); }

std::string last_line(const std::string& text) {
  const std::string t = text.substr(0, text.find_last_not_of('\n') + 1);
  return t.substr(t.find_last_of('\n') + 1);
}
}  // namespace

TEST(PoorPacks, TheUselessElbowPackIsNotWrittenAndTheArmRefusesItWhenItIs) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  test::TempDir dir;
  const std::string fit = test::app("axo-fit-motor");
  const std::string logs =
      real("elbow/motor1_rs_60_0.0.log") + " " + real("elbow/motor1_rs_60_0.05.log") + " " +
      real("elbow/motor1_sw_60_0.1.log") + " " + real("elbow/motor1_e_sin_no_0.5.log");
  const std::string elbow = dir / "elbow.pack.json";
  const std::string cmd =
      fit + " joint --joint elbow --no-screen --skip-joint-check --fit " + logs + " --out " + elbow;
  const auto refused = test::run_command(cmd);
  EXPECT_EQ(refused.exit_code(), 3) << refused.output;
  EXPECT_EQ(last_line(refused.output).rfind("verdict: POOR pack, not written", 0), 0u)
      << refused.output;
  EXPECT_NE(refused.output.find("not identifiable"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(elbow));

  const auto accepted = test::run_command(cmd + " --accept-poor");
  ASSERT_EQ(accepted.exit_code(), 0) << accepted.output;
  EXPECT_EQ(last_line(accepted.output).rfind("verdict: POOR pack, written marked poor", 0), 0u)
      << accepted.output;
  const nlohmann::json pack = test::read_json(elbow);
  EXPECT_TRUE(pack["quality"]["poor"].get<bool>());
  EXPECT_EQ(pack["quality"]["judged_on"], "fit");  // no --validate logs
  EXPECT_LT(pack["quality"]["pooled_nmse"].get<double>(), 0.8);

  // The arm refit on it: poor because of it (and written only when accepted).
  const std::string shoulder = dir / "shoulder.pack.json", arm = dir / "arm.pack.json";
  ASSERT_EQ(test::run_command(fit + " joint --joint shoulder --accept-poor --fit " +
                              real("shoulder/motor1_rs_60_0.1.log") + " --out " + shoulder)
                .exit_code(),
            0);
  const auto refit =
      test::run_command(fit + " arm --accept-poor --shoulder " + shoulder + " --elbow " + elbow +
                        " --fit " + real("both/motor2_both_sine.log") + ":" +
                        real("both/motor1_both_sine.log") + " --out " + arm);
  ASSERT_EQ(refit.exit_code(), 0) << refit.output;
  const nlohmann::json arm_pack = test::read_json(arm);
  ASSERT_TRUE(arm_pack["quality"]["poor"].get<bool>());
  bool names_the_elbow = false;
  for (const auto& r : arm_pack["quality"]["reasons"])
    names_the_elbow |= r.get<std::string>().find("built on the elbow pack marked poor") == 0;
  EXPECT_TRUE(names_the_elbow) << arm_pack["quality"];

  const std::string run = test::app("axo-arm") + " --arm " + arm +
                          " --link sim --hold --duration 0.1 --sim-unpaced --log ";
  const auto arm_refuses = test::run_command(run + (dir / "log1"));
  EXPECT_EQ(arm_refuses.exit_code(), 1) << arm_refuses.output;
  EXPECT_NE(arm_refuses.output.find("field 'quality'"), std::string::npos) << arm_refuses.output;
  EXPECT_NE(arm_refuses.output.find("--allow-poor-pack"), std::string::npos) << arm_refuses.output;
  const auto allowed = test::run_command(run + (dir / "log2") + " --allow-poor-pack");
  EXPECT_EQ(allowed.exit_code(), 0) << allowed.output;
}

TEST(PoorPacks, APoorCalibrationIsKeptInItsCheckpointAndWrittenAtOnceWhenAccepted) {
  test::TempDir dir;
  const std::string session = test::source_dir() / "datasets/synthetic/wearer/session.json";
  const std::string out = dir / "w.pack.json";
  // A calibration cut to 24 evaluations cannot reach the requirement on every exercise.
  const std::string cmd = test::app("axo-fit-muscle") + " --session " + session +
                          " --evaluations 24 --polish-iterations 1 --seed 3 --out " + out;
  const auto refused = test::run_command(cmd);
  ASSERT_EQ(refused.exit_code(), 3) << refused.output;
  EXPECT_NE(refused.output.find("verdict: POOR pack, not written"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(std::filesystem::exists(out + ".checkpoint.json"));
  const auto accepted = test::run_command(cmd + " --accept-poor");
  ASSERT_EQ(accepted.exit_code(), 0) << accepted.output;
  EXPECT_NE(accepted.output.find("resumed: "), std::string::npos) << accepted.output;
  EXPECT_TRUE(test::read_json(out)["quality"]["poor"].get<bool>());
  // --json: the refusal is a JSON error object with the exit code.
  const auto json = test::run_command("{ " + cmd + " --json --restart 2>/dev/null; }");
  ASSERT_EQ(json.exit_code(), 3) << json.output;
  const nlohmann::json error = nlohmann::json::parse(json.output)["error"];
  EXPECT_EQ(error["exit_code"], 3) << json.output;
  EXPECT_EQ(error["message"].get<std::string>().rfind("verdict: POOR pack, not written", 0), 0u);
}
