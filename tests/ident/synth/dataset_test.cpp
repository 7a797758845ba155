// The bundled dataset: regenerating it with the same seed gives the committed files byte for byte;
// its logs load back through the readers, and their timing and quantisation match the real logs'
// README (../shared/data/exo-arm-logs/README.md, "Units and timing").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "axo/ident/io/input_log.hpp"
#include "axo/ident/io/log_summary.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace axo::ident;

namespace {
using axo::test::slurp;
const fs::path kDataset = axo::test::source_dir() / "datasets/synthetic";
}  // namespace

TEST(BundledDataset, RegeneratesByteForByte) {
  const fs::path tmp = fs::temp_directory_path() / ("axo-dataset-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  DatasetWriteOptions opt;
  opt.truth_source = axo::ident::kReferenceValuesSource;
  const auto files = write_bundled_dataset(tmp.string(), reference_truth(), opt);
  ASSERT_GT(files.size(), 50u);
  for (const auto& rel : files) {
    ASSERT_TRUE(fs::exists(kDataset / rel)) << rel << " is not in datasets/synthetic";
    if (rel.size() > 10 && rel.substr(rel.size() - 10) == ".pack.json") {
      // Provenance (time, command) differs between runs; the parameters must not.
      auto a = read_pack_file((kDataset / rel).string());
      auto b = read_pack_file((tmp / rel).string());
      for (auto* p : {&a, &b}) {
        p->erase("created");
        p->erase("checksum");
        (*p)["tool"].erase("command");
      }
      EXPECT_EQ(a, b);
      continue;
    }
    EXPECT_TRUE(slurp(kDataset / rel) == slurp(tmp / rel)) << rel << " differs from a regeneration";
  }
  fs::remove_all(tmp);
}

TEST(BundledDataset, LogsLoadAndLookLikeTheRealOnes) {
  int tests = 0;
  for (const char* folder : {"elbow", "shoulder", "both"}) {
    for (const auto& e : fs::directory_iterator(kDataset / folder)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("motor1_", 0) != 0) continue;
      ++tests;
      const std::string test = name.substr(7);
      const MotorLog m1 = read_motor_log(e.path().string(), AngleUnitChoice::detect);
      const MotorLog m2 = read_motor_log((kDataset / folder / ("motor2_" + test)).string(),
                                         AngleUnitChoice::degrees);
      const InputLog in = read_input_log((kDataset / folder / ("input_" + test)).string());
      // Rows: input N, motor1 N, motor2 N - 1 (README "Units and timing").
      EXPECT_EQ(in.size(), m1.size()) << name;
      EXPECT_EQ(m2.size() + 1, m1.size()) << name;
      EXPECT_EQ(m1.angle_unit, AngleUnit::degrees) << name;
      EXPECT_EQ(looks_unconnected(m2), std::string(folder) != "both") << name;
      EXPECT_FALSE(looks_unconnected(m1)) << name;
      const MotorLogStats s = motor_log_stats(m1);
      EXPECT_NEAR(s.median_interval_s, 0.010, 1e-12) << name;
      EXPECT_GE(s.min_interval_s, 0.007 - 1e-12) << name;
      EXPECT_LE(s.max_interval_s, 0.021 + 1e-12) << name;
      EXPECT_NEAR(s.angle_joint_rad.quantum * 180 / std::numbers::pi, 0.296, 0.0005) << name;
      EXPECT_NEAR(s.velocity_motor_rad_s.quantum, 0.614, 0.001) << name;
      EXPECT_NEAR(s.current_A.quantum, 0.005865, 2e-6) << name;
      // Row 0 is idle, then a gap of 12-298 ms.
      const double gap = m1.time_s[1] - m1.time_s[0];
      EXPECT_GE(gap, 0.012 - 1e-12);
      EXPECT_LE(gap, 0.298 + 1e-12);
      // Zero speed reads ADC 509, -1.54 rad/s: the idle row shows it (within one step of noise).
      EXPECT_NEAR(m1.velocity_motor_rad_s[0], -1.535, 0.615) << name;
    }
  }
  EXPECT_EQ(tests, 18);
}
