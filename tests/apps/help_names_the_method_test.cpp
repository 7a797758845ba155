// Help texts that name a method say what the command does: each option or subcommand whose
// description names a default method is run with its defaults on the bundled data, and the pack
// records that method (the help is read from the command itself, not copied here).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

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

/// The default CLI11 prints for an option with a fixed set of values: `--name TEXT:{a,b}=DEFAULT`.
std::string default_of(const std::string& help, const std::string& option) {
  std::smatch m;
  const std::regex re(option + R"( TEXT:\{[^}]*\}=([\w-]+))");
  return std::regex_search(help, m, re) ? m[1].str() : "";
}

std::string elbow_fit(const TempDir& t, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {kApps + "axo-fit-motor",
                                   "joint",
                                   "--joint",
                                   "elbow",
                                   "--fit",
                                   kData + "/elbow/motor1_rs_60_0.1.log",
                                   kData + "/elbow/motor1_sw_60_0.2.log",
                                   "--validate",
                                   kData + "/elbow/motor1_rs_60_0.15.log",
                                   "--accept-poor",  // a forced two-stage fit is poor here
                                   "--out",
                                   t / ("elbow" + std::to_string(extra.size()) + ".json")};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = run(argv, t);
  EXPECT_EQ(r.code, 0) << r.err;
  return argv[11];
}

}  // namespace

TEST(HelpNamesTheMethod, JointFitsDefaultIsAutoAndThePackSaysWhatItChose) {
  TempDir t("help-joint");
  const auto help = run({kApps + "axo-fit-motor", "joint", "--help"}, t);
  ASSERT_EQ(default_of(help.out, "--method"), "auto") << help.out;
  const auto chosen = axo::test::read_json(elbow_fit(t, {}));
  // auto chooses by validation: a method, and the validation figures as its reason.
  EXPECT_TRUE(chosen["method"] == "one-stage" || chosen["method"] == "two-stage");
  EXPECT_NE(chosen["method_reason"].get<std::string>().find("validat"), std::string::npos)
      << chosen["method_reason"];
  const auto asked = axo::test::read_json(elbow_fit(t, {"--method", "two-stage"}));
  EXPECT_EQ(asked["method"], "two-stage");
  EXPECT_EQ(asked["method_reason"], "as asked (--method)");
}

TEST(HelpNamesTheMethod, ArmRefitsDefaultIsTheOneThePackRecords) {
  TempDir t("help-arm");
  const auto help = run({kApps + "axo-fit-motor", "arm", "--help"}, t);
  std::smatch m;
  const std::regex said(R"(arm\.refit chooses what is refitted: (\w+) \(the default\))");
  ASSERT_TRUE(std::regex_search(help.out, m, said)) << help.out;
  const std::string named = m[1].str();
  const std::string elbow = elbow_fit(t, {});
  const std::string shoulder = t / "shoulder.json";
  ASSERT_EQ(run({kApps + "axo-fit-motor", "joint", "--joint", "shoulder", "--fit",
                 kData + "/shoulder/motor1_rs_60_0.1.log", kData + "/shoulder/motor1_sw_60_0.3.log",
                 "--out", shoulder},
                t)
                .code,
            0);
  const std::string arm = t / "arm.json";
  const auto r =
      run({kApps + "axo-fit-motor", "arm", "--shoulder", shoulder, "--elbow", elbow, "--fit",
           kData + "/both/motor2_both_square.log:" + kData + "/both/motor1_both_square.log",
           "--out", arm},
          t);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(axo::test::read_json(arm)["procedure"]["refit"], named);
}

TEST(HelpNamesTheMethod, CalibrationsDefaultOptimizerIsTheOneThePackRecords) {
  TempDir t("help-muscle");
  const auto help = run({kApps + "axo-fit-muscle", "--help"}, t);
  const std::string named = default_of(help.out, "--optimizer");
  ASSERT_FALSE(named.empty()) << help.out;
  const std::string out = t / "wearer.json";
  const auto r =
      run({kApps + "axo-fit-muscle", "--session", kData + "/wearer/session.json", "--model",
           "2-muscle", "--evaluations", "600", "--quiet", "--accept-poor", "--out", out},
          t);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(axo::test::read_json(out)["optimizer"]["name"], named);
}
