// axo-fit-muscle as a user runs it: a short calibration writes a sealed muscle pack with the
// alignment, NMSE and convergence; an interrupted run (SIGINT) resumes from its checkpoint and ends
// with the same parameters as an uninterrupted one.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kWearer = (axo::test::source_dir() / "datasets/synthetic/wearer").string();
// Short calibrations make poor packs (formats.md#pack-quality): these tests are about the
// calibration's mechanics, so they accept them.
const std::string kTool = std::string(AXO_TEST_BINARY_DIR) + "/apps/axo-fit-muscle --accept-poor";

using axo::test::TempDir;

std::string command(const std::string& out, int starts) {
  return kTool + " --session " + kWearer + "/session.json --starts " + std::to_string(starts) +
         " --evaluations 200 --polish-iterations 5 --seed 5 --out " + out + " >/dev/null 2>&1";
}
}  // namespace

TEST(FitMuscleCli, WritesASealedPackAndResumesToTheSameResult) {
  TempDir t;
  const std::string a = (t.path() / "a.json").string(), b = (t.path() / "b.json").string();
  ASSERT_EQ(std::system(command(a, 3).c_str()), 0);
  const auto pa = axo::ident::read_pack_file(a);
  EXPECT_EQ(pa["kind"], "muscle");
  EXPECT_EQ(pa["parameters"]["emg_mode"], "causal");
  EXPECT_EQ(pa["parameters"]["muscles"].size(), 2u);
  EXPECT_EQ(pa["alignment"].size(), 4u);
  EXPECT_FALSE(pa["convergence"].empty());
  EXPECT_TRUE(pa["validation"]["nmse"].is_number());
  // A finished run removes its checkpoint: the same command again computes afresh (the same
  // pack), never resuming from a finished run.
  EXPECT_FALSE(fs::exists(a + ".checkpoint.json"));
  const std::string again = kTool + " --session " + kWearer +
                            "/session.json --starts 3 --evaluations 200 --polish-iterations 5 "
                            "--seed 5 --out " +
                            a + " 2>&1";
  const auto rerun = axo::test::run_command(again);
  const std::string& log = rerun.output;
  ASSERT_EQ(rerun.status, 0) << log;
  EXPECT_EQ(log.find("resumed:"), std::string::npos) << log;
  EXPECT_EQ(axo::ident::read_pack_file(a)["parameters"], pa["parameters"]);
}

TEST(FitMuscleCli, ThePackSaysHowMuchOfTheObjectiveTheKinComsZeroReadingsMake) {
  TempDir t;
  const std::string a = (t.path() / "a.json").string();
  ASSERT_EQ(std::system(command(a, 1).c_str()), 0);
  const auto pack = axo::ident::read_pack_file(a);
  // The zero readings counted in the fit exercises' Kin-Com exports, read by the reader.
  std::ifstream in(kWearer + "/session.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  std::size_t samples = 0, zeros = 0;
  for (const auto& e : manifest["exercises"]) {
    if (e["role"] != "fit") continue;
    const auto k = axo::ident::read_kincom_export(kWearer + "/" + e["kincom"].get<std::string>());
    for (double f : k.force_N) zeros += f == 0.0;
    samples += k.force_N.size();
  }
  ASSERT_GT(zeros, 0u);
  const nlohmann::json& z = pack["kincom_zero_readings"];
  EXPECT_EQ(z["fit_samples"], samples);
  EXPECT_EQ(z["zero_samples"], zeros);
  EXPECT_DOUBLE_EQ(z["fraction"].get<double>(),
                   static_cast<double>(zeros) / static_cast<double>(samples));
  // Its two parts make the objective.
  const double f = z["fraction"].get<double>();
  EXPECT_NEAR(
      z["fit_mse_at_zeros_Nm2"].get<double>() + (1 - f) * z["fit_mse_where_read_Nm2"].get<double>(),
      pack["objective_mse_Nm2"].get<double>(), 1e-8 * pack["objective_mse_Nm2"].get<double>());
  bool noted = false;
  for (const auto& n : pack["notes"])
    noted =
        noted || n.get<std::string>().rfind("kincom_zero_readings: the Kin-Com read 0 N", 0) == 0;
  EXPECT_TRUE(noted) << pack["notes"].dump(1);
}

TEST(FitMuscleCli, SigintStopsAfterSavingAndTheSameCommandResumes) {
  TempDir t;
  const std::string out = (t.path() / "c.json").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + command(out, 6)).c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for the first finished start (its checkpoint), then interrupt.
  for (int i = 0; i < 600 && !fs::exists(out + ".checkpoint.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the run finished before the interrupt arrived";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(out));  // no pack from an unfinished run
  ASSERT_EQ(std::system(command(out, 6).c_str()), 0);
  const std::string ref = (t.path() / "ref.json").string();
  ASSERT_EQ(std::system(command(ref, 6).c_str()), 0);
  EXPECT_EQ(axo::ident::read_pack_file(out)["parameters"],
            axo::ident::read_pack_file(ref)["parameters"]);
}

TEST(FitMuscleCli, KilledAtRandomMomentsAndResumedGivesTheUninterruptedPack) {
  // SIGKILL (no chance to save anything) at five random moments; each rerun of the same command
  // resumes from the last atomically written checkpoint; the final pack equals an uninterrupted
  // run's, checksum included (the creation time fixed by SOURCE_DATE_EPOCH).
  TempDir t;
  const std::string out = (t.path() / "k.json").string(), ref = (t.path() / "ref.json").string();
  auto cmd = [&](const std::string& o) { return "SOURCE_DATE_EPOCH=1700000000 " + command(o, 8); };
  axo::ident::RandomStream rng(99);
  int killed = 0;
  for (int k = 0; k < 5; ++k) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::execl("/bin/sh", "sh", "-c", ("exec env " + cmd(out)).c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(rng.uniform(150, 900))));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) ++killed;
    EXPECT_FALSE(fs::exists(out) && WIFSIGNALED(status)) << "a killed run left a pack";
    if (fs::exists(out)) break;  // it finished before this kill
  }
  std::printf("killed %d times\n", killed);
  EXPECT_GE(killed, 3);
  ASSERT_EQ(std::system(cmd(out).c_str()), 0);
  // The reference under the same name (the path is part of the recorded command).
  const auto resumed = axo::ident::read_pack_file(out);
  EXPECT_FALSE(fs::exists(out + ".checkpoint.json"));
  fs::remove(out);
  ASSERT_EQ(std::system(cmd(out).c_str()), 0);
  EXPECT_EQ(resumed["checksum"], axo::ident::read_pack_file(out)["checksum"]);
  EXPECT_EQ(resumed["parameters"], axo::ident::read_pack_file(out)["parameters"]);
  (void)ref;
}

