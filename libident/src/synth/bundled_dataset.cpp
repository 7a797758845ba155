#include "axo/ident/synth/bundled_dataset.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "axo/models/pack/pack_envelope.hpp"
#include "axo/models/reference_values.hpp"

namespace axo::ident {

namespace fs = std::filesystem;
using models::JointId;

models::ArmParameters reference_truth() {
  models::ArmParameters p;
  for (JointId j : {JointId::shoulder, JointId::elbow}) {
    const auto motor = models::reference::joint_motor(j);
    const double k_f = motor.friction.coulomb_Nm / models::reference::friction_current(j).gamma_A;
    p.joint[static_cast<int>(j)] = models::joint_parameters_from_dynamics(j, motor, k_f);
  }
  p.links = models::reference::arm_links();
  return p;
}

namespace {

std::string name_amp(const char* kind, double amplitude) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_60_%g", kind, amplitude);
  return buf;
}

void add_bench(std::vector<DatasetEntry>& plan, JointId joint, const char* role, const char* kind,
               double amplitude, std::uint64_t seed) {
  // Thesis Table 6.1 and the authors' notes: elbow offset 0.4 A, pulses up to 0.5 s, sweeps
  // 1..10 Hz; shoulder offset 1.0 A, sweeps 1..5 Hz (the thesis's 0.02 Hz start would swing the
  // bench joint several turns in its first half period; below 1 Hz it swings beyond 150 deg) and
  // pulses up to 0.6 s, not the thesis's 1 s (1 s at 1.5 A swings the joint through 250 deg; the
  // real rs_60_0.5 ran its angle sensor out of range).
  const bool elbow = joint == JointId::elbow;
  const double offset = elbow ? 0.4 : 1.0;
  DatasetEntry e;
  e.folder = elbow ? "elbow" : "shoulder";
  e.role = role;
  e.bench.name = name_amp(kind, amplitude);
  e.bench.mapping = {1.0, offset};
  e.bench.duration_s = 60.0;
  e.bench.initial_angle_deg = elbow ? 75.0 : 90.0;
  if (std::string(kind) == "rs")
    e.bench.command = std::make_shared<RandomSquarePulses>(
        offset, amplitude, 0.05, elbow ? 0.5 : 0.6,
        derive_seed(seed, e.folder + "/" + e.bench.name + "/pulses"), e.bench.initial_angle_deg,
        30.0);
  else
    e.bench.command = std::make_shared<SineSweep>(offset, amplitude, 1.0, elbow ? 10.0 : 5.0, 60.0);
  plan.push_back(std::move(e));
}

}  // namespace

std::vector<DatasetEntry> bundled_dataset_plan(const models::ArmParameters& truth,
                                               std::uint64_t seed) {
  std::vector<DatasetEntry> plan;
  for (double a : {0.1, 0.2, 0.3}) add_bench(plan, JointId::elbow, "fit", "rs", a, seed);
  for (double a : {0.2, 0.3}) add_bench(plan, JointId::elbow, "fit", "sw", a, seed);
  add_bench(plan, JointId::elbow, "validate", "rs", 0.15, seed);
  add_bench(plan, JointId::elbow, "validate", "sw", 0.25, seed);
  for (double a : {0.1, 0.3, 0.5}) add_bench(plan, JointId::shoulder, "fit", "rs", a, seed);
  for (double a : {0.3, 0.5}) add_bench(plan, JointId::shoulder, "fit", "sw", a, seed);
  add_bench(plan, JointId::shoulder, "validate", "rs", 0.2, seed);
  add_bench(plan, JointId::shoulder, "validate", "sw", 0.4, seed);

  // Two joints, thesis Table 7.1 (joint torques N k_t i): square 0.5 Hz shoulder -0.8..6 N m,
  // 1 Hz elbow -1.9..2.1 N m; sinusoid 0.25 Hz shoulder -2.3..6 N m, 1 Hz elbow -2.4..2.6 N m.
  auto amps = [&](int j, double tau_Nm) {
    const auto& m = truth.joint[j].motor;
    return tau_Nm / (m.gear_ratio * m.torque_constant_Nm_per_A);
  };
  using Shape = TwoLevelWave::Shape;
  struct ArmRun {
    const char* name;
    const char* role;
    Shape shape;
    double duration;
  };
  for (const ArmRun& r : {ArmRun{"both_square", "fit", Shape::square, 30.0},
                          ArmRun{"both_sine", "fit", Shape::sine, 30.0},
                          ArmRun{"both_square_2", "validate", Shape::square, 15.0},
                          ArmRun{"both_sine_2", "validate", Shape::sine, 15.0}}) {
    DatasetEntry e;
    e.folder = "both";
    e.role = r.role;
    e.arm.name = r.name;
    e.arm.duration_s = r.duration;
    const bool sq = r.shape == Shape::square;
    e.arm.initial_angle_deg[0] = std::string(r.name).back() == '2' ? 50.0 : 40.0;
    e.arm.initial_angle_deg[1] = 50.0;
    // The slow trim stands in for the experimenters' hand-tuned asymmetry (thesis 7.1.1).
    e.arm.shoulder_command = std::make_shared<TwoLevelWave>(
        r.shape, sq ? 0.5 : 0.25, amps(0, sq ? -0.8 : -2.3), amps(0, 6.0),
        WaveTrim{e.arm.initial_angle_deg[0], 0.05, 0.5});
    e.arm.elbow_command = std::make_shared<TwoLevelWave>(
        r.shape, 1.0, amps(1, sq ? -1.9 : -2.4), amps(1, sq ? 2.1 : 2.6),
        WaveTrim{e.arm.initial_angle_deg[1], 0.02, 0.2});
    plan.push_back(std::move(e));
  }
  return plan;
}

