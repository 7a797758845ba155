// The command-line tools as a user runs them: bad input gets a non-zero exit, a message naming the
// file and line (or field), and no output file; good input writes a sealed pack.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/models/pack/motor_parameter_table.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;

namespace {

/// One of our commands with its arguments ("axo-inspect FILE").
axo::test::CommandResult run(const std::string& args) {
  return axo::test::run_command(axo::test::app(args));
}

using Dir = axo::test::TempDir;

const std::string kData = (axo::test::source_dir() / "datasets/synthetic").string();

}  // namespace

TEST(FitMotorCli, BadLogNamesFileAndLineAndIsSkipped) {
  Dir d;
  const std::string good = kData + "/elbow/motor1_rs_60_0.1.log";
  const std::string bad = d.write("bad.log", "time,angle,velocity,current\n0,1,2,3\n10,1,nan,3\n");
  const std::string out = (d / "out.pack.json");
  // With a usable log beside it: skipped, named with its line in the table, the fit goes on.
  const auto r = run("axo-fit-motor joint --joint elbow --accept-poor --fit " + good + " " + bad +
                     " --out " + out);
  EXPECT_EQ(r.status, 0) << r.output;
  const auto table = r.output.find("skipped logs (1):");
  ASSERT_NE(table, std::string::npos) << r.output;
  EXPECT_NE(r.output.find(bad + ":3: column 'velocity': 'nan' is not finite", table),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(out));
  // Alone: nothing to fit, refused, nothing written.
  const std::string out2 = (d / "out2.pack.json");
  const auto alone = run("axo-fit-motor joint --joint elbow --fit " + bad + " --out " + out2);
  EXPECT_NE(alone.status, 0);
  EXPECT_NE(alone.output.find(bad + ":3: column 'velocity': 'nan' is not finite"),
            std::string::npos)
      << alone.output;
  EXPECT_FALSE(fs::exists(out2));
}

TEST(FitMotorCli, UnconnectedChannelIsRefused) {
  Dir d;
  const std::string out = (d / "out.pack.json");
  const auto r = run("axo-fit-motor joint --joint elbow --fit " + kData +
                     "/elbow/motor2_rs_60_0.1.log --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("looks unconnected"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(FitMotorCli, BadConfigValueNamesTheField) {
  Dir d;
  const std::string cfg = d.write("c.json", R"({"dynamic": {"substeps": 0}})");
  const std::string out = (d / "out.pack.json");
  const auto r = run("axo-fit-motor joint --joint elbow --fit " + kData +
                     "/elbow/motor1_rs_60_0.1.log --config " + cfg + " --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("field 'dynamic.substeps'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(FitMotorCli, UnwritableOutputFolderIsReportedBeforeTheFit) {
  const auto r = run("axo-fit-motor joint --joint elbow --fit " + kData +
                     "/elbow/motor1_rs_60_0.1.log --out /nonexistent-folder/out.pack.json");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("/nonexistent-folder"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("two-stage fit"), std::string::npos) << "the fit ran before the check";
}

TEST(FitMotorCli, WritesASealedPackWithProvenance) {
  Dir d;
  const std::string out = (d / "elbow.pack.json");
  const std::string log = kData + "/elbow/motor1_rs_60_0.2.log";
  const auto r = run("axo-fit-motor joint --joint elbow --fit " + log + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto pack = axo::ident::read_pack_file(out);  // refuses a bad checksum
  EXPECT_EQ(pack["kind"], "joint-motor");
  EXPECT_EQ(pack["inputs"][0]["path"], log);
  EXPECT_EQ(pack["inputs"][0]["sha256"], axo::ident::file_sha256(log));
  EXPECT_NE(pack["tool"]["command"].get<std::string>().find("--joint elbow"), std::string::npos);
  bool says_relative_to_J = false;
  for (const auto& n : pack["notes"])
    says_relative_to_J =
        says_relative_to_J || n.get<std::string>().find("relative to J") != std::string::npos;
  EXPECT_TRUE(says_relative_to_J);
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos)
        << "temporary file left behind";
  // Every printed parameter carries its unit from the one table (motor_parameter_table.hpp).
  int parameter_lines = 0;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string name;
    double value = 0;
    if (!(words >> name >> value)) continue;
    const char* unit = axo::models::motor_parameter_unit(name);
    if (*unit == 0) continue;
    ++parameter_lines;
    EXPECT_NE(line.find(std::string(" ") + unit + " "), std::string::npos) << line;
  }
  EXPECT_GE(parameter_lines, 9) << r.output;  // 5 of the two-stage fit, 4 of the one-stage
}

TEST(InspectCli, SummarisesGoodFilesAndFailsOnBadOnes) {
  Dir d;
  const auto ok = run("axo-inspect " + kData + "/elbow/motor1_rs_60_0.1.log " + kData +
                      "/elbow/motor2_rs_60_0.1.log");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("UNCONNECTED INPUT"), std::string::npos);
  const std::string bad = d.write("short.log", "time,angle,velocity,current\n0,1,2\n");
  const auto ko = run("axo-inspect " + bad);
  EXPECT_NE(ko.status, 0);
  EXPECT_NE(ko.output.find(bad + ":2: row has fewer than the 4 fields"), std::string::npos)
      << ko.output;
}

TEST(SimulateCli, SessionSubcommandWritesALoadableSessionFromAPack) {
  Dir d;
  const std::string out = (d / "session");
  const auto r = run("axo-simulate session --out " + out + " --seed 3 --muscle-pack " + kData +
                     "/wearer/truth.pack.json");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto i = run("axo-inspect " + out + "/session.json " + out + "/flexion-1_kincom.txt");
  EXPECT_EQ(i.status, 0) << i.output;
  EXPECT_NE(i.output.find("4 exercises, 2 band(s)"), std::string::npos) << i.output;
  // A different seed gives other recordings of the same wearer.
  EXPECT_NE(axo::ident::file_sha256(out + "/flexion-1_emg0.csv"),
            axo::ident::file_sha256(kData + "/wearer/flexion-1_emg0.csv"));
}
