// The command-line tools as a user runs them: bad input gets a non-zero exit, a message naming the
// file and line (or field), and no output file; good input writes a sealed pack.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

struct RunResult {
  int status;
  std::string output;
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(AXO_TEST_BINARY_DIR) + "/apps/" + args + " 2>&1";
  RunResult r{0, ""};
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  r.status = ::pclose(p);
  return r;
}

class Dir {
 public:
  Dir()
      : p_(fs::temp_directory_path() /
           ("axo-cli-" + std::to_string(::getpid()) + "-" + std::to_string(n_++))) {
    fs::create_directories(p_);
  }
  ~Dir() { fs::remove_all(p_); }
  std::string file(const std::string& name, const std::string& text) const {
    std::ofstream(p_ / name) << text;
    return (p_ / name).string();
  }
  std::string path(const std::string& name) const { return (p_ / name).string(); }

 private:
  fs::path p_;
  static inline int n_ = 0;
};

const std::string kData = (axo::test::source_dir() / "datasets/synthetic").string();

}  // namespace

TEST(FitMotorCli, BadLogNamesFileAndLineAndWritesNothing) {
  Dir d;
  const std::string good = kData + "/elbow/motor1_rs_60_0.1.log";
  const std::string bad = d.file("bad.log", "time,angle,velocity,current\n0,1,2,3\n10,1,nan,3\n");
  const std::string out = d.path("out.pack.json");
  const RunResult r =
      run("axo-fit-motor joint --joint elbow --fit " + good + " " + bad + " --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(bad + ":3: column 'velocity': 'nan' is not finite"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(FitMotorCli, UnconnectedChannelIsRefused) {
  Dir d;
  const std::string out = d.path("out.pack.json");
  const RunResult r = run("axo-fit-motor joint --joint elbow --fit " + kData +
                          "/elbow/motor2_rs_60_0.1.log --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("looks unconnected"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(FitMotorCli, BadConfigValueNamesTheField) {
  Dir d;
  const std::string cfg = d.file("c.json", R"({"dynamic": {"substeps": 0}})");
  const std::string out = d.path("out.pack.json");
  const RunResult r = run("axo-fit-motor joint --joint elbow --fit " + kData +
                          "/elbow/motor1_rs_60_0.1.log --config " + cfg + " --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("field 'dynamic.substeps'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(FitMotorCli, UnwritableOutputFolderIsReportedBeforeTheFit) {
  const RunResult r = run("axo-fit-motor joint --joint elbow --fit " + kData +
                          "/elbow/motor1_rs_60_0.1.log --out /nonexistent-folder/out.pack.json");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("/nonexistent-folder"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("two-stage fit"), std::string::npos) << "the fit ran before the check";
}

TEST(FitMotorCli, WritesASealedPackWithProvenance) {
  Dir d;
  const std::string out = d.path("elbow.pack.json");
  const std::string log = kData + "/elbow/motor1_rs_60_0.2.log";
  const RunResult r = run("axo-fit-motor joint --joint elbow --fit " + log + " --out " + out);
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
}

TEST(InspectCli, SummarisesGoodFilesAndFailsOnBadOnes) {
  Dir d;
  const RunResult ok = run("axo-inspect " + kData + "/elbow/motor1_rs_60_0.1.log " + kData +
                           "/elbow/motor2_rs_60_0.1.log");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("UNCONNECTED INPUT"), std::string::npos);
  const std::string bad = d.file("short.log", "time,angle,velocity,current\n0,1,2\n");
  const RunResult ko = run("axo-inspect " + bad);
  EXPECT_NE(ko.status, 0);
  EXPECT_NE(ko.output.find(bad + ":2: row has fewer than the 4 fields"), std::string::npos)
      << ko.output;
}

TEST(SimulateCli, SessionSubcommandWritesALoadableSessionFromAPack) {
  Dir d;
  const std::string out = d.path("session");
  const RunResult r = run("axo-simulate session --out " + out + " --seed 3 --muscle-pack " + kData +
                          "/wearer/truth.pack.json");
  ASSERT_EQ(r.status, 0) << r.output;
  const RunResult i = run("axo-inspect " + out + "/session.json " + out + "/flexion-1_kincom.txt");
  EXPECT_EQ(i.status, 0) << i.output;
  EXPECT_NE(i.output.find("4 exercises, 2 band(s)"), std::string::npos) << i.output;
  // A different seed gives other recordings of the same wearer.
  EXPECT_NE(axo::ident::file_sha256(out + "/flexion-1_emg0.csv"),
            axo::ident::file_sha256(kData + "/wearer/flexion-1_emg0.csv"));
}
