// axo-fit-motor: identify friction, torque constants and the full arm from ESCON logs.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/base/pack_quality.hpp"
#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/output_guard.hpp"
#include "axo/ident/io/output_lock.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/log_intake.hpp"
#include "axo/ident/motor/motor_fit_run.hpp"
#include "axo/ident/optim/solver_logging.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/validate/pack_validation.hpp"

namespace fs = std::filesystem;
using namespace axo;

namespace {

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// Every file the fit reads: the logs (without their @START:END windows), both logs of each
/// two-joint pair, the joint packs and the configuration. The pack is never written over one.
std::vector<std::string> fit_inputs(std::vector<std::string> logs, std::vector<std::string> pairs,
                                    const std::vector<std::string>& others) {
  std::vector<std::string> in = ident::validation_data_files(logs, pairs, {});
  for (const std::string& o : others)
    if (!o.empty()) in.push_back(o);
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "axo-fit-motor: identifies the AXO-arm's motor and friction parameters from ESCON "
      "motor logs (docs/reference/formats.md#motor-logs) with Ceres, scores them by NMSE of the "
      "velocity "
      "re-simulated with SUNDIALS CVODES, and writes a parameter pack "
      "(docs/reference/formats.md#packs)."};
  app.require_subcommand(1);
  std::string config_path, out;

  std::string joint_name;
  std::vector<std::string> fit_logs, validate_logs;
  bool one_stage = true;
  auto* joint = app.add_subcommand(
      "joint",
      "Single-joint fit from bench logs of the tested channel: the thesis's two-stage "
      "procedure (steady-state friction, then k_t and k_f by simulation error) and a "
      "one-stage fit of the dynamics (k_t, b, tau_c, sigma and the current monitor's lag by "
      "simulation error); the pack carries the one --method names, by default the one that "
      "validates better, and records both");
  joint->add_option("--joint", joint_name, "shoulder or elbow")
      ->required()
      ->check(CLI::IsMember({"shoulder", "elbow"}));
  joint
      ->add_option("--fit", fit_logs,
                   "Motor logs to fit (motor1_*.log of the bench tests), or folders (every "
                   "motor1_*.log in them); PATH@START:END keeps only that window, in seconds from "
                   "the first row (to leave out an end stop). A log that cannot be used is "
                   "skipped and listed in a table at the end")
      ->required();
  joint->add_option("--validate", validate_logs,
                    "Held-out motor logs or folders to score (PATH@START:END as --fit)");
  joint
      ->add_option("--config", config_path,
                   "JSON merged over configs/fit-motor.json (docs/reference/configuration.md)")
      ->check(CLI::ExistingFile);
  std::string method = "auto";
  joint
      ->add_option(
          "--method", method,
          "Which fit the pack's parameters come from: one-stage (k_t, b, tau_c, sigma and the "
          "current monitor's lag by simulation error, started from the two-stage result), "
          "two-stage (the thesis's procedure), or auto: the one that validates better on the "
          "--validate logs, the one-stage fit without them; both are always run and recorded "
          "unless --no-one-stage")
      ->check(CLI::IsMember({"auto", "one-stage", "two-stage"}))
      ->capture_default_str();
  joint->add_flag("!--no-one-stage", one_stage,
                  "Skip the one-stage fit (implies --method two-stage)");
  bool check_joint = true;
  joint->add_flag("!--skip-joint-check", check_joint,
                  "Write the pack even when the fit looks like the other joint's (k_t/J and "
                  "tau_c/k_t closer to its reference values)");
  joint->add_option("--out", out, "Pack to write (atomically)")->required();

  std::string shoulder_pack, elbow_pack, angle_unit = "detect";
  std::vector<std::string> arm_fit, arm_validate;
  auto* arm = app.add_subcommand(
      "arm",
      "Two-joint refit on the assembled arm, by simulation error of both joints' motor-side "
      "velocities; the configuration's arm.refit chooses what is refitted: map (the default), "
      "the links' mass scale free and the ratios k_t/J, b/J, tau_c/J and sigma of both joints "
      "under the joint packs' prior; coulomb, the thesis's refit (7.4): k_t and b fixed from the "
      "joint packs, tau_c and sigma refitted");
  arm->add_option("--shoulder", shoulder_pack, "joint-motor pack of the shoulder")
      ->required()
      ->check(CLI::ExistingFile);
  arm->add_option("--elbow", elbow_pack, "joint-motor pack of the elbow")
      ->required()
      ->check(CLI::ExistingFile);
  arm->add_option("--fit", arm_fit,
                  "SHOULDER_LOG:ELBOW_LOG pairs to fit (in the real both/ logs: motor2:motor1), "
                  "or folders (every motor2_X.log:motor1_X.log pair in them); a pair that cannot "
                  "be used is skipped and listed in a table at the end")
      ->required();
  arm->add_option("--validate", arm_validate, "SHOULDER_LOG:ELBOW_LOG pairs or folders to score");
  arm->add_option("--angle-unit", angle_unit, "Angle unit of the logs: detect, degrees or radians")
      ->check(CLI::IsMember({"detect", "degrees", "radians"}))
      ->capture_default_str();
  arm->add_option("--config", config_path, "JSON merged over configs/fit-motor.json")
      ->check(CLI::ExistingFile);
  arm->add_option("--out", out, "Pack to write (atomically)")->required();
  bool screen = true;
  for (auto* sub : {joint, arm})
    sub->add_flag("!--no-screen", screen,
                  "Fit and score every row: no log screening (end stops, stalls, failed runs, "
                  "clock gaps are then not excluded; PATH@START:END windows still apply)");
  bool check_pairs = true;
  arm->add_flag("!--skip-pair-check", check_pairs,
                "Fit pairs even when the first log does not carry the arm's weight (the gravity "
                "signature of the shoulder)");

