// Exit codes mean something: every command lists them in its --help; 0 success, 1 bad
// input, 2 usage (an unknown option or command, a count out of range refused in words), 3 a
// failing verdict of axo-validate, whose console marks each failing record; 130 is tested in
// stop_and_resume_test. axo-validate refuses an unusable --out before it scores anything.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "axo/ident/validate/pack_validation.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using axo::test::TempDir;

namespace {

const std::string kApps = std::string(AXO_TEST_BINARY_DIR) + "/apps/";
const std::string kData = (axo::test::source_dir() / "datasets/synthetic").string();

axo::test::ChildOutcome run(const std::vector<std::string>& argv, const TempDir& t) {
  return axo::test::run_to_end(argv, t.path().string());
}

const std::vector<std::string> kTools = {
    kApps + "axo-simulate",       kApps + "axo-inspect",
    kApps + "axo-fit-motor",      kApps + "axo-fit-muscle",
    kApps + "axo-validate",       kApps + "axo-pack",
    kApps + "axo-controller-sim", std::string(AXO_TEST_BINARY_DIR) + "/bench/axo-bench"};

/// A joint-motor pack of the bundled elbow, fitted once for the tests below.
std::string elbow_pack(const TempDir& t) {
  const std::string out = t / "elbow.json";
  const auto r = run(
      {kApps + "axo-fit-motor", "joint", "--joint", "elbow", "--fit",
       kData + "/elbow/motor1_rs_60_0.1.log", kData + "/elbow/motor1_sw_60_0.2.log", "--out", out},
      t);
  EXPECT_EQ(r.code, 0) << r.err;
  return out;
}

}  // namespace

TEST(ExitCodes, EveryHelpListsThemAndExitsZero) {
  TempDir t("help");
  for (const auto& tool : kTools) {
    const auto r = run({tool, "--help"}, t);
    EXPECT_EQ(r.code, 0) << tool;
    EXPECT_NE(r.out.find("Exit codes: 0 success; 1 bad input"), std::string::npos) << tool;
    EXPECT_NE(r.out.find("130 interrupted"), std::string::npos) << tool;
  }
  EXPECT_NE(run({kApps + "axo-validate", "--help"}, t).out.find("3 a verdict fails"),
            std::string::npos);
  // axo-arm keeps the on-arm program's codes (2 is a safety stop there), and says so.
  const auto arm = run({kApps + "axo-arm", "--help"}, t);
  EXPECT_EQ(arm.code, 0);
  EXPECT_NE(arm.out.find("Exit codes: 0 finished"), std::string::npos);
}

TEST(ExitCodes, UsageErrorsAreTwo) {
  TempDir t("usage");
  for (const auto& tool : kTools) {
    const auto r = run({tool, "--no-such-option"}, t);
    EXPECT_EQ(r.code, 2) << tool << ": " << r.err;
  }
  const auto pack = run({kApps + "axo-pack", "frobnicate"}, t);
  EXPECT_EQ(pack.code, 2);
  EXPECT_NE(pack.err.find("unknown command 'frobnicate'; the commands are keygen, sign, verify"),
            std::string::npos)
      << pack.err;
  const auto threads = run({kApps + "axo-fit-muscle", "--session", kData + "/wearer/session.json",
                            "--threads", "0", "--out", t / "x.json"},
                           t);
  EXPECT_EQ(threads.code, 2);
  EXPECT_NE(threads.err.find("--threads: '0': must be a whole number from 1 to 1024"),
            std::string::npos)
      << threads.err;
  EXPECT_LT(threads.err.size(), 200u) << "a range of 300 digits again?";
  const auto missing = run({kApps + "axo-validate", "--out", t / "r"}, t);
  EXPECT_EQ(missing.code, 2) << missing.err;
  // A wearer the bench does not know, before any session is simulated: the known ones named.
  const auto wearer = run({std::string(AXO_TEST_BINARY_DIR) + "/bench/axo-bench", "calibration",
                           "--wearer", "held-out-99", "--work", t / "work"},
                          t);
  EXPECT_EQ(wearer.code, 2) << wearer.err;
  EXPECT_NE(wearer.err.find("held-out-99"), std::string::npos) << wearer.err;
  EXPECT_NE(wearer.err.find("held-out-12"), std::string::npos) << wearer.err;
  EXPECT_FALSE(fs::exists(t / "work"));
}

