// axo-arm: runs the packs on the arm. Parses options, opens the link, hands both to
// axo::arm::run_arm (libarm/include/axo/arm/arm_program.hpp), prints what happened.
//
// Exit codes: 0 finished or stopped by SIGINT/SIGTERM; 1 refused before anything moved (a pack that
// does not verify, a bad trajectory or link configuration, a device that cannot be opened, a bad
// option); 2 a fault while running (silence, malformed data, a bad reading, a device error).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "axo/arm/arm_program.hpp"
#include "axo/arm/arm_supervisor.hpp"
#include "axo/arm/e3_link.hpp"
#include "axo/arm/escon_link.hpp"
#include "axo/arm/json_file.hpp"
#include "axo/arm/trajectory_check.hpp"
#include "axo/arm/trajectory_file.hpp"
#include "axo/cli/cli_conventions.hpp"
#include "axo/models/pack/pack_signature.hpp"
#ifdef AXO_ARM_HAVE_SIM
#include "axo/ident/sim/arm_plant.hpp"
#include "axo/ident/sim/measurement_model.hpp"
#include "axo/ident/sim/sim_arm_link.hpp"
#endif

namespace {

using namespace axo;

/// Everything the command line sets.
struct Options {
  bool json = false;
  std::string arm_pack, muscle_pack, trust, link, log_dir, trajectory, link_config;
  std::vector<std::string> emg;
  bool hold = false, admittance = false, torque = false, e3_log = false, realtime = false,
       quiet = false, overwrite = false, raw_velocity = false;
  double duration = 0, current_lead = 0;
  std::string interpolation = "monotone";
#ifdef AXO_ARM_HAVE_SIM
  double sim_mismatch = 0, sim_mass_scale = 1, sim_load = 0,
         sim_lag = ident::kSimulatedDriverCurrentLag_s;
  std::vector<double> sim_initial{0.0, 0.3};
  bool sim_unpaced = false;
#endif
  bool allow_poor = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--arm", o.arm_pack, "The arm pack (kind `arm`) the controller runs")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--muscle", o.muscle_pack,
                 "A muscle pack for the EMG -> elbow torque estimator (admittance, torque)")
      ->check(CLI::ExistingFile);
  app.add_option("--trust", o.trust,
                 "Public key file (axo-pack keygen's KEY.pub): load only packs it signed")
      ->check(CLI::ExistingFile);
  app.add_flag("--allow-poor-pack", o.allow_poor,
               "Run packs their fitter marked poor (written with --accept-poor: validation below "
               "the requirement, parameters on a bound or not determined); refused without it");
  app.add_option("--link", o.link,
                 "sim | escon:DEVICE[:BAUD] (the lab's ESCON logger board; its firmware from "
                 "the link configuration, late-2016 by default: 115200 baud, '$' + 10 digits "
                 "with the drivers' enable) | e3:DEVICE[:BAUD] (the thesis's real-time core: "
                 "references only; 230400 baud)")
      ->required();
  app.add_option("--link-config", o.link_config,
                 "JSON merged over configs/arm-link.json (RFC 7396): the board's firmware "
                 "(late-2016 | early-2016), channels, current gains, directions, signs and "
                 "offsets of its wiring")
      ->check(CLI::ExistingFile);
  auto* mode = app.add_option_group("mode", "What the arm does (exactly one)");
  mode->add_option("--trajectory", o.trajectory,
                   "CSV time_s,shoulder_rad,elbow_rad: follow it through the --interpolation "
                   "(velocities and accelerations its derivatives), then hold its last point. "
                   "Checked whole as it will be played before anything moves: range of motion "
                   "less the margin, speeds and accelerations within the link configuration's "
                   "trajectory_limits")
      ->check(CLI::ExistingFile);
  app.add_option("--interpolation", o.interpolation,
                 "monotone (default): piecewise cubic Hermite with shape-preserving slopes "
                 "(PCHIP), never beyond its waypoints; spline: the interpolating cubic B-spline "
                 "(smoother acceleration, may overshoot where the waypoints turn)")
      ->check(CLI::IsMember({"monotone", "spline"}))
      ->capture_default_str();
  mode->add_flag("--hold", o.hold, "Hold the posture measured at start");
  mode->add_flag("--admittance", o.admittance,
                 "Elbow follows the wearer's EMG torque through 10/(s+10); shoulder holds");
  mode->add_flag(
      "--torque", o.torque,
      "Elbow: K_tau x the wearer's EMG torque added to the feed-forward; shoulder holds");
  mode->require_option(1);
  app.add_option("--emg", o.emg,
                 "EMG source(s) for --admittance/--torque: - (stdin), a FIFO, a UNIX socket or a "
                 "growing file, carrying Myo EMG rows "
                 "(docs/reference/arm-link.md#modes-emg-safety-signals), band-prefixed "
                 "(band,time,pod1..pod8) or one source per band (first = band 0)");
  app.add_option("--duration", o.duration,
                 "Stop after S seconds, S > 0 (default: trajectory end + 1 s; other modes run "
                 "until a signal)")
      ->check(CLI::PositiveNumber);
  app.add_option("--log", o.log_dir,
                 "Folder for arm.log (every tick, lossless; format: "
                 "docs/reference/arm-link.md#the-controller-log)")
      ->required();
  app.add_flag("--overwrite", o.overwrite,
               "Replace the --log folder's arm.log if the folder exists (refused otherwise)");
  app.add_flag("--e3-log", o.e3_log, "Also write arm.e3.log in the thesis's 19-integer rows");
  app.add_flag("--realtime", o.realtime,
               "Ask for SCHED_FIFO and mlockall (says clearly when the system refuses)");
  app.add_flag("--quiet", o.quiet, "Print only errors and the exit summary");
  app.add_option("--current-lead", o.current_lead,
                 "Compensate a drive current lag of S seconds with a lead on the trajectory's "
                 "feed-forward. Off (0) by default: set it to your drives' own lag once measured "
                 "(the lab's logs show 35-38 ms from command to logged current, of which the "
                 "current monitor's 18-26 ms; a lead longer than the drives' lag overshoots)")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.add_flag("--raw-velocity", o.raw_velocity,
               "Damp with the velocity reading as it comes (by default the ESCON's 5 Hz "
               "first-order speed filter is undone: w = y + tau dy/dt)");
#ifdef AXO_ARM_HAVE_SIM
  auto* sim = app.add_option_group("sim", "The simulated arm of --link sim");
  sim->add_option("--sim-mismatch", o.sim_mismatch,
                  "Plant dynamics x (1 + F) against the pack (masses, inertias, friction)");
  sim->add_option("--sim-mass-scale", o.sim_mass_scale, "Plant link masses and inertias x S");
  sim->add_option("--sim-load", o.sim_load, "A point mass at the hand [kg]");
  sim->add_option("--sim-current-lag", o.sim_lag, "The drivers' current lag [s]")
      ->capture_default_str();
  sim->add_option("--sim-initial", o.sim_initial, "Initial shoulder and elbow angle [rad]")
      ->expected(2);
  sim->add_flag("--sim-unpaced", o.sim_unpaced, "Run as fast as it computes (no real-time pacing)");
#endif
}