  bool json = false, accept_poor = false;
  for (auto* sub : {joint, arm}) {
    cli::add_json_flag(*sub, json);
    sub->add_flag("--accept-poor", accept_poor,
                  "Write the pack even when it is poor (its validation, or without --validate "
                  "its fit, below the requirement NMSE 0.8; a parameter on a bound; one the data "
                  "should determine without a standard error), marked poor in its quality: the "
                  "runtime and axo-arm refuse it unless given --allow-poor-pack");
  }
  app.footer(cli::exit_codes_footer("the fit ran but its pack is poor, and was not written"));
  cli::add_version_flag(app, "axo-fit-motor");
  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  // An option the chosen mode would ignore is refused, by name.
  if (joint->parsed() && !one_stage && method == "one-stage") {
    std::cerr << "axo-fit-motor: --method one-stage has no effect with --no-one-stage (the "
                 "one-stage fit is not run); give one or the other\n";
    return cli::kUsage;
  }
  ident::quiet_solver_logging();
  ident::install_interrupt_handlers("axo-fit-motor");
  try {
    ident::MotorFitConfig config = ident::load_motor_fit_config(config_path);
    if (!screen) config.screening.enabled = false;
    ident::check_outputs({{"--out", out}},
                         fit_inputs(ident::joint_log_arguments(concat(fit_logs, validate_logs)),
                                    ident::arm_pair_arguments(concat(arm_fit, arm_validate)),
                                    {shoulder_pack, elbow_pack, config_path}));
    const ident::OutputLock lock("--out", out);  // one run per pack (output_lock.hpp)
    ident::Provenance prov{
        "axo-fit-motor", ident::command_line(argc, argv), ident::iso_time_now(), {}};
    if (!config_path.empty()) prov.inputs.push_back(ident::hashed_input(config_path));
    const ident::MotorFitOutcome r =
        joint->parsed()
            ? ident::run_joint_fit(
                  {models::parse_joint_id(joint_name), fit_logs, validate_logs, one_stage,
                   method == "auto"
                       ? std::nullopt
                       : std::optional(method == "one-stage" ? ident::JointFitMethod::one_stage
                                                             : ident::JointFitMethod::two_stage),
                   check_joint, config, prov})
            : ident::run_arm_refit({shoulder_pack, elbow_pack, arm_fit, arm_validate,
                                    ident::parse_angle_unit_choice(angle_unit), check_pairs, config,
                                    prov});
    const nlohmann::json& pack = r.pack;
    // Deployable or not (pack_quality.hpp): a poor pack is written only when asked.
    const ident::PackQuality quality = ident::assess_pack_quality(
        pack, joint->parsed() ? models::PackKind::joint_motor : models::PackKind::arm);
    if (quality.poor && !accept_poor) {
      if (!json) std::cout << r.summary << ident::quality_verdict_line(quality, false) << "\n";
      return json ? cli::report_failure(json, "axo-fit-motor",
                                        ident::quality_verdict_line(quality, false),
                                        cli::kVerdictFails)
                  : cli::kVerdictFails;
    }
    ident::write_file_atomically(out, pack.dump(2) + "\n");
    if (json)
      cli::print_json(
          {{"command", joint->parsed() ? "joint" : "arm"}, {"pack_file", out}, {"pack", pack}});
    else
      std::cout << r.summary << "wrote " << out << "\n"
                << ident::quality_verdict_line(quality, true) << "\n";
  } catch (const ident::Interrupted&) {
    return cli::report_failure(json, "axo-fit-motor", "interrupted; no pack written",
                               cli::kInterrupted);
  } catch (const std::exception& e) {
    return cli::report_failure(json, "axo-fit-motor", e.what(), cli::kBadInput);
  }
  return cli::kSuccess;
}
