// axo-validate: the bundled packs on the bundled held-out data, the report's figures against an
// independent computation, refusals of packs that do not fit, and report.html in headless
// Chromium (every plot present and drawn, no console errors; a PNG screenshot is kept in
// build/test-artifacts/).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/sim/joint_velocity_simulator.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/ident/validate/validation_series.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace axo::ident;

namespace {

const std::string kData = (axo::test::source_dir() / "datasets/synthetic").string();
const std::string kBin = std::string(AXO_TEST_BINARY_DIR) + "/apps/";

int run(const std::string& cmd, std::string* output = nullptr) {
  const auto r = axo::test::run_command(cmd);
  if (output) *output = r.output;
  return r.status;
}

using axo::test::slurp;

/// The elbow pack written by a fit on the bundled fit logs (into a temp folder).
std::string elbow_pack(const fs::path& dir) {
  const std::string e = kData + "/elbow/motor1_";
  const std::string out = (dir / "elbow.pack.json").string();
  std::string log;
  if (run(kBin + "axo-fit-motor joint --joint elbow --fit " + e + "rs_60_0.1.log " + e +
              "rs_60_0.2.log " + e + "sw_60_0.2.log --out " + out,
          &log) != 0)
    ADD_FAILURE() << log;
  return out;
}

using axo::test::TempDir;

}  // namespace

TEST(Validate, MotorReportFiguresMatchAnIndependentComputation) {
  TempDir t;
  const std::string pack = elbow_pack(t.path());
  const std::string v1 = kData + "/elbow/motor1_rs_60_0.15.log",
                    v2 = kData + "/elbow/motor1_sw_60_0.25.log";
  std::string log;
  ASSERT_EQ(run(kBin + "axo-validate --pack " + pack + " --motor-log " + v1 + " " + v2 + " --out " +
                    (t.path() / "rep").string(),
                &log),
            0)
      << log;
  const auto report = nlohmann::json::parse(slurp(t.path() / "rep/report.json"));
  ASSERT_EQ(report["packs"].size(), 1u);
  const auto& pr = report["packs"][0];
  EXPECT_EQ(pr["kind"], "joint-motor");
  EXPECT_EQ(pr["pass"], true);
  // Independent: RK4 with 8 sub-steps (not CVODES) and NMSE written out here.
  const auto p = axo::models::joint_parameters_from_json(read_pack_file(pack)["parameters"]);
  const MotorFitConfig c = load_motor_fit_config();
  JointVelocitySimulation sim = c.simulation;
  sim.substeps = 8;
  double pooled_err = 0, pooled_sum = 0, pooled_sq = 0, n_all = 0;
  std::vector<std::pair<std::vector<double>, std::vector<double>>> series;
  for (std::size_t r = 0; r < 2; ++r) {
    const auto rec = prepare_joint_record(read_motor_log(r == 0 ? v1 : v2), p.joint, c);
    std::vector<double> w(rec.time_s.size());
    // The current the pack's model is driven by: the log's, its monitor lag undone (i + tau di/dt).
    const double tau = read_pack_file(pack)["current_monitor"]["time_constant_s"].get<double>();
    std::vector<double> i(rec.current_A.size());
    for (std::size_t k = 0; k < i.size(); ++k)
      i[k] = rec.current_A[k] + tau * rec.current_rate_A_s[k];
    simulate_joint_velocity(p.motor, rec.time_s.data(), i.data(), w.size(), rec.velocity_rad_s[0],
                            sim, w.data());
    double mean = 0;
    for (double x : rec.velocity_rad_s) mean += x / static_cast<double>(w.size());
    double err = 0, var = 0;
    for (std::size_t k = 0; k < w.size(); ++k) {
      err += (rec.velocity_rad_s[k] - w[k]) * (rec.velocity_rad_s[k] - w[k]);
      var += (rec.velocity_rad_s[k] - mean) * (rec.velocity_rad_s[k] - mean);
      pooled_sum += rec.velocity_rad_s[k];
      pooled_sq += rec.velocity_rad_s[k] * rec.velocity_rad_s[k];
    }
    pooled_err += err;
    n_all += static_cast<double>(w.size());
    EXPECT_NEAR(pr["records"][r]["nmse"].get<double>(), 1 - err / var, 1e-4) << r;
    EXPECT_NEAR(pr["records"][r]["rms"].get<double>(),
                std::sqrt(err / static_cast<double>(w.size())), 1e-3)
        << r;
  }
  const double pooled_var = pooled_sq - pooled_sum * pooled_sum / n_all;
  EXPECT_NEAR(pr["pooled_nmse"].get<double>(), 1 - pooled_err / pooled_var, 1e-4);
}

