// axo-controller-sim: the shipped control loop in closed loop against the simulated arm, with a
// simulated wearer for the admittance and load scenarios
// (libident/include/axo/ident/scenarios/controller_scenarios.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "axo/arm/arm_program.hpp"
#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/scenarios/controller_scenarios.hpp"
#include "axo/ident/scenarios/scenario_report.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "axo/runtime/arm_runtime_config.hpp"

using namespace axo;

namespace {

struct Options {
  std::string arm_pack, muscle_pack, wearer_pack, scenario = "trajectory", out;
  double mismatch = 0, load = 0.56, lag = ident::kSimulatedDriverCurrentLag_s, lead = -1;
  bool raw_velocity = false, json = false;
  std::uint64_t seed = 1;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--arm", o.arm_pack, "The arm pack the controller runs")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--muscle", o.muscle_pack,
                 "The estimator's muscle pack (admittance, load; default: the simulated wearer's "
                 "own parameters)")
      ->check(CLI::ExistingFile);
  app.add_option("--wearer", o.wearer_pack,
                 "Muscle pack of the simulated wearer's true muscles (default: the bundled "
                 "wearer, datasets/synthetic/wearer/truth.pack.json)")
      ->check(CLI::ExistingFile);
  app.add_option("--scenario", o.scenario, "trajectory | admittance | load")
      ->check(CLI::IsMember({"trajectory", "admittance", "load"}))
      ->capture_default_str();
  app.add_option("--mismatch", o.mismatch,
                 "Plant dynamics x (1 + F) against the pack: masses, inertias, friction")
      ->check(CLI::Range(-0.9, 5.0))
      ->capture_default_str();
  app.add_option("--load-kg", o.load, "The disc of the load scenario [kg]")->capture_default_str();
  app.add_option("--current-lag", o.lag,
                 "The drivers' current lag [s] (35-38 ms measured on the thesis's logs; 0 = ideal)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--current-lead", o.lead,
                 "The controller's compensation of that lag [s] (axo-arm --current-lead; 0 = "
                 "none; default: the --current-lag, a lead matched to the drives)")
      ->check(CLI::Range(0.0, 0.5));
  app.add_flag("--raw-velocity", o.raw_velocity,
               "Damp with the driver's filtered speed as read (do not undo its 5 Hz filter)");
  app.add_option("--seed", o.seed, "Seed of the wearer's EMG")->capture_default_str();
  app.add_option("--out", o.out, "Output folder (created)")->required();
  cli::add_json_flag(app, o.json);
}

ident::ControllerScenarioOptions scenario_options(const Options& o, arm::LoadedPacks& packs) {
  ident::ControllerScenarioOptions so;
  so.scenario = ident::parse_controller_scenario(o.scenario);
  so.mismatch = o.mismatch;
  so.seed = o.seed;
  so.load_kg = o.load;
  so.current_lag_s = o.lag;
  so.current_lead_s = o.lead >= 0 ? o.lead : o.lag;
  so.undo_velocity_filter = !o.raw_velocity;
  so.log_dir = o.out;
  if (so.scenario != ident::ControllerScenario::trajectory) {
    so.wearer =
        o.wearer_pack.empty()
            ? std::make_shared<const runtime::MuscleRuntimeConfig>(ident::bundled_wearer_truth())
            : runtime::load_muscle_pack(ident::read_pack_file(o.wearer_pack), o.wearer_pack,
                                        runtime::offline_study());
    if (!packs.muscle) packs.muscle = so.wearer;
  }
  return so;
}