TEST(ExitCodes, BadInputIsOne) {
  TempDir t("bad");
  std::ofstream(t / "garbage.log") << "time,angle,velocity,current\n0,1,2,x\n";
  const auto r = run({kApps + "axo-fit-motor", "joint", "--joint", "elbow", "--fit",
                      t / "garbage.log", "--out", t / "p.json"},
                     t);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("garbage.log:2: column 'current': 'x' is not a number"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(t / "p.json"));
}

TEST(ExitCodes, AFailingVerdictIsThreeAndItsRecordIsMarked) {
  TempDir t("verdict");
  const std::string pack = elbow_pack(t);
  // The elbow's pack scored on the elbow: passes, 0.
  const auto pass = run({kApps + "axo-validate", "--pack", pack, "--motor-log",
                         kData + "/elbow/motor1_rs_60_0.3.log", "--out", t / "pass"},
                        t);
  EXPECT_EQ(pass.code, 0) << pass.err;
  // ... and on the shoulder's log beside it: that record fails, and so the run: 3.
  const auto fail = run(
      {kApps + "axo-validate", "--pack", pack, "--motor-log", kData + "/elbow/motor1_rs_60_0.3.log",
       "--motor-log", kData + "/shoulder/motor1_rs_60_0.2.log", "--out", t / "fail"},
      t);
  EXPECT_EQ(fail.code, 3) << fail.err;
  EXPECT_NE(fail.out.find("FAIL (below the requirement)"), std::string::npos) << fail.out;
  EXPECT_NE(fail.out.find("verdict: FAIL (exit code 3)"), std::string::npos) << fail.out;
  EXPECT_TRUE(fs::exists(t / "fail/report.html"));
  // Every file scored is in report.json's provenance, with its hash.
  const auto report = axo::test::read_json(t / "fail/report.json");
  ASSERT_EQ(report["inputs"].size(), 3u);
  EXPECT_EQ(report["inputs"][0]["path"], pack);
  EXPECT_EQ(report["inputs"][2]["path"], kData + "/shoulder/motor1_rs_60_0.2.log");
  EXPECT_EQ(report["inputs"][2]["sha256"].get<std::string>().size(), 64u);
  // One verdict everywhere: report.json's `pass` is the exit code's, whatever the pooled score;
  // `pooled_pass` is the pooled score's alone; the page's verdict cell says FAIL.
  const auto& pr = report["packs"][0];
  EXPECT_EQ(pr["pass"], false);
  EXPECT_EQ(pr["pooled_pass"], pr["pooled_nmse"].get<double>() >= pr["requirement"].get<double>());
  const std::string html = axo::test::slurp(t / "fail/report.html");
  EXPECT_NE(html.find("class=\"l fail\">FAIL"), std::string::npos);
  EXPECT_EQ(html.find("PASS pooled"), std::string::npos);
  // The page opens with the verdict in words, as does report.json: FAIL here, PASS for the pass.
  EXPECT_NE(html.find("<div id=verdict-banner class=some-fail><p class=\"big fail\">FAIL: 1 of 1 "
                      "pack fails"),
            std::string::npos);
  EXPECT_EQ(report["pass"], false);
  EXPECT_FALSE(pr["explanation"]["causes"].empty());
  EXPECT_NE(fail.out.find("  why: "), std::string::npos) << fail.out;
  const std::string passed = axo::test::slurp(t / "pass/report.html");
  EXPECT_NE(
      passed.find("<div id=verdict-banner class=all-pass><p class=\"big pass\">PASS: the pack "
                  "passes"),
      std::string::npos);
  EXPECT_EQ(axo::test::read_json(t / "pass/report.json")["pass"], true);
  EXPECT_EQ(pass.out.find("  why: "), std::string::npos) << pass.out;
}

