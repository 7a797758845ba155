// No command writes over what it was given: every output that is an input (however the path is
// spelt: another spelling, a symbolic link), an existing folder or an empty path is refused
// before any work, exit 1, naming the option, and the input is byte for byte what it was; --restart
// removes only a checkpoint of the tool, and no message advises it for a file that is none.
// Every case runs on copies in a temporary folder, never on the repository's data.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using axo::test::slurp;
using axo::test::TempDir;

namespace {

const std::string kApps = std::string(AXO_TEST_BINARY_DIR) + "/apps/";
const fs::path kData = axo::test::source_dir() / "datasets/synthetic";

axo::test::ChildOutcome run(const std::vector<std::string>& argv, const TempDir& t) {
  return axo::test::run_to_end(argv, t.path().string());
}

/// A copy of the bundled wearer's session under `t`/w.
std::string copied_session(const TempDir& t) {
  fs::copy(kData / "wearer", t.path() / "w", fs::copy_options::recursive);
  return t / "w/session.json";
}

/// Runs `argv`, expects the refusal (exit 1, `option` named on stderr) and `kept` unchanged.
void expect_refused(const std::vector<std::string>& argv, const std::string& option,
                    const std::string& kept, const TempDir& t) {
  const std::string before = slurp(kept);
  const auto o = run(argv, t);
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find(option), std::string::npos) << o.err;
  EXPECT_EQ(slurp(kept), before) << kept << " was changed";
}

}  // namespace

TEST(InputsAreKept, FitMuscleNeverWritesItsPackOrCheckpointOverAnInput) {
  TempDir t("keep");
  const std::string session = copied_session(t);
  const std::string fm = kApps + "axo-fit-muscle";
  // The manifest itself, another spelling of it, and a link to one of the files it names.
  expect_refused({fm, "--session", session, "--out", session}, "--out", session, t);
  expect_refused({fm, "--session", session, "--out", t / "w/./session.json"}, "--out", session, t);
  const std::string kincom = t / "w/flexion-1_kincom.txt";
  fs::create_symlink(kincom, t.path() / "link.json");
  expect_refused({fm, "--session", session, "--out", t / "link.json"}, "--out", kincom, t);
  // The checkpoint: an input is neither written nor, with --restart, removed.
  expect_refused(
      {fm, "--session", session, "--out", t / "p.json", "--checkpoint", kincom, "--restart"},
      "--checkpoint", kincom, t);
  EXPECT_TRUE(fs::exists(kincom));
  // No pack and no checkpoint were left behind by any of these.
  EXPECT_FALSE(fs::exists(t.path() / "p.json"));
  EXPECT_FALSE(fs::exists(t.path() / "p.json.checkpoint.json"));
}

TEST(InputsAreKept, RestartRemovesOnlyACheckpointAndNoMessageAdvisesItForAnotherFile) {
  TempDir t("keep");
  const std::string session = copied_session(t);
  const std::string fm = kApps + "axo-fit-muscle";
  const std::string notes = t.write("notes.txt", "the wearer's notes, not a checkpoint\n");
  const auto plain =
      run({fm, "--session", session, "--out", t / "p.json", "--checkpoint", notes}, t);
  EXPECT_EQ(plain.code, 1) << plain.err;
  EXPECT_EQ(plain.err.find("--restart"), std::string::npos)
      << "advises --restart for a file that is no checkpoint: " << plain.err;
  EXPECT_NE(plain.err.find("choose another --checkpoint"), std::string::npos) << plain.err;
  expect_refused(
      {fm, "--session", session, "--out", t / "p.json", "--checkpoint", notes, "--restart"},
      "--restart", notes, t);
  EXPECT_TRUE(fs::exists(notes));
}

TEST(InputsAreKept, OutputsThatAreFoldersOrEmptyAreRefusedBeforeAnyWork) {
  TempDir t("keep");
  const std::string session = copied_session(t);
  const std::string fm = kApps + "axo-fit-muscle";
  fs::create_directories(t.path() / "adir");
  expect_refused({fm, "--session", session, "--out", t / "adir"}, "--out", session, t);
  expect_refused({fm, "--session", session, "--out", ""}, "--out", session, t);
  EXPECT_FALSE(fs::exists(t.path() / "adir.checkpoint.json"));
  EXPECT_TRUE(fs::is_empty(t.path() / "adir"));
}

TEST(InputsAreKept, FitMotorNeverWritesItsPackOverALogOrAPack) {
  TempDir t("keep");
  const std::string fmo = kApps + "axo-fit-motor";
  for (const char* name : {"motor1_rs_60_0.1.log", "motor1_rs_60_0.2.log"})
    fs::copy_file(kData / "elbow" / name, t.path() / name);
  const std::string victim = t / "motor1_rs_60_0.1.log";
  expect_refused({fmo, "joint", "--joint", "elbow", "--fit", victim, t / "motor1_rs_60_0.2.log",
                  "--out", victim},
                 "--out", victim, t);
  // The same log named with a window, written to through another spelling.
  expect_refused({fmo, "joint", "--joint", "elbow", "--fit", victim + "@1:20",
                  t / "motor1_rs_60_0.2.log", "--out", t / "./motor1_rs_60_0.1.log"},
                 "--out", victim, t);
  // The arm refit over one of its joint packs.
  fs::copy_file(kData / "truth.pack.json", t.path() / "elbow.pack.json");
  const std::string pack = t / "elbow.pack.json";
  expect_refused({fmo, "arm", "--shoulder", pack, "--elbow", pack, "--fit",
                  (kData / "both/motor2_both_square.log").string() + ":" +
                      (kData / "both/motor1_both_square.log").string(),
                  "--out", pack},
                 "--out", pack, t);
}

TEST(InputsAreKept, ValidateNeverWritesItsReportOverAPackItScores) {
  TempDir t("keep");
  fs::create_directories(t.path() / "r");
  fs::copy_file(kData / "wearer/truth.pack.json", t.path() / "r/report.json");
  const std::string pack = t / "r/report.json";
  const std::string session = copied_session(t);
  expect_refused({kApps + "axo-validate", "--pack", pack, "--session", session, "--out", t / "r"},
                 "--out", pack, t);
}