/// The link's wiring: configs/arm-link.json, with --link-config merged over it.
arm::ArmLinkConfig link_wiring(const Options& o) {
  if (o.link_config.empty())
    return arm::arm_link_config_from_json(arm::default_arm_link_json(), "configs/arm-link.json");
  return arm::arm_link_config_with_patch(arm::read_json_file(o.link_config), o.link_config);
}

#ifdef AXO_ARM_HAVE_SIM
std::unique_ptr<arm::ArmLink> simulated_link(const Options& o, const arm::LoadedPacks& packs) {
  auto truth = ident::with_mass_scale(ident::with_mismatch(packs.arm->model, o.sim_mismatch),
                                      o.sim_mass_scale);
  truth.links = ident::with_hand_load(truth.links, o.sim_load);
  ident::ArmPlantOptions po;
  po.current_lag_s = o.sim_lag;
  ident::ArmState init;
  init.theta_rad = {o.sim_initial[0], o.sim_initial[1]};
  ident::SimArmLinkOptions so;
  so.paced = !o.sim_unpaced;
  return std::make_unique<ident::SimArmLink>(std::make_unique<ident::ArmPlant>(truth, init, po),
                                             so);
}
#endif

/// The link --link names. `refused` is why the packs did not load ("" when they did): a real
/// link still opens (so that it can be sent zero current), the simulated one cannot.
std::unique_ptr<arm::ArmLink> open_link(const Options& o, const arm::LoadedPacks& packs,
                                        const arm::ArmLinkConfig& wiring,
                                        const std::string& refused) {
  std::array<double, 2> gear{50.0, 50.0};
  if (packs.arm)
    for (int j = 0; j < 2; ++j) gear[j] = packs.arm->arm.joint[j].motor.gear_ratio;
  if (o.link.rfind("escon:", 0) == 0)
    return std::make_unique<arm::EsconLink>(
        arm::parse_serial_spec(o.link.substr(6), arm::escon_default_baud(wiring.firmware)), wiring,
        gear);
  if (o.link.rfind("e3:", 0) == 0)
    return std::make_unique<arm::E3Link>(arm::parse_serial_spec(o.link.substr(3)));
  if (o.link == "sim") {
#ifdef AXO_ARM_HAVE_SIM
    if (!packs.arm) throw std::runtime_error(refused);
    return simulated_link(o, packs);
#else
    (void)refused;
    throw std::runtime_error("--link sim: this is the runtime-only build (no simulator)");
#endif
  }
  throw std::runtime_error("--link '" + o.link +
                           "': expected sim, escon:DEVICE[:BAUD] or e3:DEVICE[:BAUD]");
}