TEST(Validate, MusclePackOnTheWearersHeldOutExercises) {
  TempDir t;
  std::string log;
  ASSERT_EQ(run(kBin + "axo-validate --pack " + kData + "/wearer/truth.pack.json --session " +
                    kData + "/wearer/session.json --out " + (t.path() / "rep").string(),
                &log),
            0)
      << log;
  const auto report = nlohmann::json::parse(slurp(t.path() / "rep/report.json"));
  const auto& pr = report["packs"][0];
  ASSERT_EQ(pr["records"].size(), 2u);  // only the exercises with role validate
  const auto truth = read_pack_file(kData + "/wearer/truth.pack.json");
  for (const auto& r : pr["records"]) {
    EXPECT_EQ(r["alignment"]["source"], "cross-correlation");
    const std::string name = r["name"].get<std::string>().substr(7);  // "wearer/..."
    EXPECT_NEAR(r["alignment"]["offset_s"].get<double>(),
                truth["alignment_truth"][name].get<double>(), 0.01);
    EXPECT_GT(r["nmse"].get<double>(), 0.75);
    // The zero readings counted in the record's Kin-Com export by the reader; the error where
    // the Kin-Com read is a part of the whole: (1 - f) rms_read^2 <= rms^2.
    const KinComExport kc = read_kincom_export(kData + "/wearer/" + name + "_kincom.txt");
    std::size_t zeros = 0;
    for (double f : kc.force_N) zeros += f == 0.0;
    const auto& z = r["kincom_zero_readings"];
    const double f = z["fraction"].get<double>(), read = z["rms_where_read"].get<double>(),
                 rms = r["rms"].get<double>();
    EXPECT_DOUBLE_EQ(f, static_cast<double>(zeros) / static_cast<double>(kc.force_N.size()));
    EXPECT_LE((1 - f) * read * read, rms * rms * (1 + 1e-12));
    EXPECT_GT(read, 0.0);
  }
  EXPECT_EQ(pr["pass"], true);
}

