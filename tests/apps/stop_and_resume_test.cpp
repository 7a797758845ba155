// Stopping and resuming as a user meets it, through the command line: Ctrl-C at any
// moment of a default calibration ends it within a second with exit code 130 and no pack, and the
// rerun continues the start where it stood and ends with the uninterrupted run's pack, checksum
// included; a second Ctrl-C quits at once;
// SIGTERM stops like the first Ctrl-C; axo-bench stops too. A checkpoint is bound to the data and
// the settings: an edited Kin-Com value, an edited EMG file or a changed option refuses the resume,
// naming the change; a corrupt checkpoint is refused before the alignment runs; a muscle pack's
// provenance hashes every file of its session.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using axo::test::Child;
using axo::test::TempDir;

namespace {

const std::string kWearer = (axo::test::source_dir() / "datasets/synthetic/wearer").string();
const std::string kFitMuscle = std::string(AXO_TEST_BINARY_DIR) + "/apps/axo-fit-muscle";
const std::string kBench = std::string(AXO_TEST_BINARY_DIR) + "/bench/axo-bench";

/// A copy of the bundled wearer the test may edit.
std::string copy_wearer(const TempDir& t) {
  const fs::path dir = t.path() / "wearer";
  fs::copy(kWearer, dir, fs::copy_options::recursive);
  return (dir / "session.json").string();
}

/// The default 4-muscle calibration (about 20 s on 2 cores): long enough to interrupt at 6 s.
std::vector<std::string> default_run(const std::string& session, const std::string& out) {
  // Its pack is poor (formats.md#pack-quality); these tests are about stopping and resuming.
  return {kFitMuscle, "--session", session, "--model", "4-muscle", "--accept-poor", "--out", out};
}

/// A short multistart whose first start ends (and is checkpointed) within a second.
std::vector<std::string> short_run(const std::string& session, const std::string& out) {
  return {kFitMuscle, "--session",
          session,    "--starts",
          "40",       "--evaluations",
          "200",      "--polish-iterations",
          "3",        "--seed",
          "5",        "--accept-poor",
          "--out",    out};
}

void wait_for_file(const std::string& path, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds / 0.02) && !fs::exists(path); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

/// Runs `argv` to the end; returns {exit code, stdout + stderr}.
std::pair<int, std::string> run(const std::vector<std::string>& argv, const TempDir& t,
                                const std::string& tag) {
  Child c(argv, t.path().string(), tag);
  const int code = c.wait();
  return {code, c.out() + c.err()};
}

/// Interrupts a short run once its first start is checkpointed: leaves a checkpoint of 1+ starts.
void leave_checkpoint(const std::vector<std::string>& argv, const std::string& checkpoint,
                      const TempDir& t) {
  Child c(argv, t.path().string(), "first");
  wait_for_file(checkpoint, 30);
  c.signal(SIGINT);
  ASSERT_EQ(c.wait(), 130) << c.err();
  ASSERT_TRUE(fs::exists(checkpoint));
}

}  // namespace

TEST(StopAndResume, CtrlCAtOneThreeAndSixSecondsStopsWithinASecondAndTheRerunGivesTheSamePack) {
  ::setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  TempDir t("stop");
  const std::string session = copy_wearer(t), out = t / "pack.json";
  // The uninterrupted reference, under the same output name (the command is in the pack).
  const auto [code, log] = run(default_run(session, out), t, "ref");
  ASSERT_EQ(code, 0) << log;
  const std::string reference = axo::ident::read_pack_file(out)["checksum"];
  fs::remove(out);
  for (const double at_s : {1.0, 3.0, 6.0}) {
    Child c(default_run(session, out), t.path().string(), "int");
    std::this_thread::sleep_for(std::chrono::duration<double>(at_s));
    ASSERT_TRUE(c.running()) << "the run ended before " << at_s << " s";
    c.signal(SIGINT);
    EXPECT_EQ(c.wait_for(1.0), 130) << "at " << at_s << " s: " << c.err();
    EXPECT_NE(c.err().find("stopping"), std::string::npos) << c.err();
    EXPECT_FALSE(fs::exists(out)) << "an interrupted run wrote a pack";
  }
  const auto [again, again_log] = run(default_run(session, out), t, "rerun");
  ASSERT_EQ(again, 0) << again_log;
  // It continued where the last interrupt left the start (mid-CMA-ES or at the polish).
  EXPECT_NE(again_log.find("resumed: start 1 at "), std::string::npos) << again_log;
  EXPECT_EQ(axo::ident::read_pack_file(out)["checksum"], reference);
  ::unsetenv("SOURCE_DATE_EPOCH");
}