arm::ArmProgramOptions program_options(const Options& o, const arm::JointTrajectory* traj,
                                       const std::function<void(const std::string&)>& say) {
  arm::ArmProgramOptions opt;
  opt.mode = o.hold         ? arm::ArmMode::hold
             : o.admittance ? arm::ArmMode::admittance
             : o.torque     ? arm::ArmMode::torque
                            : arm::ArmMode::trajectory;
  opt.trajectory = traj;
  opt.emg_sources = o.emg;
  opt.duration_s = o.duration;
  opt.log_dir = o.log_dir;
  opt.e3_log = o.e3_log;
  opt.say = say;
  opt.undo_velocity_filter = !o.raw_velocity;
  opt.gains.current_lead_s = o.current_lead;
  return opt;
}

/// The run's summary on stderr (and as JSON with --json); returns its exit code.
int report_run(const arm::ArmRunResult& r, const Options& o, const arm::ArmLink& link) {
  const auto& st = r.stats;
  std::fprintf(stderr,
               "axo-arm: stopped: %s%s%s\n"
               "axo-arm: %lld ticks, deadline misses %lld, tick time mean %.1f us, worst %.1f us, "
               "loop rate %.1f Hz, worst period %.1f ms; max current %.3f A shoulder, %.3f A "
               "elbow; reloads %lld "
               "(%lld refused); log %s/arm.log (%zu records dropped)\n",
               arm::to_string(r.reason), r.detail.empty() ? "" : ": ", r.detail.c_str(),
               static_cast<long long>(st.ticks), static_cast<long long>(st.deadline_misses),
               st.mean_tick_us, st.worst_tick_us, st.rate_Hz, st.worst_period_us / 1000.0,
               st.max_abs_current_A[0], st.max_abs_current_A[1], static_cast<long long>(st.reloads),
               static_cast<long long>(st.reloads_refused), o.log_dir.c_str(), st.log_dropped);
  nlohmann::json summary = {
      {"stopped", arm::to_string(r.reason)},
      {"detail", r.detail},
      {"exit_code", r.exit_code()},
      {"ticks", st.ticks},
      {"deadline_misses", st.deadline_misses},
      {"tick_time_us", {{"mean", st.mean_tick_us}, {"worst", st.worst_tick_us}}},
      {"worst_period_s", st.worst_period_us * 1e-6},
      {"loop_rate_Hz", st.rate_Hz},
      {"max_abs_current_A",
       {{"shoulder", st.max_abs_current_A[0]}, {"elbow", st.max_abs_current_A[1]}}},
      {"reloads", st.reloads},
      {"reloads_refused", st.reloads_refused},
      {"log", o.log_dir + "/arm.log"},
      {"log_records_dropped", st.log_dropped}};
#ifdef AXO_ARM_HAVE_SIM
  if (const auto* sim_link = dynamic_cast<const ident::SimArmLink*>(&link)) {
    std::fprintf(stderr, "axo-arm: sim: worst wake-up after a deadline %.1f us\n",
                 sim_link->worst_wake_latency_us());
    summary["sim_worst_wake_latency_us"] = sim_link->worst_wake_latency_us();
  }
#else
  (void)link;
#endif
  if (o.json) cli::print_json(summary);
  return r.exit_code();
}

