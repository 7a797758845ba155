// axo-validate: score parameter packs on held-out recordings and write a report.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/optim/solver_logging.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/validate/pack_validation.hpp"
#include "axo/ident/validate/svg_plot.hpp"
#include "axo/ident/validate/validation_report.hpp"
#include "axo/ident/validate/validation_series.hpp"

using namespace axo;

int main(int argc, char** argv) {
  CLI::App app{
      "axo-validate: re-simulates held-out recordings with parameter packs (the same model "
      "code the fitters use), scores them by NMSE and RMS error against the thesis's "
      "requirements (mechanical model E >= 0.8, joint-torque estimate E >= 0.75), and "
      "writes DIR/report.json and a self-contained DIR/report.html. Exits 3 when a verdict "
      "fails: a pack's pooled score or any one record below its requirement."};
  app.footer(cli::exit_codes_footer("a verdict fails (pooled or any record)"));
  cli::add_version_flag(app, "axo-validate");
  std::vector<std::string> packs, motor_logs, arm_logs, sessions, compare;
  std::string out;
  bool all = false;
  app.add_option("--pack", packs, "Packs to score (joint-motor, arm or muscle)")
      ->check(CLI::ExistingFile);
  app.add_option("--compare", compare, "Two packs to score side by side on the same data")
      ->expected(2)
      ->check(CLI::ExistingFile);
  // Each pack is scored on the data that fits its kind: joint-motor packs on every --motor-log,
  // arm packs on every --arm-log, muscle packs on every --session.
  auto* m = app.add_option("--motor-log", motor_logs,
                           "Motor logs for the joint-motor packs (PATH@START:END allowed)");
  auto* a = app.add_option("--arm-log", arm_logs, "SHOULDER_LOG:ELBOW_LOG pairs for the arm packs");
  auto* s = app.add_option("--session", sessions, "Session manifests for the muscle packs")
                ->check(CLI::ExistingFile);
  (void)m;
  (void)a;
  (void)s;
  app.add_flag("--all-exercises", all, "Score every exercise, not only those with role 'validate'");
  app.add_option("--out", out, "Folder for report.json and report.html")->required();
  bool json = false;
  cli::add_json_flag(app, json);
  std::string series;
  app.add_option("--series", series,
                 "Also write each record's measured, modelled and residual series as CSV under "
                 "DIR/<pack>/<record>.csv (time_s, then the record's unit)");
  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  ident::quiet_solver_logging();
  ident::install_interrupt_handlers("axo-validate");
  std::vector<std::string> list = packs;
  list.insert(list.end(), compare.begin(), compare.end());
  if (list.empty() || (motor_logs.empty() && arm_logs.empty() && sessions.empty())) {
    std::cerr << "axo-validate: "
              << (list.empty() ? "give --pack PACK... or --compare PACK_A PACK_B"
                               : "give the data: --motor-log, --arm-log or --session")
              << " (see --help)\n";
    return cli::kUsage;
  }
  // A folder this run creates is removed again when it fails: nothing half-written is left.
  const bool created = !std::filesystem::exists(out);
  const bool series_created = !series.empty() && !std::filesystem::exists(series);
  const auto remove_created = [&] {
    std::error_code ec;
    if (created) std::filesystem::remove_all(out, ec);
    if (series_created) std::filesystem::remove_all(series, ec);
  };
  try {
    // Before any scoring: the report can be written, and plotted.
    ident::prepare_output_folder(out);
    if (!series.empty()) ident::prepare_output_folder(series);
    if (!ident::gnuplot_available())
      throw std::runtime_error("gnuplot not found: install gnuplot-nox (scripts/setup.sh does)");
    std::vector<nlohmann::json> read;  // every pack before any scoring
    for (const auto& p : list) read.push_back(ident::read_pack_file(p));
    const ident::ValidationData data{motor_logs, arm_logs, sessions, all};
    std::vector<ident::PackValidation> results;
    bool every_verdict_passes = true;
    for (std::size_t k = 0; k < list.size(); ++k) {
      ident::throw_if_stop_requested();
      const std::string& p = list[k];
      results.push_back(ident::validate_pack(p, read[k], data));
      const auto& r = results.back();
      const std::size_t failing = r.records_failing();
      const std::string verdict = !r.pass() ? "FAIL"
                                  : failing == 0
                                      ? "PASS"
                                      : "FAIL (pooled passes, " + std::to_string(failing) + " of " +
                                            std::to_string(r.records.size()) + " records fail)";
      every_verdict_passes = every_verdict_passes && r.every_verdict_passes();
      if (json) continue;
      std::printf(
          "%s (%s): pooled NMSE %.4f over %zu records, requirement %.2f: %s (margin %+.3f)\n",
          p.c_str(), models::to_string(r.kind), r.pooled_nmse, r.records.size(), r.requirement,
          verdict.c_str(), r.margin());
      // The name column as wide as the longest name, so long record names keep the columns.
      int width = 0;
      for (const auto& rec : r.records) width = std::max(width, static_cast<int>(rec.name.size()));
      for (const auto& rec : r.records)
        std::printf("    %-*s  NMSE %7.4f  RMS %.3f %s%s\n", width, rec.name.c_str(), rec.nmse,
                    rec.rms, rec.unit.c_str(),
                    r.record_passes(rec) ? "" : "  FAIL (below the requirement)");
    }
    ident::ReportContext ctx{ident::iso_time_now(), ident::command_line(argc, argv),
                             compare.size() == 2, list};
    for (const auto& f : ident::validation_data_files(motor_logs, arm_logs, sessions))
      ctx.inputs.push_back(f);
    ident::write_report(out, results, ctx);
    std::vector<std::string> series_files;
    if (!series.empty()) series_files = ident::write_validation_series(series, results);
    if (json) {
      nlohmann::json j = ident::report_json(results, ctx);
      j["report_dir"] = out;
      if (!series.empty()) j["series_files"] = series_files;
      cli::print_json(j);
      return every_verdict_passes ? cli::kSuccess : cli::kVerdictFails;
    }
    if (!series.empty())
      std::cout << "series: " << series_files.size() << " CSV file(s) under " << series << "/\n";
    std::cout << "report: " << out << "/report.html (open it in a browser; no network needed)\n";
    if (!every_verdict_passes) {
      std::cout << "verdict: FAIL (exit code 3)\n";
      return cli::kVerdictFails;
    }
  } catch (const ident::Interrupted&) {
    remove_created();
    std::cerr << "axo-validate: interrupted; no report written\n";
    return cli::kInterrupted;
  } catch (const std::exception& e) {
    remove_created();
    std::cerr << "axo-validate: " << e.what() << "\n";
    return cli::kBadInput;
  }
  return cli::kSuccess;
}