/// The figures, the checks and the verdict on the console.
void print_result(const Options& o, const ident::ControllerScenarioResult& r) {
  std::printf("%s, mismatch %+.2f:\n", ident::to_string(r.scenario), o.mismatch);
  const char* names[2] = {"shoulder", "elbow"};
  const bool with_wearer = r.scenario != ident::ControllerScenario::trajectory;
  for (int j = 0; j < 2; ++j) {
    const auto& f = r.joint[j];
    char overshoot[64] = "-";
    if (std::isfinite(f.overshoot_rad))
      std::snprintf(overshoot, sizeof overshoot, "%.4f rad%s", f.overshoot_rad,
                    with_wearer ? " (past the wearer's intent)"
                    : f.overshoot_rad <= ident::kNoOvershootTolerance_rad ? " (none)"
                                                                          : " (OVERSHOOT)");
    std::printf(
        "  %-8s target %.3f rad  overshoot %s  settling %.2f s  steady-state error %.4f rad%s\n",
        names[j], f.target_rad, overshoot, f.settling_time_s, f.steady_state_error_rad,
        with_wearer                                                             ? ""
        : f.steady_state_error_rad <= ident::kZeroSteadyStateErrorTolerance_rad ? " (zero)"
                                                                                : " (NOT ZERO)");
  }
  if (r.load_share)
    std::printf("  load share carried by the arm %.1f %% (requirement 50 %%: %s)\n",
                100 * *r.load_share, *r.load_share >= 0.5 ? "met" : "NOT met");
  if (r.estimator_nmse) std::printf("  estimated wearer torque NMSE %.3f\n", *r.estimator_nmse);
  std::string failed;
  for (const auto& [name, ok] : ident::controller_checks(r))
    if (!ok) failed += (failed.empty() ? "" : ", ") + name;
  std::printf("  verdict: %s\n", failed.empty() ? "PASS (every check met)"
                                                : ("FAIL (not met: " + failed + ")").c_str());
  std::printf("  report: %s/report.html\n", o.out.c_str());
}

int run(const Options& o, int argc, char** argv) {
  arm::PackPaths paths{o.arm_pack, o.muscle_pack, std::nullopt};
  arm::LoadedPacks packs = arm::load_packs(paths);
  const ident::ControllerScenarioOptions so = scenario_options(o, packs);
  ident::prepare_output_folder(o.out);
  const ident::ControllerScenarioResult r = ident::run_controller_scenario(packs, so);
  const nlohmann::json ctx = {
      {"created", ident::iso_time_now()},
      {"command", ident::command_line(argc, argv)},
      {"arm_pack", {{"path", o.arm_pack}, {"checksum", packs.arm->checksum}}},
      {"seed", o.seed}};
  ident::write_controller_report(o.out, r, ctx);
  const int code = ident::controller_checks_pass(r) ? 0 : cli::kVerdictFails;
  if (o.json) {
    nlohmann::json j = ident::controller_report_json(r, ctx);
    j["report_dir"] = o.out;
    cli::print_json(j);
    return code;
  }
  print_result(o, r);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "axo-controller-sim: runs axo-arm's control loop (computed torque, admittance, estimator, "
      "safety) against the SUNDIALS arm plant, whose true dynamics may differ from the pack's, "
      "and writes DIR/arm.log, DIR/report.json and DIR/report.html.\n"
      "Scenarios: trajectory (the thesis's bang-bang-jerk test, 0 -> 1.57 rad in 2 s on both "
      "joints), admittance (a simulated wearer flexes, holds and extends the elbow; the arm "
      "follows their EMG torque), load (the wearer lifts and holds a 560 g disc; the share of its "
      "torque the arm carries). Each scenario's checks are the thesis's requirements: no "
      "overshoot and zero steady-state error (trajectory), a load share of at least 50 % (load), "
      "and the run finishing without a fault; exit code 3 when one fails, the report and the "
      "console naming it."};
  Options o;
  add_options(app, o);
  app.footer(cli::exit_codes_footer("a check fails (the report names it)"));
  cli::add_version_flag(app, "axo-controller-sim");
  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  ident::install_interrupt_handlers("axo-controller-sim");
  try {
    return run(o, argc, argv);
  } catch (const ident::Interrupted&) {
    return cli::report_failure(o.json, "axo-controller-sim", "interrupted; no report written",
                               cli::kInterrupted);
  } catch (const std::exception& e) {
    return cli::report_failure(o.json, "axo-controller-sim", e.what(), cli::kBadInput);
  }
}