TEST(StopAndResume, ASecondCtrlCQuitsAtOnceAndSigtermStopsLikeTheFirst) {
  TempDir t("again");
  const std::string session = copy_wearer(t), out = t / "pack.json";
  {
    Child c(default_run(session, out), t.path().string(), "twice");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    c.signal(SIGINT);
    c.signal(SIGINT);
    EXPECT_EQ(c.wait_for(1.0), 130);
    EXPECT_NE(c.err().find("again"), std::string::npos) << c.err();
  }
  {
    Child c(default_run(session, out), t.path().string(), "term");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    c.signal(SIGTERM);
    EXPECT_EQ(c.wait_for(1.0), 130);
    EXPECT_NE(c.err().find("interrupted"), std::string::npos) << c.err();
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(StopAndResume, AxoBenchStopsWithinASecond) {
  TempDir t("bench");
  for (const double at_s : {1.0, 3.0, 6.0}) {
    Child c({kBench, "calibration", "--work", t / "work", "--json", t / "bench.json"},
            t.path().string(), "bench");
    std::this_thread::sleep_for(std::chrono::duration<double>(at_s));
    ASSERT_TRUE(c.running());
    c.signal(SIGINT);
    EXPECT_EQ(c.wait_for(1.0), 130) << "at " << at_s << " s: " << c.err();
    EXPECT_FALSE(fs::exists(t / "bench.json"));
  }
}

TEST(StopAndResume, ADatasetStopsOnCtrlCAndWritesPlainLinesToAFile) {
  TempDir t("dataset");
  Child c({std::string(AXO_TEST_BINARY_DIR) + "/apps/axo-simulate", "dataset", "--out",
           t / "synthetic"},
          t.path().string(), "dataset");
  // Its stderr is a file here: one plain line per file written, no terminal control codes.
  ASSERT_EQ(axo::test::wait_first_line(t / "dataset.err", 30.0).rfind("wrote ", 0), 0u) << c.err();
  c.signal(SIGINT);
  EXPECT_EQ(c.wait_for(5.0), 130) << c.err();
  EXPECT_NE(c.err().find("axo-simulate: interrupted"), std::string::npos) << c.err();
  EXPECT_EQ(c.err().find('\033'), std::string::npos) << "terminal codes in a file";
  EXPECT_EQ(c.out().find("files into"), std::string::npos) << "it ran to the end";
}

TEST(StopAndResume, AMotorFitStopsWithinASecondAndWritesNoPack) {
  TempDir t("motor");
  const std::string d = (axo::test::source_dir() / "datasets/synthetic/shoulder").string();
  std::vector<std::string> argv{std::string(AXO_TEST_BINARY_DIR) + "/apps/axo-fit-motor", "joint",
                                "--joint", "shoulder", "--fit"};
  for (const char* f : {"rs_60_0.1", "rs_60_0.3", "rs_60_0.5", "sw_60_0.3", "sw_60_0.5"})
    argv.push_back(d + "/motor1_" + f + ".log");
  argv.insert(argv.end(), {"--validate", d + "/motor1_rs_60_0.2.log", "--out", t / "p.json"});
  Child c(argv, t.path().string(), "fit");
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // the fit takes about 2 s
  ASSERT_TRUE(c.running());
  c.signal(SIGINT);
  EXPECT_EQ(c.wait_for(1.0), 130) << c.err();
  EXPECT_NE(c.err().find("interrupted; no pack written"), std::string::npos) << c.err();
  EXPECT_FALSE(fs::exists(t / "p.json"));
}

TEST(StopAndResume, AnEditedKinComValueAnEditedEmgFileOrAChangedOptionRefuseTheResume) {
  TempDir t("stale");
  const std::string session = copy_wearer(t), out = t / "pack.json";
  const std::string checkpoint = out + ".checkpoint.json";
  leave_checkpoint(short_run(session, out), checkpoint, t);
  const fs::path dir = fs::path(session).parent_path();

  // One Kin-Com force value edited (the user's own report): refused, naming the file.
  const fs::path kincom = dir / "flexion-1_kincom.txt";
  const std::string original = axo::test::slurp(kincom);
  std::string edited = original;
  const auto last_digit = edited.find_last_of("0123456789");
  edited[last_digit] = edited[last_digit] == '1' ? '2' : '1';
  std::ofstream(kincom, std::ios::binary) << edited;
  {
    const auto [code, log] = run(short_run(session, out), t, "kincom");
    EXPECT_EQ(code, 1) << log;
    EXPECT_NE(log.find("flexion-1_kincom.txt changed since the checkpoint"), std::string::npos)
        << log;
    EXPECT_NE(log.find("--restart"), std::string::npos) << log;
    EXPECT_EQ(log.find("resumed:"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out));
  }
  std::ofstream(kincom, std::ios::binary) << original;

  // An EMG file edited: refused, naming it.
  const fs::path emg = dir / "extension-1_emg1.csv";
  const std::string emg_original = axo::test::slurp(emg);
  std::ofstream(emg, std::ios::binary) << emg_original << "\n";  // one blank line more
  {
    const auto [code, log] = run(short_run(session, out), t, "emg");
    EXPECT_EQ(code, 1) << log;
    EXPECT_NE(log.find("extension-1_emg1.csv changed since the checkpoint"), std::string::npos)
        << log;
  }
  std::ofstream(emg, std::ios::binary) << emg_original;

  // A changed option: refused, naming the option and both values.
  {
    auto argv = short_run(session, out);
    argv[10] = "6";  // --seed 6
    const auto [code, log] = run(argv, t, "seed");
    EXPECT_EQ(code, 1) << log;
    EXPECT_NE(log.find("optimizer setting 'seed': 5 in the checkpoint, 6 now"), std::string::npos)
        << log;
  }
  {
    auto argv = short_run(session, out);
    argv[4] = "2";  // --starts is part of the identity too
    const auto [code, log] = run(argv, t, "starts");
    EXPECT_EQ(code, 1) << log;
    EXPECT_NE(log.find("optimizer setting 'starts'"), std::string::npos) << log;
  }
  // Everything as it was: the same command resumes.
  Child resumed(short_run(session, out), t.path().string(), "resume");
  wait_for_file(t / "resume.out", 5);
  for (int i = 0;
       i < 500 && axo::test::slurp(t / "resume.out").find("resumed") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_NE(axo::test::slurp(t / "resume.out").find("resumed:"), std::string::npos);
  resumed.signal(SIGINT);
  EXPECT_EQ(resumed.wait(), 130);
  // --restart discards it: a fresh run, not resumed.
  auto restart = short_run(session, out);
  restart[4] = "1";
  restart.push_back("--restart");
  const auto [code, log] = run(restart, t, "restart");
  EXPECT_EQ(code, 0) << log;
  EXPECT_NE(log.find("restart: removed the checkpoint"), std::string::npos) << log;
  EXPECT_EQ(log.find("resumed:"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(checkpoint)) << "a finished run keeps no checkpoint";
}

TEST(StopAndResume, ACopiedSessionResumesAndAnEditedCheckpointIsRefused) {
  TempDir t("content");
  const std::string session = copy_wearer(t), out = t / "pack.json";
  const std::string checkpoint = out + ".checkpoint.json";
  leave_checkpoint(short_run(session, out), checkpoint, t);
  // The same data in another folder, reached by another path: the same calibration, resumed.
  const fs::path copy = t.path() / "elsewhere" / "copy";
  fs::create_directories(copy.parent_path());
  fs::copy(fs::path(session).parent_path(), copy, fs::copy_options::recursive);
  {
    Child c(short_run((copy / "session.json").string(), out), t.path().string(), "copied");
    wait_for_file(t / "copied.out", 5);
    for (int i = 0;
         i < 500 && axo::test::slurp(t / "copied.out").find("resumed") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_NE(axo::test::slurp(t / "copied.out").find("resumed:"), std::string::npos)
        << axo::test::slurp(t / "copied.out") << c.err();
    c.signal(SIGINT);
    EXPECT_EQ(c.wait(), 130) << c.err();
  }
  // A start's point moved out of its bounds and its objective lowered, the identity intact.
  nlohmann::json c = nlohmann::json::parse(axo::test::slurp(checkpoint));
  ASSERT_FALSE(c["starts"].empty());
  const nlohmann::json original = c;
  c["starts"][0]["x"][4] = 1e9;
  c["starts"][0]["objective"] = 0.001;
  std::ofstream(checkpoint) << c.dump();
  {
    const auto [code, log] = run(short_run(session, out), t, "edited");
    EXPECT_EQ(code, 1) << log;
    EXPECT_NE(log.find("start 1: biceps.L_max_mm = 1e+09 is outside its bounds [200, 900]"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("--restart"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out));
  }
  // Only the objective edited: recomputed from the point, it disagrees.
  c = original;
  c["starts"][0]["objective"] = 0.001;
  std::ofstream(checkpoint) << c.dump();
  const auto [code, log] = run(short_run(session, out), t, "objective");
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("records the objective 0.001 N^2 m^2, its point gives"), std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(out));
}

TEST(StopAndResume, ACorruptCheckpointIsRefusedBeforeTheAlignment) {
  TempDir t("corrupt");
  const std::string out = t / "pack.json";
  std::ofstream(out + ".checkpoint.json") << "{\"format\": \"axo-calibration-checkpoint\", ";
  Child c({kFitMuscle, "--session", kWearer + "/session.json", "--out", out}, t.path().string(),
          "c");
  EXPECT_EQ(c.wait(), 1);
  EXPECT_NE(c.err().find(out + ".checkpoint.json: not a readable calibration checkpoint"),
            std::string::npos)
      << c.err();
  EXPECT_EQ(c.out().find("Kin-Com start"), std::string::npos) << "the alignment ran first";
}

TEST(StopAndResume, AMusclePackHashesEveryFileOfItsSession) {
  TempDir t("inputs");
  const std::string out = t / "pack.json";
  auto argv = short_run(kWearer + "/session.json", out);
  argv[4] = "1";
  const auto [code, log] = run(argv, t, "run");
  ASSERT_EQ(code, 0) << log;
  const auto pack = axo::ident::read_pack_file(out);
  std::map<std::string, std::string> hashed;
  for (const auto& r : pack["inputs"]) hashed[r["path"]] = r["sha256"];
  const auto files =
      axo::ident::session_files(axo::ident::read_session_manifest(kWearer + "/session.json"));
  EXPECT_EQ(files.size(), 1u + 4u * 5u);  // the manifest; per exercise Kin-Com, 2 EMG, 2 IMU
  EXPECT_EQ(hashed.size(), files.size());
  for (const auto& f : files) {
    ASSERT_TRUE(hashed.count(f)) << f << " is not in the pack's inputs";
    EXPECT_EQ(hashed[f], axo::ident::file_sha256(f)) << f;
  }
}
