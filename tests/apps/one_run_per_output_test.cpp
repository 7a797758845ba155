// One run per output (io/output_lock.hpp): a second run writing the same pack, checkpoint or report
// is refused at once, naming the first; the first runs on untouched; a lock file left by a run
// that died does not block the next.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using axo::test::Child;
using axo::test::TempDir;

namespace {

const std::string kApps = std::string(AXO_TEST_BINARY_DIR) + "/apps/";
const std::string kData = (axo::test::source_dir() / "datasets/synthetic").string();

std::vector<std::string> shoulder_fit(const std::string& out) {
  std::vector<std::string> argv{kApps + "axo-fit-motor", "joint", "--joint", "shoulder", "--fit"};
  for (const char* f : {"rs_60_0.1", "rs_60_0.3", "rs_60_0.5", "sw_60_0.3", "sw_60_0.5"})
    argv.push_back(kData + "/shoulder/motor1_" + f + ".log");
  argv.insert(argv.end(), {"--validate", kData + "/shoulder/motor1_rs_60_0.2.log", "--out", out});
  return argv;
}

}  // namespace

TEST(OneRunPerOutput, ASecondMotorFitOnTheSameOutIsRefusedNamingTheFirst) {
  TempDir t("lock");
  const std::string out = t / "p.json";
  Child first(shoulder_fit(out), t.path().string(), "first");
  // The first holds the lock once its file names it (about 2 s of fitting follow).
  const std::string holder = axo::test::wait_first_line(out + ".lock", 10.0);
  ASSERT_EQ(holder.rfind("pid " + std::to_string(first.pid()) + ": ", 0), 0u) << holder;
  const auto second = axo::test::run_to_end(shoulder_fit(out), t.path().string());
  EXPECT_EQ(second.code, 1) << second.err;
  EXPECT_NE(second.err.find("--out: another run is writing it (pid " + std::to_string(first.pid()) +
                            ": "),
            std::string::npos)
      << second.err;
  EXPECT_EQ(first.wait(), 0) << first.err();
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".lock")) << "the lock file outlived its run";
}

TEST(OneRunPerOutput, ACalibrationHoldsItsCheckpointToo) {
  TempDir t("lock-ck");
  const std::string session = kData + "/wearer/session.json";
  const std::string ck = t / "shared.checkpoint.json";
  Child first({kApps + "axo-fit-muscle", "--session", session, "--out", t / "a.json",
               "--checkpoint", ck, "--quiet", "--accept-poor"},
              t.path().string(), "first");
  ASSERT_FALSE(axo::test::wait_first_line(ck + ".lock", 10.0).empty()) << first.err();
  const auto second = axo::test::run_to_end({kApps + "axo-fit-muscle", "--session", session,
                                             "--out", t / "b.json", "--checkpoint", ck, "--quiet"},
                                            t.path().string());
  EXPECT_EQ(second.code, 1) << second.err;
  EXPECT_NE(second.err.find("--checkpoint: another run is writing it"), std::string::npos)
      << second.err;
  EXPECT_FALSE(fs::exists(t / "b.json"));
  EXPECT_EQ(first.wait(), 0) << first.err();
  EXPECT_TRUE(fs::exists(t / "a.json"));
}

TEST(OneRunPerOutput, ALockFileNobodyHoldsDoesNotBlock) {
  TempDir t("lock-stale");
  const std::string out = t / "p.json";
  std::ofstream(out + ".lock") << "pid 1: a run that died\n";
  const auto r = axo::test::run_to_end(shoulder_fit(out), t.path().string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".lock"));
}
