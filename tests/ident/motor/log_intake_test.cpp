// Folders of logs in, the unusable ones skipped: folder expansion by the lab's naming, and the
// thesis's whole elbow folder through axo-fit-motor, whose skip table must name exactly the logs
// its data README calls unusable for a fit (too little excitation, or a short run into the end
// stops) and which still writes a pack from the rest.
#include "axo/ident/motor/log_intake.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "support/golden.hpp"
#include "support/process.hpp"

using namespace axo;
using namespace axo::ident;

namespace {
const std::string kLogs = "data/exo-arm-logs/";
std::string real(const std::string& rel) { return (test::shared_dir() / kLogs / rel).string(); }
}  // namespace

TEST(LogIntake, AFolderStandsForItsMotor1LogsAndItsPairs) {
  test::TempDir dir;
  for (const char* f :
       {"motor1_b.log", "motor1_a.log", "motor2_a.log", "input_a.log", "motor1_c.txt", "notes.txt"})
    dir.write(f, "x\n");
  std::filesystem::create_directories(dir.path() / "motor1_sub.log");  // a folder, not a log
  const std::string d = dir.path().string();
  EXPECT_EQ(
      joint_log_arguments({d, "other.log@1:2"}),
      (std::vector<std::string>{dir / "motor1_a.log", dir / "motor1_b.log", "other.log@1:2"}));
  // Only X with both motor2_X and motor1_X: motor2 the shoulder, first.
  EXPECT_EQ(arm_pair_arguments({d}),
            (std::vector<std::string>{dir / "motor2_a.log" + ":" + dir / "motor1_a.log"}));
  test::TempDir empty;
  EXPECT_THROW(joint_log_arguments({empty.path().string()}), InputError);
  EXPECT_THROW(arm_pair_arguments({empty.path().string()}), InputError);
  EXPECT_THROW(joint_log_arguments({d + "@0:10"}), InputError);
}

TEST(LogIntake, TheThesisElbowFolderGivesAPackAndOneSkipTable) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  test::TempDir dir;
  const std::string out = dir / "all.pack.json";
  const auto r = test::run_command(test::app("axo-fit-motor") + " joint --joint elbow --fit " +
                                   real("elbow") + " --out " + out);
  ASSERT_EQ(r.exit_code(), 0) << r.output;
  // README: e_sq_0.4 is a 2.4 s run into both end stops; rs_60_0.0, rs_60_0.05, sw_60_0.1 and
  // e_sin_no_0.5 barely move (at or below the Coulomb level).
  const std::set<std::string> expected = {"motor1_e_sq_0.4.log", "motor1_rs_60_0.0.log",
                                          "motor1_rs_60_0.05.log", "motor1_sw_60_0.1.log",
                                          "motor1_e_sin_no_0.5.log"};
  const auto table = r.output.find("skipped logs (5):");
  ASSERT_NE(table, std::string::npos) << r.output;
  EXPECT_LT(r.output.rfind("wrote "), r.output.size());
  EXPECT_GT(r.output.rfind("wrote "), table);  // the table at the end, before the last line
  const nlohmann::json pack = test::read_json(out);
  std::set<std::string> skipped, used;
  for (const auto& l : pack["logs"])
    (l.value("skipped", false) ? skipped : used)
        .insert(std::filesystem::path(l.value("log", l.value("path", ""))).filename().string());
  EXPECT_EQ(skipped, expected);
  EXPECT_EQ(used.size(), 9u);  // the other motor1 logs of the folder, every one fitted
  for (const auto& s : pack["logs"]) {
    if (s.value("skipped", false)) {
      EXPECT_FALSE(s["why"].get<std::string>().empty()) << s;
    }
  }
}

TEST(LogIntake, ADamagedLogInAFolderIsSkippedNamingItsLine) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  test::TempDir dir;
  std::filesystem::copy_file(real("elbow/motor1_rs_60_0.2.log"), dir / "motor1_good.log");
  std::string text = test::slurp(real("elbow/motor1_rs_60_0.2.log"));
  const auto line5 = [&] {
    std::size_t at = 0;
    for (int k = 0; k < 4; ++k) at = text.find('\n', at) + 1;
    return at;
  }();
  text.replace(line5, text.find('\n', line5) - line5, "1234,abc,0,0");
  dir.write("motor1_bad.log", text);
  const std::string out = dir / "p.json";
  const auto r = test::run_command(test::app("axo-fit-motor") + " joint --joint elbow --fit " +
                                   dir.path().string() + " --out " + out);
  ASSERT_EQ(r.exit_code(), 0) << r.output;
  const auto table = r.output.find("skipped logs (1):");
  ASSERT_NE(table, std::string::npos) << r.output;
  EXPECT_NE(r.output.find(dir / "motor1_bad.log:5:", table), std::string::npos) << r.output;
  // Nothing usable at all: refused, no pack.
  const auto none = test::run_command(test::app("axo-fit-motor") + " joint --joint elbow --fit " +
                                      (dir / "motor1_bad.log") + " --out " + (dir / "q.json"));
  EXPECT_EQ(none.exit_code(), 1) << none.output;
  EXPECT_NE(none.output.find("no fit log is usable"), std::string::npos) << none.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "q.json"));
}