TEST(Validate, RefusesPacksThatDoNotFit) {
  TempDir t;
  std::string log;
  // A muscle pack on motor logs.
  EXPECT_NE(run(kBin + "axo-validate --pack " + kData + "/wearer/truth.pack.json --motor-log " +
                    kData + "/elbow/motor1_rs_60_0.15.log --out " + (t.path() / "a").string(),
                &log),
            0);
  EXPECT_NE(log.find("field 'kind': a 'muscle' pack does not fit motor logs"), std::string::npos)
      << log;
  // A tampered pack.
  auto pack = read_pack_file(kData + "/truth.pack.json");
  pack["parameters"]["gravity"] = 9.7;
  std::ofstream(t.path() / "bad.json") << pack.dump();
  EXPECT_NE(run(kBin + "axo-validate --pack " + (t.path() / "bad.json").string() + " --arm-log " +
                    kData + "/both/motor2_both_sine_2.log:" + kData +
                    "/both/motor1_both_sine_2.log --out " + (t.path() / "b").string(),
                &log),
            0);
  EXPECT_NE(log.find("field 'checksum': does not match"), std::string::npos) << log;
  pack["version"] = 7;
  std::ofstream(t.path() / "v7.json") << axo::models::seal_pack(pack).dump();
  EXPECT_NE(run(kBin + "axo-validate --pack " + (t.path() / "v7.json").string() + " --arm-log " +
                    kData + "/both/motor2_both_sine_2.log:" + kData +
                    "/both/motor1_both_sine_2.log --out " + (t.path() / "c").string(),
                &log),
            0);
  EXPECT_NE(log.find("field 'version'"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(t.path() / "a") || fs::exists(t.path() / "b") ||
               fs::exists(t.path() / "c"));
}

TEST(Validate, ReportOpensInHeadlessChromiumWithEveryPlotDrawn) {
  if (run("command -v chromium >/dev/null") != 0)
    GTEST_SKIP() << "chromium not installed (scripts/setup.sh installs it)";
  TempDir t;
  const std::string pack = elbow_pack(t.path());
  std::string log;
  // Two calibrations side by side: the one-stage pack against a two-stage one on the same log.
  const std::string e = kData + "/elbow/motor1_";
  const std::string two = (t.path() / "elbow-two-stage.pack.json").string();
  ASSERT_EQ(run(kBin + "axo-fit-motor joint --joint elbow --method two-stage --accept-poor --fit " +
                    e + "rs_60_0.1.log " + e + "sw_60_0.2.log --out " + two,
                &log),
            0)
      << log;
  ASSERT_EQ(run(kBin + "axo-validate --compare " + pack + " " + two + " --motor-log " + e +
                    "rs_60_0.15.log --out " + (t.path() / "cmp").string(),
                &log),
            0)
      << log;
  const auto cmp = nlohmann::json::parse(slurp(t.path() / "cmp/report.json"));
  ASSERT_TRUE(cmp.contains("comparison"));
  EXPECT_EQ(cmp["comparison"]["records"].size(), 1u);
  ASSERT_EQ(run(kBin + "axo-validate --pack " + kData + "/wearer/truth.pack.json --session " +
                    kData + "/wearer/session.json --out " + (t.path() / "rep").string(),
                &log),
            0)
      << log;
  // A failing report too: the elbow's pack on a shoulder log (60 s records, drawn as envelopes).
  ASSERT_NE(run(kBin + "axo-validate --pack " + pack + " --motor-log " + e + "rs_60_0.15.log " +
                    kData + "/shoulder/motor1_rs_60_0.2.log --out " + (t.path() / "fail").string(),
                &log),
            0)
      << log;
  ASSERT_NE(log.find("verdict: FAIL (exit code 3)"), std::string::npos) << log;
  const fs::path artifacts = fs::path(AXO_TEST_BINARY_DIR) / "test-artifacts";
  fs::create_directories(artifacts);
  // At a lab laptop's 1280 px and a desktop's 1920 px: every plot drawn, no horizontal scroll, no
  // table wider than the window, no name broken inside a word (names wrap only at separators, so
  // one that cannot fit overflows its cell), no plot under 80 % of its column, the verdict banner
  // there (the page's own script measures and says so in data-layout), and a screenshot of each.
  for (const int width : {1280, 1920}) {
    const std::string flags =
        "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
        "--disable-background-networking --disable-component-update --disable-sync "
        "--enable-logging=stderr --user-data-dir=" +
        (t.path() / "profile").string() +
        " --virtual-time-budget=5000 --window-size=" + std::to_string(width) + ",1000 ";
    for (const auto& [report, plots] :
         {std::pair{"rep", "2/2"}, std::pair{"cmp", "2/2"}, std::pair{"fail", "2/2"}}) {
      const std::string url = "file://" + (t.path() / report / "report.html").string();
      const std::string where = std::string(report) + " at " + std::to_string(width) + " px";
      std::string dom;
      ASSERT_EQ(run("timeout 120 " + flags + "--dump-dom " + url, &dom), 0) << dom;
      EXPECT_NE(dom.find(std::string("data-plots=\"") + plots + "\""), std::string::npos)
          << where << ": not every plot was drawn";
      const auto layout = dom.find("data-layout=\"");
      ASSERT_NE(layout, std::string::npos) << where << ": the layout check did not run";
      EXPECT_EQ(dom.substr(layout + 13, 4), "fits")
          << where << ": " << dom.substr(layout, dom.find('"', layout + 13) - layout);
      EXPECT_EQ(dom.find("CONSOLE"), std::string::npos) << where << ": console messages";
      EXPECT_EQ(dom.find("Uncaught"), std::string::npos) << where;
      const fs::path png =
          artifacts / ("report-" + std::string(report) + "-" + std::to_string(width) + ".png");
      std::string shot;
      ASSERT_EQ(run("timeout 120 " + flags + "--screenshot=" + png.string() + " " + url, &shot), 0)
          << shot;
      EXPECT_GT(fs::file_size(png), 10000u) << where;
    }
  }
  EXPECT_NE(slurp(t.path() / "fail/report.html").find("FAIL: 1 of 1 pack fails"),
            std::string::npos);
}

TEST(Validate, DrawsTheConvergenceHistoryWhenThePackCarriesOne) {
  TempDir t;
  auto pack = read_pack_file(kData + "/wearer/truth.pack.json");
  pack["convergence"] = nlohmann::json::array();
  for (int g = 0; g < 50; ++g)
    pack["convergence"].push_back(
        {{"evaluations", 25 * (g + 1)}, {"best_objective", 10.0 / (1 + g)}});
  std::ofstream(t.path() / "conv.json") << axo::models::seal_pack(pack).dump();
  std::string log;
  ASSERT_EQ(run(kBin + "axo-validate --pack " + (t.path() / "conv.json").string() + " --session " +
                    kData + "/wearer/session.json --out " + (t.path() / "rep").string(),
                &log),
            0)
      << log;
  const std::string html = slurp(t.path() / "rep/report.html");
  const auto at = html.find("data-record=\"convergence\"><svg");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NE(html.find("<path", at), std::string::npos);
}

// axo-validate --series: one CSV per record whose columns read back as the record's
// series, with the residual measured - modelled, and from which the record's NMSE is recomputed
// (1 - SSE / SST, docs/reference/model.md#fit-metric) independently of the scorer.
TEST(ValidationSeries, EachRecordsCsvHoldsItsSeriesAndGivesBackItsNmse) {
  const std::string pack = kData + "/truth.pack.json";
  const std::string pair =
      kData + "/both/motor2_both_sine_2.log:" + kData + "/both/motor1_both_sine_2.log";
  const PackValidation v = validate_pack(pack, read_pack_file(pack), {{}, {pair}, {}, false});
  ASSERT_EQ(v.records.size(), 2u);  // shoulder and elbow
  const fs::path dir = fs::temp_directory_path() / "axo-series-test";
  fs::remove_all(dir);
  const auto files = write_validation_series(dir.string(), {v});
  ASSERT_EQ(files.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    const ValidatedRecord& rec = v.records[r];
    EXPECT_EQ(fs::path(files[r]).parent_path().filename(), "truth.pack");
    std::ifstream in(files[r]);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "time_s,measured_rad_s,modelled_rad_s,residual_rad_s");
    std::vector<double> y, e;
    std::size_t k = 0;
    while (std::getline(in, line)) {
      double t, m, h, res;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &m, &h, &res), 4) << line;
      ASSERT_LT(k, rec.time_s.size());
      EXPECT_EQ(t, rec.time_s[k]);
      EXPECT_EQ(m, rec.measured[k]);
      EXPECT_EQ(h, rec.modelled[k]);
      EXPECT_EQ(res, m - h);
      y.push_back(m);
      e.push_back(res);
      ++k;
    }
    EXPECT_EQ(k, rec.time_s.size());
    double mean = 0, sse = 0, sst = 0;
    for (double m : y) mean += m / static_cast<double>(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) {
      sse += e[i] * e[i];
      sst += (y[i] - mean) * (y[i] - mean);
    }
    EXPECT_NEAR(1 - sse / sst, rec.nmse, 1e-9) << rec.name;
  }
  fs::remove_all(dir);
}