void request_realtime_if_asked(const Options& o) {
  if (!o.realtime) return;
  const std::string why = arm::request_realtime();
  if (why.empty())
    std::cerr << "axo-arm: --realtime: SCHED_FIFO priority 80, memory locked\n";
  else
    std::cerr << "axo-arm: --realtime: the system refused: " << why
              << "; running without real-time scheduling\n";
}

/// Everything after the options: packs verified first (nothing but zero current is ever sent
/// before they do), the link opened, the trajectory checked whole, then the supervised run.
int run(const Options& o) {
  auto say = [&](const std::string& s) {
    if (!o.quiet) std::cerr << "axo-arm: " << s << "\n";
  };
  arm::PackPaths paths{o.arm_pack, o.muscle_pack, std::nullopt, o.allow_poor};
  std::unique_ptr<arm::ArmLink> link_ptr;
  try {
    if (!o.trust.empty())
      paths.trust = models::public_key_from_json(arm::read_json_file(o.trust), o.trust);
    arm::LoadedPacks packs;
    std::string refused;
    try {
      packs = arm::load_packs(paths);
    } catch (const std::exception& e) {
      refused = e.what();
    }
    const arm::ArmLinkConfig wiring = link_wiring(o);
    link_ptr = open_link(o, packs, wiring, refused);
    if (!refused.empty()) {
      link_ptr->send_zero();
      return cli::report_failure(o.json, "axo-arm", "refused, the drivers stay off: " + refused,
                                 cli::kBadInput);
    }
    std::unique_ptr<arm::JointTrajectory> traj;
    if (!o.trajectory.empty()) {
      traj = std::make_unique<arm::JointTrajectory>(arm::read_trajectory_file(
          o.trajectory,
          o.interpolation == "spline" ? arm::Interpolation::spline : arm::Interpolation::monotone));
      arm::check_trajectory(*traj, wiring.trajectory, link_ptr->period_s(), o.trajectory);
    }
    request_realtime_if_asked(o);
    const arm::ArmProgramOptions opt = program_options(o, traj.get(), say);
    say("link: " + link_ptr->describe() + "; mode " + arm::to_string(opt.mode) + "; arm pack " +
        packs.arm->checksum.substr(0, 19) + "...");
    // The handlers first (the child keeps them across the fork), then the supervisor: the
    // control loop in a child, the parent writing the zero frame when it ends, however it ends.
    const arm::ZeroFrame frame = link_ptr->zero_frame();
    arm::install_arm_signal_handlers(frame);
    auto control = [&]() -> int {
      return report_run(arm::run_arm(*link_ptr, paths, packs, opt), o, *link_ptr);
    };
    if (frame.fd < 0) return control();  // no device (the simulation): nothing to supervise
    return arm::run_supervised(frame, control, say);
  } catch (const std::exception& e) {
    if (link_ptr) link_ptr->send_zero();
    return cli::report_failure(o.json, "axo-arm", e.what(), cli::kBadInput);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "axo-arm: run parameter packs on the AXO-arm.\n"
      "Loads and verifies the packs, then runs the computed-torque controller (and, with a muscle\n"
      "pack, the EMG torque estimator) once per measurement of the link, with the compiled-in\n"
      "safety limits. On the ESCON board every stop sends the disabling command (both drivers\n"
      "off, PWM 0). Any fault does so at once and exits 2; SIGINT/SIGTERM do and exit 0;\n"
      "SIGHUP reloads the packs (a pack that fails verification is refused and the running one\n"
      "stays). The link protocols and the log format:\n"
      "docs/reference/arm-link.md; a walkthrough: docs/guides/deploy-to-the-arm.md.\n"
      "Exit codes: 0 finished or stopped by a signal, 1 refused before anything moved (pack,\n"
      "trajectory, configuration, device, options), 2 a fault while running."};
  axo::cli::add_version_flag(app, "axo-arm");
  Options o;
  axo::cli::add_json_flag(app, o.json);
  add_options(app, o);
  if (axo::cli::print_bash_completion_if_asked(app, argc, argv)) return 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  }
  {
    std::error_code ec;
    if (std::filesystem::exists(o.log_dir, ec) && !o.overwrite) {
      std::cerr << "axo-arm: --log " << o.log_dir
                << ": exists; nothing was started (give another folder, or --overwrite to "
                   "replace its log)\n";
      return 1;
    }
  }
  return run(o);
}