TEST(FitMuscleCli, SameSeedDifferentThreadsGiveTheSamePack) {
  TempDir t;
  const std::string out =
      (t.path() / "same.json").string();  // same path: it is part of the command
  const std::string base =
      "SOURCE_DATE_EPOCH=1700000000 " + kTool + " --session " + kWearer +
      "/session.json --starts 2 --evaluations 150 --polish-iterations 5 --seed 9 --out " + out;
  ASSERT_EQ(std::system((base + " --threads 1 >/dev/null 2>&1").c_str()), 0);
  const auto first = axo::ident::read_pack_file(out)["checksum"];
  ASSERT_EQ(std::system((base + " --threads 2 >/dev/null 2>&1").c_str()), 0);
  EXPECT_EQ(axo::ident::read_pack_file(out)["checksum"], first);
}

TEST(FitMuscleCli, BadConfigurationNamesTheField) {
  TempDir t;
  const std::string cfg = (t.path() / "c.json").string();
  std::ofstream(cfg) << R"({"models": {"2-muscle": [{"name": "deltoid", "band": 0, "pod": 4}]}})";
  const std::string out = (t.path() / "x.json").string();
  const auto r = axo::test::run_command(kTool + " --session " + kWearer +
                                        "/session.json --starts 1 --evaluations 50 --config " +
                                        cfg + " --out " + out);
  const std::string& log = r.output;
  EXPECT_NE(r.status, 0);
  EXPECT_NE(log.find("field 'models.2-muscle[0].name'"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
}

TEST(FitMuscleCli, APriorFromAnEarlierPackIsRecordedAndOnlyForCmaEs) {
  TempDir t;
  const std::string first = (t.path() / "first.json").string(),
                    second = (t.path() / "second.json").string();
  ASSERT_EQ(std::system(command(first, 1).c_str()), 0);
  const std::string with_prior = kTool + " --session " + kWearer +
                                 "/session.json --evaluations 200 --polish-iterations 5 --seed 5 "
                                 "--prior " +
                                 first + " --out " + second;
  const auto r = axo::test::run_command(with_prior);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("prior: the CMA-ES starts from the mean and spread of 1 earlier pack"),
            std::string::npos)
      << r.output;
  const auto pack = axo::ident::read_pack_file(second);
  // The prior's mean is the earlier pack's values (one pack), recorded with the optimizer; the
  // prior pack is an input, hashed.
  ASSERT_TRUE(pack["optimizer"].contains("cmaes_start")) << pack["optimizer"].dump();
  const auto& mean = pack["optimizer"]["cmaes_start"]["mean"];
  const nlohmann::json biceps = axo::ident::read_pack_file(first)["parameters"]["muscles"][0];
  EXPECT_DOUBLE_EQ(mean[7].get<double>(), biceps["F_CEmax"].get<double>());
  bool listed = false;
  for (const auto& in : pack["inputs"]) listed = listed || in["path"] == first;
  EXPECT_TRUE(listed) << pack["inputs"].dump();
  // A method without a CMA-ES refuses it, saying so.
  const auto pso = axo::test::run_command(kTool + " --session " + kWearer +
                                          "/session.json --optimizer pso --starts 1 --prior " +
                                          first + " --out " + (t.path() / "p.json").string());
  EXPECT_EQ(pso.exit_code(), 1) << pso.output;
  EXPECT_NE(pso.output.find("--prior: only cmaes-lm"), std::string::npos) << pso.output;
}
