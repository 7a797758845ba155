// axo-simulate: synthetic lab logs from a parameter pack or the reference values.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "axo/arm/arm_link_config.hpp"
#include "axo/arm/json_file.hpp"
#include "axo/arm/trajectory_file.hpp"
#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/number_text.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/ident/synth/emg_replay.hpp"
#include "axo/ident/synth/escon_board_emulator.hpp"
#include "axo/ident/synth/held_out_wearers.hpp"
#include "axo/ident/synth/synthetic_lab.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "axo/models/pack/motor_parameters.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"
#include "axo/runtime/reference_generators.hpp"

namespace fs = std::filesystem;
using namespace axo;

namespace {

std::atomic<bool> g_board_stop{false};
extern "C" void on_board_signal(int) { g_board_stop.store(true); }

void write_test(const std::string& out, const ident::SyntheticTest& t) {
  for (const auto& [prefix, text] :
       {std::pair{"motor1_", &t.motor1_log}, std::pair{"motor2_", &t.motor2_log},
        std::pair{"input_", &t.input_log}}) {
    const std::string path = (fs::path(out) / (prefix + t.name + ".log")).string();
    ident::write_file_atomically(path, *text);
    std::cout << "wrote " << path << "\n";
  }
  std::cout << t.name << ": " << t.description << "\n";
}

/// The options every simulating subcommand shares: the truth and the measurement effects.
struct Common {
  std::string pack_path;
  std::uint64_t seed = ident::kBundledDatasetSeed;
  ident::MeasurementModel meas;
};

void add_common(CLI::App* sub, Common& c) {
  sub->add_option("--pack", c.pack_path,
                  "Ground-truth parameter pack (arm or joint-motor); default: "
                  "docs/reference/model.md#reference-values values")
      ->check(CLI::ExistingFile);
  sub->add_option("--seed", c.seed, "Random seed (clock jitter, noise, pulse widths)")
      ->capture_default_str();
  sub->add_option("--current-noise", c.meas.current_noise_steps,
                  "Current noise std. dev. [ADC steps]")
      ->capture_default_str();
  sub->add_option("--velocity-noise", c.meas.velocity_noise_steps,
                  "Velocity noise std. dev. [ADC steps]")
      ->capture_default_str();
  sub->add_option("--angle-noise", c.meas.angle_noise_steps, "Angle noise std. dev. [ADC steps]")
      ->capture_default_str();
  sub->add_option("--current-lag", c.meas.driver_current_lag_s,
                  "Driver current lag time constant [s]")
      ->capture_default_str();
  sub->add_flag("--lag-in-monitor", c.meas.current_lag_in_monitor,
                "Put the current lag in the driver's monitor output only (the motor follows the "
                "command at once, the log shows it lagged, as the lab's real logs suggest); "
                "default: in the motor's current");
  sub->add_option("--velocity-zero", c.meas.velocity_zero_code,
                  "ADC code the velocity channel reads at rest (509 reads -1.535 rad/s, 511.5 "
                  "reads 0)")
      ->capture_default_str();
}

// dataset: the whole bundled dataset.
struct DatasetOptions {
  std::string out;
};

CLI::App* add_dataset(CLI::App& app, DatasetOptions& o, Common& c) {
  auto* dataset = app.add_subcommand(
      "dataset", "Write the whole bundled dataset (thesis Tables 6.1 and 7.1) into a folder");
  dataset->add_option("--out", o.out, "Output folder (created)")->required();
  add_common(dataset, c);
  return dataset;
}

void run_dataset(const DatasetOptions& o, const Common& c, int argc, char** argv) {
  const ident::SimulationTruth truth = ident::simulation_truth(c.pack_path);
  fs::create_directories(o.out);
  ident::check_folder_writable(o.out);
  ident::DatasetWriteOptions opt;
  opt.seed = c.seed;
  opt.measurement = c.meas;
  opt.created = ident::iso_time_now();
  opt.command = ident::command_line(argc, argv);
  opt.truth_source = truth.source;
  opt.truth_sha256 = truth.sha256;
  // Ctrl-C stops between two files (exit 130; the files written so far stay, each whole). The
  // progress line rewrites itself on a terminal and is one plain line per file elsewhere.
  ident::install_interrupt_handlers("axo-simulate");
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  opt.progress = [terminal](const std::string& rel) {
    ident::throw_if_stop_requested();
    if (terminal)
      std::cerr << "\r\033[Kwrote " << rel << std::flush;
    else
      std::cerr << "wrote " << rel << "\n";
  };
  const auto files = ident::write_bundled_dataset(o.out, truth.params, opt);
  if (terminal) std::cerr << "\r\033[K";
  std::cout << "wrote " << files.size() << " files into " << o.out << "\n";
}

// joint: one single-joint bench test.
struct JointOptions {
  std::string joint_name = "elbow", signal = "square", name, out_dir;
  double offset = -1, amplitude = 0.1, min_width = 0.05, max_width = 0.5, f0 = 1.0, f1 = 10.0,
         duration = 60.0, initial_angle = 90.0, guard = 30.0;
};

CLI::App* add_joint(CLI::App& app, JointOptions& o, Common& c) {
  auto* joint = app.add_subcommand(
      "joint", "One single-joint bench test (tested joint on motor1, motor2 unconnected)");
  joint->add_option("--joint", o.joint_name, "shoulder or elbow")
      ->check(CLI::IsMember({"shoulder", "elbow"}))
      ->capture_default_str();
  joint
      ->add_option("--signal", o.signal,
                   "square (random-period pulses) or sweep (linear sine sweep)")
      ->check(CLI::IsMember({"square", "sweep"}))
      ->capture_default_str();
  joint->add_option("--offset", o.offset,
                    "Current offset added to the magnitude [A] (default: " +
                        ident::shortest(ident::default_bench_offset_A(models::JointId::elbow)) +
                        " elbow, " +
                        ident::shortest(ident::default_bench_offset_A(models::JointId::shoulder)) +
                        " shoulder, "
                        "as the thesis)");
  joint->add_option("--amplitude", o.amplitude, "Amplitude above the offset [A]")
      ->capture_default_str();
  joint->add_option("--min-width", o.min_width, "Shortest pulse [s] (square)")
      ->capture_default_str();
  joint->add_option("--max-width", o.max_width, "Longest pulse [s] (square)")
      ->capture_default_str();
  joint->add_option("--f0", o.f0, "Sweep start frequency [Hz]")->capture_default_str();
  joint->add_option("--f1", o.f1, "Sweep end frequency [Hz]")->capture_default_str();
  joint->add_option("--duration", o.duration, "Length of the test [s]")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  joint->add_option("--initial-angle", o.initial_angle, "Joint angle at the start [deg]")
      ->capture_default_str();
  joint
      ->add_option(
          "--guard", o.guard,
          "Square pulses: beyond this many degrees from the start, the next pulse turns back")
      ->check(CLI::Range(0.001, 360.0))
      ->capture_default_str();
  joint
      ->add_option("--name", o.name,
                   "Test name: files motor1_NAME.log, motor2_NAME.log, input_NAME.log")
      ->required();
  joint->add_option("--out", o.out_dir, "Output folder (must exist)")
      ->required()
      ->check(CLI::ExistingDirectory);
  add_common(joint, c);
  return joint;
}

void run_joint(JointOptions o, const Common& c) {
  const ident::SimulationTruth truth = ident::simulation_truth(c.pack_path);
  const models::JointId j = models::parse_joint_id(o.joint_name);
  const int idx = static_cast<int>(j);
  if (o.offset < 0) o.offset = ident::default_bench_offset_A(j);
  ident::BenchTestSpec spec;
  spec.name = o.name;
  spec.mapping = {1.0, o.offset};
  spec.duration_s = o.duration;
  spec.initial_angle_deg = o.initial_angle;
  if (o.signal == "square")
    spec.command = std::make_shared<ident::RandomSquarePulses>(
        o.offset, o.amplitude, o.min_width, o.max_width,
        ident::derive_seed(c.seed, o.name + "/pulses"), o.initial_angle, o.guard);
  else
    spec.command =
        std::make_shared<ident::SineSweep>(o.offset, o.amplitude, o.f0, o.f1, o.duration);
  write_test(o.out_dir, ident::simulate_bench_test(truth.params.joint[idx].motor, spec, c.meas,
                                                   ident::derive_seed(c.seed, o.name)));
}

// arm: one two-joint test of the assembled arm.
struct ArmOptions {
  std::string shape = "square", name, out_dir;
  std::vector<double> shoulder_levels{-0.226, 1.695}, elbow_levels{-0.497, 0.550};
  std::vector<double> trim_gain{0.05, 0.02}, trim_max{0.5, 0.2};
  double shoulder_freq = 0.5, elbow_freq = 1.0, shoulder0 = 40.0, elbow0 = 50.0, duration = 60.0;
};

CLI::App* add_arm(CLI::App& app, ArmOptions& o, Common& c) {
  auto* arm = app.add_subcommand(
      "arm", "One two-joint test of the assembled arm (motor1 elbow, motor2 shoulder)");
  arm->add_option("--shape", o.shape, "square or sine")
      ->check(CLI::IsMember({"square", "sine"}))
      ->capture_default_str();
  arm->add_option("--shoulder-levels", o.shoulder_levels, "Shoulder current low high [A]")
      ->expected(2)
      ->capture_default_str();
  arm->add_option("--elbow-levels", o.elbow_levels, "Elbow current low high [A]")
      ->expected(2)
      ->capture_default_str();
  arm->add_option("--shoulder-freq", o.shoulder_freq, "Shoulder frequency [Hz]")
      ->capture_default_str();
  arm->add_option("--elbow-freq", o.elbow_freq, "Elbow frequency [Hz]")->capture_default_str();
  arm->add_option("--shoulder-angle", o.shoulder0, "Initial shoulder angle [deg]")
      ->capture_default_str();
  arm->add_option("--elbow-angle", o.elbow0, "Initial elbow angle [deg]")->capture_default_str();
  arm->add_option(
         "--trim-gain", o.trim_gain,
         "Shoulder and elbow trim gain toward the initial angle [A/deg] (0: plain open-loop waves)")
      ->expected(2)
      ->capture_default_str();
  arm->add_option("--trim-max", o.trim_max, "Shoulder and elbow trim limit [A]")
      ->expected(2)
      ->capture_default_str();
  arm->add_option("--duration", o.duration, "Length of the test [s]")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  arm->add_option("--name", o.name, "Test name")->required();
  arm->add_option("--out", o.out_dir, "Output folder (must exist)")
      ->required()
      ->check(CLI::ExistingDirectory);
  add_common(arm, c);
  return arm;
}

void run_arm_test(const ArmOptions& o, const Common& c) {
  const ident::SimulationTruth truth = ident::simulation_truth(c.pack_path);
  using Shape = ident::TwoLevelWave::Shape;
  const Shape s = o.shape == "square" ? Shape::square : Shape::sine;
  ident::ArmTestSpec spec;
  spec.name = o.name;
  spec.duration_s = o.duration;
  spec.shoulder_command = std::make_shared<ident::TwoLevelWave>(
      s, o.shoulder_freq, o.shoulder_levels[0], o.shoulder_levels[1],
      ident::TwoLevelWave::Trim{o.shoulder0, o.trim_gain[0], o.trim_max[0]});
  spec.elbow_command = std::make_shared<ident::TwoLevelWave>(
      s, o.elbow_freq, o.elbow_levels[0], o.elbow_levels[1],
      ident::TwoLevelWave::Trim{o.elbow0, o.trim_gain[1], o.trim_max[1]});
  spec.initial_angle_deg[0] = o.shoulder0;
  spec.initial_angle_deg[1] = o.elbow0;
  write_test(o.out_dir, ident::simulate_arm_test(truth.params.model(), spec, c.meas,
                                                 ident::derive_seed(c.seed, o.name)));
}

// session: a muscle-calibration session of a simulated wearer.
struct SessionOptions {
  std::string out, pack, wearer = "bundled", model = "4-muscle", protocol = "bundled";
  bool true_offsets = false;
};

CLI::App* add_session(CLI::App& app, SessionOptions& o, Common& c) {
  auto* session = app.add_subcommand("session",
                                     "A muscle-calibration session: Kin-Com exports, both Myo "
                                     "bands' EMG and IMU, the manifest and "
                                     "the truth pack (the bundled wearer's exercises)");
  session->add_option("--out", o.out, "Output folder (created)")->required();
  std::vector<std::string> known_wearers = {"bundled", "second"};
  std::string held_out_recipes;  // "0.88 x, 45 deg/s; ...", from the recipes themselves
  for (const std::string& h : ident::held_out_wearer_names()) {
    known_wearers.push_back(h);
    const ident::HeldOutWearer w = ident::held_out_wearer(h);
    char recipe[64];
    std::snprintf(recipe, sizeof recipe, "%s%.2f x, %.0f deg/s",
                  held_out_recipes.empty() ? "" : "; ", w.body_scale, w.speed_deg_s);
    held_out_recipes += recipe;
  }
  session
      ->add_option("--muscle-pack", o.pack,
                   "Muscle pack to simulate (instead of --wearer and --model)")
      ->check(CLI::ExistingFile);
  session
      ->add_option("--wearer", o.wearer,
                   "Built-in truth: the bundled wearer, a second one with other parameters, or "
                   "one of the held-out wearers (other body size, EMG and force noise, Kin-Com "
                   "speed: " +
                       held_out_recipes + ")")
      ->check(CLI::IsMember(known_wearers))
      ->capture_default_str();
  session
      ->add_option("--model", o.model,
                   "Which model generates the torque: 4-muscle, or 2-muscle (biceps and triceps)")
      ->check(CLI::IsMember({"2-muscle", "4-muscle"}))
      ->capture_default_str();
  session
      ->add_option("--protocol", o.protocol,
                   "bundled: 1+1 fit, 1+1 validation exercises; thesis: appendix B, 3+3 and 2+2")
      ->check(CLI::IsMember({"bundled", "thesis"}))
      ->capture_default_str();
  session->add_flag("--true-offsets", o.true_offsets,
                    "Write the true Kin-Com offsets into the manifest (no alignment error)");
  session->add_option("--seed", c.seed, "Random seed")->capture_default_str();
  return session;
}

void run_session(const SessionOptions& o, const Common& c) {
  runtime::MuscleRuntimeConfig truth =
      o.wearer == "second" ? ident::second_wearer_truth() : ident::bundled_wearer_truth();
  std::vector<ident::SessionExerciseSpec> exercises = o.protocol == "thesis"
                                                          ? ident::thesis_protocol_exercises()
                                                          : ident::bundled_wearer_exercises();
  ident::SessionNoise noise;
  if (o.wearer.rfind("held-out-", 0) == 0) {
    const ident::HeldOutWearer w = ident::held_out_wearer(o.wearer);
    truth = w.truth;
    exercises = ident::at_speed(exercises, w.speed_deg_s);
    noise = w.noise;
  }
  if (o.model == "2-muscle") truth = ident::two_muscle_truth(truth);
  if (!o.pack.empty())
    truth =
        *runtime::load_muscle_pack(ident::read_pack_file(o.pack), o.pack, runtime::offline_study());
  fs::create_directories(o.out);
  ident::check_folder_writable(o.out);
  const ident::SyntheticSession s = ident::simulate_session(truth, exercises, c.seed, "S-SYN",
                                                            o.true_offsets, std::nullopt, noise);
  for (const auto& [name, text] : s.files)
    ident::write_file_atomically((fs::path(o.out) / name).string(), text);
  ident::write_file_atomically((fs::path(o.out) / "truth.pack.json").string(),
                               s.truth_pack.dump(2) + "\n");
  std::cout << "wrote " << s.files.size() + 1 << " files into " << o.out << "\n";
}

// board: the ESCON logger board on a pseudo-terminal (docs/reference/arm-link.md).
struct BoardOptions {
  std::string link_config, command_log, state_log, pacing = "answer";
  double boot = 1.0;
  bool pty = false;
  double mismatch = 0, mass_scale = 1, load = 0, duration = 0, noise = 0.3, silence = -1,
         garbage = -1, dead_at = -1;
  int dead_channel = 0;
  std::vector<double> initial{0.2, 0.3};
};

CLI::App* add_board(CLI::App& app, BoardOptions& o, Common& c) {
  auto* board = app.add_subcommand(
      "board",
      "The lab's ESCON logger board, simulated: opens a pseudo-terminal, prints its path on the "
      "first line of stdout, and plays the board's side of the serial link against the SUNDIALS "
      "arm plant with the drivers' current lag and 5 Hz velocity filter. By default as the lab's "
      "firmware does (--pacing answer): a reset when the client opens (flushes) the port, a "
      "'Scheduler running' line after --boot-s, no measurement before the first command, then "
      "one sample per command, the enable digits applied to the drivers, no check of the digits, "
      "no watchdog. The commands' form (10 or 8 digits) is the link configuration's firmware. "
      "The arm is held at its initial posture until the first non-zero current command. Runs "
      "until SIGINT/SIGTERM or --duration; fault times count from the first applied command.");
  board->add_flag("--pty", o.pty, "Serve on a pseudo-terminal (the only transport)")->required();
  add_common(board, c);
  board->add_option("--mismatch", o.mismatch,
                    "True dynamics x (1 + F) against the pack: masses, inertias, friction");
  board->add_option("--mass-scale", o.mass_scale, "True link masses and inertias x S");
  board->add_option("--load-kg", o.load, "A point mass at the hand [kg]");
  board->add_option("--initial", o.initial, "Initial shoulder and elbow angles [rad]")
      ->expected(2)
      ->capture_default_str();
  board->add_option("--noise", o.noise, "ADC noise before rounding [counts, std. dev.]")
      ->capture_default_str();
  board
      ->add_option("--pacing", o.pacing,
                   "answer: as the lab's firmware (measures only once commanded, one sample per "
                   "command); timer: the idealised board (a sample every 10 ms from the start, "
                   "commands applied as they arrive), for comparison")
      ->check(CLI::IsMember({"answer", "timer"}))
      ->capture_default_str();
  board->add_option("--boot-s", o.boot, "From a reset to the banner [s] (pacing answer)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  board->add_option("--silence-at", o.silence,
                    "Stop sending measurements S s in (commands are still read)");
  board->add_option("--garbage-at", o.garbage, "Send lines that are no block from S s in");
  board->add_option("--dead-channel", o.dead_channel, "Channel (1 or 2) that goes dead")
      ->check(CLI::Range(1, 2));
  board->add_option("--dead-at", o.dead_at, "When the dead channel stops [s]");
  board->add_option("--duration", o.duration, "Stop after S s (default: until a signal)");
  board
      ->add_option("--link-config", o.link_config,
                   "Wiring merged over configs/arm-link.json (as axo-arm's)")
      ->check(CLI::ExistingFile);
  board->add_option(
      "--command-log", o.command_log,
      "CSV of every command received: t_s,command,shoulder_A,elbow_A,shoulder_on,"
      "elbow_on,applied (0: lost while the board booted),monotonic_s (CLOCK_MONOTONIC)");
  board->add_option("--state-log", o.state_log, "CSV of the true arm state every tick");
  return board;
}

void run_board(const BoardOptions& o, const Common& c) {
  const ident::SimulationTruth truth = ident::simulation_truth(c.pack_path);
  ident::EsconBoardOptions b;
  b.truth =
      ident::with_mass_scale(ident::with_mismatch(truth.params.model(), o.mismatch), o.mass_scale);
  b.truth.links = ident::with_hand_load(b.truth.links, o.load);
  b.initial.theta_rad = {o.initial[0], o.initial[1]};
  b.plant.current_lag_s = c.meas.driver_current_lag_s;
  nlohmann::json patch = nlohmann::json::object();
  if (!o.link_config.empty()) patch = arm::read_json_file(o.link_config);
  b.wiring = arm::arm_link_config_with_patch(
      patch, o.link_config.empty() ? "configs/arm-link.json" : o.link_config);
  b.pacing = o.pacing == "timer" ? ident::BoardPacing::timer : ident::BoardPacing::answer;
  b.boot_s = o.boot;
  b.duration_s = o.duration;
  b.noise_steps = o.noise;
  b.seed = c.seed;
  b.silence_at_s = o.silence;
  b.garbage_at_s = o.garbage;
  b.dead_channel = o.dead_channel;
  b.dead_channel_at_s = o.dead_at;
  b.command_log = o.command_log;
  b.state_log = o.state_log;
  ident::EsconBoardEmulator emu(b);
  std::signal(SIGINT, on_board_signal);
  std::signal(SIGTERM, on_board_signal);
  std::cout << emu.device() << std::endl;
  const ident::EsconBoardSummary sum = emu.run(g_board_stop);
  std::fprintf(stderr,
               "axo-simulate board: %ld commands (%ld malformed, %ld lost), %ld samples, "
               "%ld resets; max current %.3f A shoulder, %.3f A elbow; last command %.3f A, "
               "%.3f A, drivers %s/%s; final angles %.4f, %.4f rad\n",
               sum.commands, sum.bad_commands, sum.lost_commands, sum.blocks, sum.resets,
               sum.max_abs_current_A[0], sum.max_abs_current_A[1], sum.last_current_A[0],
               sum.last_current_A[1], sum.last_on[0] ? "enabled" : "disabled",
               sum.last_on[1] ? "enabled" : "disabled", sum.final_state.theta_rad[0],
               sum.final_state.theta_rad[1]);
}

// trajectory: a bang-bang-jerk trajectory file for axo-arm --trajectory.
struct TrajectoryOptions {
  std::string out;
  std::vector<double> shoulder{0.2, 0.6}, elbow{0.3, 1.3};
  double duration = 3.0, rate = 100.0;
};

CLI::App* add_trajectory(CLI::App& app, TrajectoryOptions& o) {
  auto* traj = app.add_subcommand(
      "trajectory",
      "A trajectory file (time_s,shoulder_rad,elbow_rad) for axo-arm --trajectory: the thesis's "
      "bang-bang-jerk test trajectory (docs/reference/model.md#the-on-arm-controller) from start "
      "to end angles");
  traj->add_option("--shoulder", o.shoulder, "Start and end [rad]")
      ->expected(2)
      ->capture_default_str();
  traj->add_option("--elbow", o.elbow, "Start and end [rad]")->expected(2)->capture_default_str();
  traj->add_option("--duration", o.duration, "Seconds")->capture_default_str();
  traj->add_option("--rate", o.rate, "Waypoints per second")->capture_default_str();
  traj->add_option("--out", o.out, "Output file")->required();
  return traj;
}

void run_trajectory(const TrajectoryOptions& o) {
  const std::string text = arm::bang_bang_jerk_trajectory_text(
      {o.shoulder[0], o.shoulder[1]}, {o.elbow[0], o.elbow[1]}, o.duration, o.rate);
  const long n = std::lround(o.duration * o.rate);
  ident::write_file_atomically(o.out, text);
  std::cout << "wrote " << o.out << " (" << n + 1 << " waypoints)\n";
}

// emg-replay: a recorded session's EMG streamed as a Myo bridge would, for axo-arm --emg.
struct ReplayOptions {
  std::vector<std::string> files;
  double speed = 1.0, skip = 0.0;
};

CLI::App* add_replay(CLI::App& app, ReplayOptions& o) {
  auto* replay = app.add_subcommand(
      "emg-replay",
      "Streams recorded Myo EMG logs (time,pod1..pod8 CSV) to stdout at the pace of their "
      "timestamps, as band-prefixed rows (band,time,pod1..pod8), for axo-arm --emg -: the first "
      "file is band 0, the second band 1");
  replay->add_option("--emg", o.files, "EMG log(s), one per band")
      ->required()
      ->check(CLI::ExistingFile);
  replay->add_option("--speed", o.speed, "Playback speed (1 = real time)")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  replay->add_option("--skip", o.skip, "Seconds of the recording to skip")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  return replay;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "axo-simulate: writes synthetic AXO-arm lab logs (docs/reference/formats.md#motor-logs) from "
      "a parameter pack or from the reference values of docs/reference/model.md#reference-values, "
      "with the real logger's measurement effects (jittered 10 ms clock, ADC quantisation, noise, "
      "driver current lag, 5 Hz velocity filter, an unconnected second channel on the bench). "
      "Seeded and deterministic."};
  app.require_subcommand(1);
  Common common;
  DatasetOptions dataset_options;
  JointOptions joint_options;
  ArmOptions arm_options;
  SessionOptions session_options;
  BoardOptions board_options;
  TrajectoryOptions trajectory_options;
  ReplayOptions replay_options;
  CLI::App* dataset = add_dataset(app, dataset_options, common);
  CLI::App* joint = add_joint(app, joint_options, common);
  CLI::App* arm = add_arm(app, arm_options, common);
  CLI::App* session = add_session(app, session_options, common);
  CLI::App* board = add_board(app, board_options, common);
  CLI::App* traj = add_trajectory(app, trajectory_options);
  CLI::App* replay = add_replay(app, replay_options);
  app.footer(cli::exit_codes_footer());
  cli::add_version_flag(app, "axo-simulate");
  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  try {
    if (replay->parsed())
      ident::replay_emg(replay_options.files, replay_options.speed, replay_options.skip, stdout);
    else if (traj->parsed())
      run_trajectory(trajectory_options);
    else if (board->parsed()) {
      // A dead channel needs both its number and its time: one alone does nothing.
      if ((board->count("--dead-channel") > 0) != (board->count("--dead-at") > 0))
        std::cerr << "axo-simulate: warning: "
                  << (board->count("--dead-channel") ? "--dead-channel without --dead-at"
                                                     : "--dead-at without --dead-channel")
                  << " has no effect (both name the dead channel)\n";
      run_board(board_options, common);
    } else if (session->parsed())
      run_session(session_options, common);
    else if (dataset->parsed())
      run_dataset(dataset_options, common, argc, argv);
    else if (joint->parsed())
      run_joint(joint_options, common);
    else if (arm->parsed())
      run_arm_test(arm_options, common);
  } catch (const ident::Interrupted&) {
    std::cerr << "axo-simulate: interrupted; the files written before it are whole, the rest "
                 "missing\n";
    return cli::kInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "axo-simulate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
