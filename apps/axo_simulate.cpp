// axo-simulate: synthetic lab logs from a parameter pack or the reference values.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "axo/ident/atomic_file.hpp"
#include "axo/ident/bundled_dataset.hpp"
#include "axo/ident/input_error.hpp"
#include "axo/ident/provenance.hpp"
#include "axo/ident/random_stream.hpp"
#include "axo/ident/synthetic_lab.hpp"
#include "axo/ident/synthetic_session.hpp"
#include "axo/models/pack_parameters.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace fs = std::filesystem;
using namespace axo;

namespace {

struct Truth {
  models::ArmParameters params;
  std::string source;
  std::string sha256;
};

Truth load_truth(const std::string& pack_path) {
  Truth t;
  if (pack_path.empty()) {
    t.params = ident::reference_truth();
    t.source = "reference values (MODEL.md section 9)";
    return t;
  }
  const nlohmann::json pack = ident::read_pack_file(pack_path);
  const std::string kind = pack.value("kind", "");
  try {
    if (kind == "arm") {
      t.params = models::arm_parameters_from_json(pack.at("parameters"));
    } else if (kind == "joint-motor") {
      t.params = ident::reference_truth();
      const auto j = models::joint_parameters_from_json(pack.at("parameters"));
      t.params.joint[static_cast<int>(j.joint)] = j;
    } else {
      throw ident::InputError(
          pack_path, 0,
          "field 'kind': axo-simulate needs an arm or joint-motor pack, not '" + kind + "'");
    }
  } catch (const models::FieldError& e) {
    throw ident::InputError(pack_path, 0, "field '" + e.field() + "': " + e.problem());
  }
  t.source = pack_path;
  t.sha256 = ident::file_sha256(pack_path);
  return t;
}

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "axo-simulate: writes synthetic AXO-arm lab logs (FORMATS.md section 1) from a parameter "
      "pack "
      "or from the reference values of MODEL.md section 9, with the real logger's measurement "
      "effects (jittered 10 ms clock, ADC quantisation, noise, driver current lag, 5 Hz velocity "
      "filter, an unconnected second channel on the bench). Seeded and deterministic."};
  app.require_subcommand(1);
  std::string pack_path;
  std::uint64_t seed = ident::kBundledDatasetSeed;
  ident::MeasurementModel meas;
  auto common = [&](CLI::App* sub) {
    sub->add_option(
           "--pack", pack_path,
           "Ground-truth parameter pack (arm or joint-motor); default: MODEL.md section 9 values")
        ->check(CLI::ExistingFile);
    sub->add_option("--seed", seed, "Random seed (clock jitter, noise, pulse widths)")
        ->capture_default_str();
    sub->add_option("--current-noise", meas.current_noise_steps,
                    "Current noise std. dev. [ADC steps]")
        ->capture_default_str();
    sub->add_option("--velocity-noise", meas.velocity_noise_steps,
                    "Velocity noise std. dev. [ADC steps]")
        ->capture_default_str();
    sub->add_option("--angle-noise", meas.angle_noise_steps, "Angle noise std. dev. [ADC steps]")
        ->capture_default_str();
    sub->add_option("--current-lag", meas.driver_current_lag_s,
                    "Driver current lag time constant [s]")
        ->capture_default_str();
  };

  std::string dataset_out;
  auto* dataset = app.add_subcommand(
      "dataset", "Write the whole bundled dataset (thesis Tables 6.1 and 7.1) into a folder");
  dataset->add_option("--out", dataset_out, "Output folder (created)")->required();
  common(dataset);

  std::string joint_name = "elbow", signal = "square", name, out_dir;
  double offset = -1, amplitude = 0.1, min_width = 0.05, max_width = 0.5, f0 = 1.0, f1 = 10.0,
         duration = 60.0, initial_angle = 90.0, guard = 30.0;
  auto* joint = app.add_subcommand(
      "joint", "One single-joint bench test (tested joint on motor1, motor2 unconnected)");
  joint->add_option("--joint", joint_name, "shoulder or elbow")
      ->check(CLI::IsMember({"shoulder", "elbow"}))
      ->capture_default_str();
  joint
      ->add_option("--signal", signal, "square (random-period pulses) or sweep (linear sine sweep)")
      ->check(CLI::IsMember({"square", "sweep"}))
      ->capture_default_str();
  joint->add_option("--offset", offset,
                    "Current offset added to the magnitude [A] (default: 0.4 elbow, 1.0 shoulder, "
                    "as the thesis)");
  joint->add_option("--amplitude", amplitude, "Amplitude above the offset [A]")
      ->capture_default_str();
  joint->add_option("--min-width", min_width, "Shortest pulse [s] (square)")->capture_default_str();
  joint->add_option("--max-width", max_width, "Longest pulse [s] (square)")->capture_default_str();
  joint->add_option("--f0", f0, "Sweep start frequency [Hz]")->capture_default_str();
  joint->add_option("--f1", f1, "Sweep end frequency [Hz]")->capture_default_str();
  joint->add_option("--duration", duration, "Length of the test [s]")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  joint->add_option("--initial-angle", initial_angle, "Joint angle at the start [deg]")
      ->capture_default_str();
  joint
      ->add_option(
          "--guard", guard,
          "Square pulses: beyond this many degrees from the start, the next pulse turns back")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  joint
      ->add_option("--name", name,
                   "Test name: files motor1_NAME.log, motor2_NAME.log, input_NAME.log")
      ->required();
  joint->add_option("--out", out_dir, "Output folder (must exist)")
      ->required()
      ->check(CLI::ExistingDirectory);
  common(joint);

  std::string shape = "square";
  std::vector<double> shoulder_levels{-0.226, 1.695}, elbow_levels{-0.497, 0.550};
  std::vector<double> trim_gain{0.05, 0.02}, trim_max{0.5, 0.2};
  double shoulder_freq = 0.5, elbow_freq = 1.0, shoulder0 = 40.0, elbow0 = 50.0;
  auto* arm = app.add_subcommand(
      "arm", "One two-joint test of the assembled arm (motor1 elbow, motor2 shoulder)");
  arm->add_option("--shape", shape, "square or sine")
      ->check(CLI::IsMember({"square", "sine"}))
      ->capture_default_str();
  arm->add_option("--shoulder-levels", shoulder_levels, "Shoulder current low high [A]")
      ->expected(2)
      ->capture_default_str();
  arm->add_option("--elbow-levels", elbow_levels, "Elbow current low high [A]")
      ->expected(2)
      ->capture_default_str();
  arm->add_option("--shoulder-freq", shoulder_freq, "Shoulder frequency [Hz]")
      ->capture_default_str();
  arm->add_option("--elbow-freq", elbow_freq, "Elbow frequency [Hz]")->capture_default_str();
  arm->add_option("--shoulder-angle", shoulder0, "Initial shoulder angle [deg]")
      ->capture_default_str();
  arm->add_option("--elbow-angle", elbow0, "Initial elbow angle [deg]")->capture_default_str();
  arm->add_option(
         "--trim-gain", trim_gain,
         "Shoulder and elbow trim gain toward the initial angle [A/deg] (0: plain open-loop waves)")
      ->expected(2)
      ->capture_default_str();
  arm->add_option("--trim-max", trim_max, "Shoulder and elbow trim limit [A]")
      ->expected(2)
      ->capture_default_str();
  arm->add_option("--duration", duration, "Length of the test [s]")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  arm->add_option("--name", name, "Test name")->required();
  arm->add_option("--out", out_dir, "Output folder (must exist)")
      ->required()
      ->check(CLI::ExistingDirectory);
  common(arm);

  std::string session_out, session_pack, session_wearer = "bundled", session_model = "4-muscle",
                                         session_protocol = "bundled";
  auto* session = app.add_subcommand("session",
                                     "A muscle-calibration session: Kin-Com exports, both Myo "
                                     "bands' EMG and IMU, the manifest and "
                                     "the truth pack (the bundled wearer's exercises)");
  session->add_option("--out", session_out, "Output folder (created)")->required();
  session
      ->add_option("--muscle-pack", session_pack,
                   "Muscle pack to simulate (instead of --wearer and --model)")
      ->check(CLI::ExistingFile);
  session
      ->add_option("--wearer", session_wearer,
                   "Built-in truth: the bundled wearer or a second one with other parameters")
      ->check(CLI::IsMember({"bundled", "second"}))
      ->capture_default_str();
  session
      ->add_option("--model", session_model,
                   "Which model generates the torque: 4-muscle, or 2-muscle (biceps and triceps)")
      ->check(CLI::IsMember({"2-muscle", "4-muscle"}))
      ->capture_default_str();
  session
      ->add_option("--protocol", session_protocol,
                   "bundled: 1+1 fit, 1+1 validation exercises; thesis: appendix B, 3+3 and 2+2")
      ->check(CLI::IsMember({"bundled", "thesis"}))
      ->capture_default_str();
  bool session_true_offsets = false;
  session->add_flag("--true-offsets", session_true_offsets,
                    "Write the true Kin-Com offsets into the manifest (no alignment error)");
  session->add_option("--seed", seed, "Random seed")->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  try {
    if (session->parsed()) {
      runtime::MuscleRuntimeConfig truth =
          session_wearer == "second" ? ident::second_wearer_truth() : ident::bundled_wearer_truth();
      if (session_model == "2-muscle") truth = ident::two_muscle_truth(truth);
      if (!session_pack.empty())
        truth = *runtime::load_muscle_pack(ident::read_pack_file(session_pack), session_pack);
      fs::create_directories(session_out);
      ident::check_folder_writable(session_out);
      const ident::SyntheticSession s =
          ident::simulate_session(truth,
                                  session_protocol == "thesis" ? ident::thesis_protocol_exercises()
                                                               : ident::bundled_wearer_exercises(),
                                  seed, "S-SYN", session_true_offsets);
      for (const auto& [name, text] : s.files)
        ident::write_file_atomically((fs::path(session_out) / name).string(), text);
      ident::write_file_atomically((fs::path(session_out) / "truth.pack.json").string(),
                                   s.truth_pack.dump(2) + "\n");
      std::cout << "wrote " << s.files.size() + 1 << " files into " << session_out << "\n";
      return 0;
    }
    const Truth truth = load_truth(pack_path);
    if (dataset->parsed()) {
      fs::create_directories(dataset_out);
      ident::check_folder_writable(dataset_out);
      ident::DatasetWriteOptions opt;
      opt.seed = seed;
      opt.measurement = meas;
      opt.created = ident::iso_time_now();
      opt.command = ident::command_line(argc, argv);
      opt.truth_source = truth.source;
      opt.truth_sha256 = truth.sha256;
      opt.progress = [](const std::string& rel) {
        std::cerr << "\r\033[Kwrote " << rel << std::flush;
      };
      const auto files = ident::write_bundled_dataset(dataset_out, truth.params, opt);
      std::cerr << "\r\033[K";
      std::cout << "wrote " << files.size() << " files into " << dataset_out << "\n";
    } else if (joint->parsed()) {
      const models::JointId j = models::parse_joint_id(joint_name);
      const int idx = static_cast<int>(j);
      if (offset < 0) offset = j == models::JointId::elbow ? 0.4 : 1.0;
      ident::BenchTestSpec spec;
      spec.name = name;
      spec.mapping = {1.0, offset};
      spec.duration_s = duration;
      spec.initial_angle_deg = initial_angle;
      if (signal == "square")
        spec.command = std::make_shared<ident::RandomSquarePulses>(
            offset, amplitude, min_width, max_width, ident::derive_seed(seed, name + "/pulses"),
            initial_angle, guard);
      else
        spec.command = std::make_shared<ident::SineSweep>(offset, amplitude, f0, f1, duration);
      write_test(out_dir, ident::simulate_bench_test(truth.params.joint[idx].motor, spec, meas,
                                                     ident::derive_seed(seed, name)));
    } else {
      using Shape = ident::TwoLevelWave::Shape;
      const Shape s = shape == "square" ? Shape::square : Shape::sine;
      ident::ArmTestSpec spec;
      spec.name = name;
      spec.duration_s = duration;
      spec.shoulder_command = std::make_shared<ident::TwoLevelWave>(
          s, shoulder_freq, shoulder_levels[0], shoulder_levels[1],
          ident::TwoLevelWave::Trim{shoulder0, trim_gain[0], trim_max[0]});
      spec.elbow_command = std::make_shared<ident::TwoLevelWave>(
          s, elbow_freq, elbow_levels[0], elbow_levels[1],
          ident::TwoLevelWave::Trim{elbow0, trim_gain[1], trim_max[1]});
      spec.initial_angle_deg[0] = shoulder0;
      spec.initial_angle_deg[1] = elbow0;
      write_test(out_dir, ident::simulate_arm_test(truth.params.model(), spec, meas,
                                                   ident::derive_seed(seed, name)));
    }
  } catch (const std::exception& e) {
    std::cerr << "axo-simulate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
