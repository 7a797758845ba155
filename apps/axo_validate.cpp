// axo-validate: score parameter packs on held-out recordings and write a report.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/output_guard.hpp"
#include "axo/ident/io/output_lock.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/optim/solver_logging.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/validate/pack_validation.hpp"
#include "axo/ident/validate/svg_plot.hpp"
#include "axo/ident/validate/validation_report.hpp"
#include "axo/ident/validate/validation_series.hpp"
#include "axo/ident/validate/verdict_explanation.hpp"

using namespace axo;

namespace {

struct Options {
  std::vector<std::string> packs, motor_logs, arm_logs, sessions, compare;
  std::string out, series;
  bool all = false, json = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--pack", o.packs, "Packs to score (joint-motor, arm or muscle)")
      ->check(CLI::ExistingFile);
  app.add_option("--compare", o.compare, "Two packs to score side by side on the same data")
      ->expected(2)
      ->check(CLI::ExistingFile);
  // Each pack is scored on the data that fits its kind: joint-motor packs on every --motor-log,
  // arm packs on every --arm-log, muscle packs on every --session.
  app.add_option("--motor-log", o.motor_logs,
                 "Motor logs for the joint-motor packs (PATH@START:END allowed)");
  app.add_option("--arm-log", o.arm_logs, "SHOULDER_LOG:ELBOW_LOG pairs for the arm packs");
  app.add_option("--session", o.sessions, "Session manifests for the muscle packs")
      ->check(CLI::ExistingFile);
  app.add_flag("--all-exercises", o.all,
               "Score every exercise, not only those with role 'validate'");
  app.add_option("--out", o.out, "Folder for report.json and report.html")->required();
  cli::add_json_flag(app, o.json);
  app.add_option("--series", o.series,
                 "Also write each record's measured, modelled and residual series as CSV under "
                 "DIR/<pack>/<record>.csv (time_s, then the record's unit)");
}

/// One pack's verdict and its records on the console; for a failing pack, why and what to try.
void print_validation(const std::string& pack, const ident::PackValidation& r) {
  std::printf("%s (%s): pooled NMSE %s over %zu records, requirement %.2f: %s (margin %s)\n",
              pack.c_str(), models::to_string(r.kind), ident::fitness_text(r.pooled_nmse).c_str(),
              r.records.size(), r.requirement, ident::verdict_words(r).c_str(),
              ident::margin_text(r.pooled_nmse, r.margin()).c_str());
  // The name column as wide as the longest name, so long record names keep the columns.
  int width = 0;
  for (const auto& rec : r.records) width = std::max(width, static_cast<int>(rec.name.size()));
  for (const auto& rec : r.records)
    std::printf("    %-*s  NMSE %-8s  RMS %.3f %s%s\n", width, rec.name.c_str(),
                ident::fitness_text(rec.nmse).c_str(), rec.rms, rec.unit.c_str(),
                r.record_passes(rec) ? "" : "  FAIL (below the requirement)");
  for (const auto& c : ident::explain_verdict(r).causes)
    std::printf("  why: %s\n       try: %s\n", c.seen.c_str(), c.to_try.c_str());
}

/// Every pack read (before any scoring), then each scored on the data of its kind.
std::vector<ident::PackValidation> score(const Options& o, const std::vector<std::string>& list) {
  std::vector<nlohmann::json> read;
  for (const auto& p : list) read.push_back(ident::read_pack_file(p));
  const ident::ValidationData data{o.motor_logs, o.arm_logs, o.sessions, o.all};
  std::vector<ident::PackValidation> results;
  for (std::size_t k = 0; k < list.size(); ++k) {
    ident::throw_if_stop_requested();
    results.push_back(ident::validate_pack(list[k], read[k], data));
    if (!o.json) print_validation(list[k], results.back());
  }
  return results;
}

/// The report (and the series), then the summary; returns the exit code.
int write_outputs(const Options& o, const std::vector<std::string>& list,
                  const std::vector<std::string>& data_files,
                  const std::vector<ident::PackValidation>& results, int argc, char** argv) {
  bool every_verdict_passes = true;
  for (const auto& r : results)
    every_verdict_passes = every_verdict_passes && r.every_verdict_passes();
  ident::ReportContext ctx{ident::iso_time_now(), ident::command_line(argc, argv),
                           o.compare.size() == 2, list, ident::find_documentation_site()};
  ctx.inputs.insert(ctx.inputs.end(), data_files.begin(), data_files.end());
  ident::write_report(o.out, results, ctx);
  std::vector<std::string> series_files;
  if (!o.series.empty()) series_files = ident::write_validation_series(o.series, results);
  if (o.json) {
    nlohmann::json j = ident::report_json(results, ctx);
    j["report_dir"] = o.out;
    if (!o.series.empty()) j["series_files"] = series_files;
    cli::print_json(j);
    return every_verdict_passes ? cli::kSuccess : cli::kVerdictFails;
  }
  if (!o.series.empty())
    std::cout << "series: " << series_files.size() << " CSV file(s) under " << o.series << "/\n";
  std::cout << "report: " << o.out << "/report.html (open it in a browser; no network needed)\n";
  if (!every_verdict_passes) {
    std::cout << "verdict: FAIL (exit code 3)\n";
    return cli::kVerdictFails;
  }
  return cli::kSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "axo-validate: re-simulates held-out recordings with parameter packs (the same model "
      "code the fitters use), scores them by NMSE and RMS error against the thesis's "
      "requirements (mechanical model E >= 0.8, joint-torque estimate E >= 0.75), and "
      "writes DIR/report.json and a self-contained DIR/report.html. Exits 3 when a verdict "
      "fails: a pack's pooled score or any one record below its requirement."};
  app.footer(cli::exit_codes_footer("a verdict fails (pooled or any record)"));
  cli::add_version_flag(app, "axo-validate");
  Options o;
  add_options(app, o);
  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  ident::quiet_solver_logging();
  ident::install_interrupt_handlers("axo-validate");
  std::vector<std::string> list = o.packs;
  list.insert(list.end(), o.compare.begin(), o.compare.end());
  if (list.empty() || (o.motor_logs.empty() && o.arm_logs.empty() && o.sessions.empty())) {
    std::cerr << "axo-validate: "
              << (list.empty() ? "give --pack PACK... or --compare PACK_A PACK_B"
                               : "give the data: --motor-log, --arm-log or --session")
              << " (see --help)\n";
    return cli::kUsage;
  }
  // A folder this run creates is removed again when it fails: nothing half-written is left.
  const bool created = !std::filesystem::exists(o.out);
  const bool series_created = !o.series.empty() && !std::filesystem::exists(o.series);
  const auto remove_created = [&] {
    std::error_code ec;
    if (created) std::filesystem::remove_all(o.out, ec);
    if (series_created) std::filesystem::remove_all(o.series, ec);
  };
  try {
    // Before any scoring: the report can be written (over no input), and plotted.
    // Every data file (the sessions' manifests read once): checked here, recorded in the report.
    const std::vector<std::string> data_files =
        ident::validation_data_files(o.motor_logs, o.arm_logs, o.sessions);
    std::vector<std::string> inputs = list;
    inputs.insert(inputs.end(), data_files.begin(), data_files.end());
    ident::check_output_folder("--out", o.out, {"report.json", "report.html"}, inputs);
    if (!o.series.empty()) ident::check_output_folder("--series", o.series, {}, inputs);
    ident::prepare_output_folder(o.out);
    if (!o.series.empty()) ident::prepare_output_folder(o.series);
    const ident::OutputLock lock("--out", o.out);  // one run per report (output_lock.hpp)
    if (!ident::gnuplot_available())
      throw std::runtime_error("gnuplot not found: install gnuplot-nox (scripts/setup.sh does)");
    const std::vector<ident::PackValidation> results = score(o, list);
    return write_outputs(o, list, data_files, results, argc, argv);
  } catch (const ident::Interrupted&) {
    remove_created();
    return cli::report_failure(o.json, "axo-validate", "interrupted; no report written",
                               cli::kInterrupted);
  } catch (const std::exception& e) {
    remove_created();
    return cli::report_failure(o.json, "axo-validate", e.what(), cli::kBadInput);
  }
}