TEST(ExitCodes, AJsonCommandThatFailsSaysWhyOnStdoutAsJson) {
  TempDir t("json");
  const std::string bad = t.write("bad.log", "not a motor log\n");
  const auto r = run({kApps + "axo-fit-motor", "joint", "--joint", "elbow", "--fit", bad, "--out",
                      t / "p.json", "--json"},
                     t);
  EXPECT_EQ(r.code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // throws, failing the test, if it is not JSON
  EXPECT_EQ(j["error"]["exit_code"], 1);
  EXPECT_NE(j["error"]["message"].get<std::string>().find("bad.log"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("axo-fit-motor: "), std::string::npos) << r.err;
}

TEST(ExitCodes, InspectReportsEveryFileGivenAMissingOneAsMissingAnEmptyOneAsEmpty) {
  TempDir t("inspect");
  const std::string good = kData + "/elbow/motor1_rs_60_0.1.log";
  const std::string empty = t.write("empty.pack.json", "");
  // Each kind's emptiness as that kind's (the lab's names say which), not a motor log's.
  const std::string kincom = t.write("flexion-1_kincom.txt", ""),
                    emg = t.write("flexion-1_emg0.csv", ""),
                    imu = t.write("flexion-1_imu1.csv", "");
  const auto r = run({kApps + "axo-inspect", t / "absent.log", empty, good, kincom, emg, imu}, t);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("flexion-1_kincom.txt:1: empty file: a Kin-Com export begins"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("flexion-1_emg0.csv:1: empty file: expected a header line 'time,pod1"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("flexion-1_imu1.csv:1: empty file: expected a header line 'time,ax"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("absent.log: missing (no such file)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("empty.pack.json: empty file: a parameter pack"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("motor1_rs_60_0.1.log: 5999 rows"), std::string::npos) << r.out;
}

TEST(ExitCodes, AnOptionWithNoEffectInTheChosenModeIsNamed) {
  TempDir t("ignored");
  const auto r =
      run({kApps + "axo-fit-muscle", "--session", kData + "/wearer/session.json", "--particles",
           "30", "--evaluations", "300", "--quiet", "--accept-poor", "--out", t / "w.json"},
          t);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: --particles has no effect with --optimizer cmaes-lm (only pso or "
                       "pso-lm)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("--evaluations has no effect"), std::string::npos) << r.err;
  // A joint fit told to take the one-stage fit it is told not to run: refused before any work.
  const auto m = run({kApps + "axo-fit-motor", "joint", "--joint", "elbow", "--fit",
                      kData + "/elbow/motor1_rs_60_0.1.log", "--no-one-stage", "--method",
                      "one-stage", "--out", t / "m.json"},
                     t);
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_NE(m.err.find("--method one-stage has no effect with --no-one-stage"), std::string::npos)
      << m.err;
  EXPECT_FALSE(fs::exists(t / "m.json"));
}

TEST(ExitCodes, APooledPassWithAFailingRecordIsNotAPass) {
  axo::ident::PackValidation v;
  v.requirement = 0.75;
  v.pooled_nmse = 0.9;
  v.records.resize(2);
  v.records[0].nmse = 0.95;
  v.records[1].nmse = 0.18;
  EXPECT_TRUE(v.pass());
  EXPECT_EQ(v.records_failing(), 1u);
  EXPECT_FALSE(v.every_verdict_passes());
  v.records[1].nmse = 0.75;
  EXPECT_TRUE(v.every_verdict_passes());
}

TEST(ExitCodes, AnUnusableReportFolderIsRefusedBeforeAnyScoring) {
  TempDir t("out");
  const std::string pack = elbow_pack(t);
  std::ofstream(t / "a-file") << "not a folder\n";
  const auto r = run({kApps + "axo-validate", "--pack", pack, "--motor-log",
                      kData + "/elbow/motor1_rs_60_0.3.log", "--out", t / "a-file/report"},
                     t);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("a-file/report: cannot create the output folder: Not a directory"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("pooled NMSE"), std::string::npos) << "it scored first";
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
}