std::vector<std::string> write_bundled_dataset(const std::string& folder,
                                               const models::ArmParameters& truth,
                                               const DatasetWriteOptions& options) {
  const auto plan = bundled_dataset_plan(truth, options.seed);
  std::vector<std::string> written;
  std::string table;
  for (const DatasetEntry& e : plan) {
    fs::create_directories(fs::path(folder) / e.folder);
    const bool arm = e.folder == "both";
    const std::string name = arm ? e.arm.name : e.bench.name;
    const std::uint64_t seed = derive_seed(options.seed, e.folder + "/" + name);
    const SyntheticTest t =
        arm ? simulate_arm_test(truth.model(), e.arm, options.measurement, seed)
            : simulate_bench_test(truth.joint[e.folder == "elbow" ? 1 : 0].motor, e.bench,
                                  options.measurement, seed);
    // Joint ranges of docs/reference/model.md#conventions (elbow 0..150, shoulder -60..180 deg): a
    // test that leaves them would have hit an end stop on the real arm.
    const double lo[2] = {arm ? 0.0 : (e.folder == "elbow" ? 0.0 : -60.0), -60.0};
    const double hi[2] = {arm ? 150.0 : (e.folder == "elbow" ? 150.0 : 180.0), 180.0};
    for (int c = 0; c < (arm ? 2 : 1); ++c)
      if (t.angle_min_deg[c] < lo[c] || t.angle_max_deg[c] > hi[c]) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s/%s: motor%d's joint leaves its range (%.1f..%.1f deg)",
                      e.folder.c_str(), name.c_str(), c + 1, t.angle_min_deg[c],
                      t.angle_max_deg[c]);
        throw std::runtime_error(buf);
      }
    for (const auto& [prefix, text] :
         {std::pair{"motor1_", &t.motor1_log}, std::pair{"motor2_", &t.motor2_log},
          std::pair{"input_", &t.input_log}}) {
      const std::string rel = e.folder + "/" + prefix + name + ".log";
      write_file_atomically((fs::path(folder) / rel).string(), *text);
      written.push_back(rel);
      if (options.progress) options.progress(rel);
    }
    char row[400];
    std::snprintf(
        row, sizeof row, "| `%s/%s` | %s | %s | %.1f..%.1f deg%s |\n", e.folder.c_str(),
        name.c_str(), e.role.c_str(), t.description.c_str(), t.angle_min_deg[0], t.angle_max_deg[0],
        arm ? (" elbow; " + std::to_string(static_cast<int>(std::round(t.angle_min_deg[1]))) +
               ".." + std::to_string(static_cast<int>(std::round(t.angle_max_deg[1]))) +
               " deg shoulder")
                  .c_str()
            : "");
    table += row;
  }

  // The wearer: a muscle-calibration session (Kin-Com, two Myo bands) with known muscles.
  {
    const SyntheticSession session = simulate_session(
        bundled_wearer_truth(), bundled_wearer_exercises(), derive_seed(options.seed, "wearer"),
        "S-SYN", false, Provenance{"axo-simulate", options.command, options.created, {}});
    fs::create_directories(fs::path(folder) / "wearer");
    for (const auto& [name, text] : session.files) {
      write_file_atomically((fs::path(folder) / "wearer" / name).string(), text);
      written.push_back("wearer/" + name);
      if (options.progress) options.progress("wearer/" + name);
    }
    write_file_atomically((fs::path(folder) / "wearer/truth.pack.json").string(),
                          session.truth_pack.dump(2) + "\n");
    written.push_back("wearer/truth.pack.json");
  }

  models::PackEnvelope envelope =
      pack_envelope({"axo-simulate", options.command, options.created, {}}, models::PackKind::arm);
  if (!options.truth_sha256.empty())
    envelope.inputs.push_back({options.truth_source, options.truth_sha256});
  const nlohmann::json pack = {{"parameters", models::to_json(truth)},
                               {"notes",
                                {"ground truth of the synthetic dataset: " + options.truth_source,
                                 "k_f, beta, gamma are not separately identifiable; the truth "
                                 "uses k_f = tau_c / gamma"}}};
  write_file_atomically((fs::path(folder) / "truth.pack.json").string(),
                        models::seal(envelope, pack).dump(2) + "\n");
  written.push_back("truth.pack.json");

  const std::string readme =
      "# Synthetic AXO-arm identification logs\n\n"
      "Generated by `axo-simulate dataset` (seed " +
      std::to_string(options.seed) + ") from the parameters in `truth.pack.json` (" +
      options.truth_source +
      "). Do not edit by hand: `tests/dataset_test` regenerates this folder and "
      "compares it byte for byte.\n\n"
      "Same layout and formats as the real thesis logs (docs/reference/formats.md#motor-logs): one "
      "folder per "
      "setup; per test `motor1_<test>.log`, `motor2_<test>.log`, `input_<test>.log`. On the bench "
      "(`elbow/`, `shoulder/`) the tested joint is motor1 and motor2 is an unconnected input; in "
      "`both/` motor1 is the elbow and motor2 the shoulder. Angles are in degrees everywhere.\n\n"
      "Measurement effects: 10 ms clock with the real jitter and an idle first row, ADC "
      "quantisation (angle 0.296 deg, velocity 0.614 rad/s with zero at ADC 509, current "
      "0.005865 A), noise, the driver's 36 ms current lag and 5 Hz velocity filter.\n\n"
      "Current mapping (PWM 25..230): elbow G = 1 A, offset 0.4 A; shoulder G = 1 A, offset 1.0 A; "
      "in `both/` motor1 (elbow) G = 1 A and motor2 (shoulder) G = 3 A, no offset.\n\n"
      "| test | role | command | true angle range |\n|---|---|---|---|\n" +
      table +
      "\n`wearer/`: a muscle-calibration session (docs/reference/formats.md#myo-emg-and-imu-logs): "
      "`session.json`, "
      "per "
      "exercise a Kin-Com export and the EMG and IMU logs of both Myo bands, and "
      "`truth.pack.json`, "
      "the muscle pack behind them (the thesis's 4-muscle values, "
      "docs/reference/model.md#reference-values; its "
      "`alignment_truth` gives each Kin-Com start on the Myo clock). The manifest leaves "
      "`offset_s` "
      "null: finding it is the alignment's job. Exercises: flexion-1, extension-1 (fit), "
      "flexion-2, "
      "extension-2 (validate), isokinetic at 60 deg/s.\n";
  write_file_atomically((fs::path(folder) / "README.md").string(), readme);
  written.push_back("README.md");
  return written;
}

SimulationTruth simulation_truth(const std::string& pack_path) {
  SimulationTruth t;
  if (pack_path.empty()) {
    t.params = reference_truth();
    t.source = kReferenceValuesSource;
    return t;
  }
  const nlohmann::json pack = read_pack_file(pack_path);
  const models::PackKind kind = pack_kind(pack);
  if (kind == models::PackKind::muscle)
    throw InputError(pack_path, 0,
                     "field 'kind': axo-simulate needs an arm or joint-motor pack, not '" +
                         std::string(models::to_string(kind)) + "'");
  reading_pack_file(pack_path, [&] {
    if (kind == models::PackKind::arm) {
      t.params = models::arm_parameters_from_json(models::pack_parameters(pack));
    } else {
      t.params = reference_truth();
      const auto j = models::joint_parameters_from_json(models::pack_parameters(pack));
      t.params.joint[static_cast<int>(j.joint)] = j;
    }
  });
  t.source = pack_path;
  t.sha256 = file_sha256(pack_path);
  return t;
}

}  // namespace axo::ident
