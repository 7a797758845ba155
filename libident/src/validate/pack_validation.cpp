#include "axo/ident/validate/pack_validation.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "axo/ident/motor/arm_refit.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/muscle/muscle_exercise_model.hpp"
#include "axo/ident/sim/joint_simulation.hpp"
#include "axo/models/nmse.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace axo::ident {

std::size_t PackValidation::records_failing() const {
  std::size_t n = 0;
  for (const auto& r : records) n += record_passes(r) ? 0 : 1;
  return n;
}

namespace fs = std::filesystem;

namespace {

/// A validation of the pack read from `path` (read_pack_file checked it), which must be of `kind`
/// to fit `data` (refused otherwise, naming both), scored against `requirement`.
PackValidation validation_of(const std::string& path, const nlohmann::json& pack,
                             models::PackKind kind, const std::string& data, double requirement) {
  PackValidation v;
  v.pack_path = path;
  v.kind = kind;
  v.pack = pack;
  if (pack_kind(v.pack) != kind)
    throw InputError(path, 0,
                     std::string("field 'kind': a '") + models::to_string(pack_kind(v.pack)) +
                         "' pack does not fit " + data + " (expected '" + models::to_string(kind) +
                         "')");
  v.requirement = requirement;
  return v;
}

/// Reads the pack's `parameters` with `parse`, naming the field on failure.
template <class Parse>
auto parameters_of(const nlohmann::json& pack, const std::string& path, Parse parse) {
  return reading_pack_file(path, [&] { return parse(models::pack_parameters(pack)); });
}

JointVelocitySimulation simulation_of(const nlohmann::json& pack) {
  // The pack records how it was fitted; re-simulate the same way.
  JointVelocitySimulation sim;
  const nlohmann::json proc = pack.value("procedure", nlohmann::json::object());
  sim.hold = parse_input_hold(proc.value("hold", "foh"));
  sim.driver_filter = proc.value("scored_after_driver_filter", true);
  return sim;
}

void finish(PackValidation& v) {
  std::vector<std::span<const double>> m, h;
  double se = 0;
  std::size_t n = 0;
  for (auto& r : v.records) {
    r.nmse = models::nmse_fitness(r.measured, r.modelled);
    double e = 0;
    for (std::size_t k = 0; k < r.measured.size(); ++k)
      e += std::pow(r.measured[k] - r.modelled[k], 2);
    r.rms = std::sqrt(e / static_cast<double>(r.measured.size()));
    if (v.kind == models::PackKind::muscle) {
      double read_e = 0;
      std::size_t zeros = 0;
      for (std::size_t k = 0; k < r.measured.size(); ++k) {
        if (r.measured[k] == 0.0)
          ++zeros;
        else
          read_e += std::pow(r.measured[k] - r.modelled[k], 2);
      }
      r.zero_fraction = static_cast<double>(zeros) / static_cast<double>(r.measured.size());
      if (zeros < r.measured.size())
        r.rms_where_read = std::sqrt(read_e / static_cast<double>(r.measured.size() - zeros));
    }
    se += e;
    n += r.measured.size();
    m.emplace_back(r.measured);
    h.emplace_back(r.modelled);
  }
  if (v.records.empty()) throw std::invalid_argument("validation: no records to score");
  v.pooled_nmse = models::nmse_fitness_pooled(m, h);
  v.pooled_rms = std::sqrt(se / static_cast<double>(n));
}

PackValidation joint_motor_validation(const std::string& pack_path, const nlohmann::json& pack,
                                      const std::vector<std::string>& logs) {
  PackValidation v = validation_of(pack_path, pack, models::PackKind::joint_motor, "motor logs",
                                   kMechanicalRequirement);
  const models::JointMotorParameters p =
      parameters_of(v.pack, pack_path,
                    [](const nlohmann::json& j) { return models::joint_parameters_from_json(j); });
  const JointVelocitySimulation sim = simulation_of(v.pack);
  MotorFitConfig config = load_motor_fit_config();
  if (v.pack.contains("procedure") && v.pack["procedure"].contains("velocity_zero_offset_rad_s"))
    config.velocity_zero_offset_rad_s = v.pack["procedure"]["velocity_zero_offset_rad_s"];
  // The current the motor saw: rebuilt with the pack's monitor time constant (0 in packs from
  // before it was identified, and for the two-stage fit).
  double monitor_tau_s = 0.0;
  if (v.pack.contains("current_monitor") && v.pack["current_monitor"].contains("time_constant_s"))
    monitor_tau_s = v.pack["current_monitor"]["time_constant_s"].get<double>();
  std::vector<JointFitRecord> records;
  for (const auto& arg : logs) {
    PreparedLog l = prepare_joint_log(arg, p.joint, config, LogRole::validation);
    v.screenings.push_back(l.screening);
    for (auto& rec : l.records) records.push_back(std::move(rec));
  }
  for (const JointFitRecord& rec : records) {
    JointSimulationOptions opt;
    opt.hold = sim.hold;
    const JointTrajectory tr = simulate_joint(p.motor, rec.time_s, rec.motor_current(monitor_tau_s),
                                              rec.velocity_rad_s[0], 0.0, opt);
    ValidatedRecord r;
    r.name = rec.name;
    r.signal = "velocity (motor side)";
    r.unit = "rad/s";
    for (double t : rec.time_s) r.time_s.push_back(t - rec.time_s.front());
    r.measured = rec.velocity_rad_s;
    r.modelled = sim.driver_filter ? tr.omega_filtered_rad_s : tr.omega_motor_rad_s;
    v.records.push_back(std::move(r));
  }
  finish(v);
  return v;
}

PackValidation arm_validation(const std::string& pack_path, const nlohmann::json& pack,
                              const std::vector<std::string>& pairs) {
  PackValidation v = validation_of(pack_path, pack, models::PackKind::arm, "two-joint logs",
                                   kMechanicalRequirement);
  const models::ArmParameters p = parameters_of(v.pack, pack_path, [](const nlohmann::json& j) {
    return models::arm_parameters_from_json(j);
  });
  const JointVelocitySimulation sim = simulation_of(v.pack);
  const MotorFitConfig config = load_motor_fit_config();
  std::vector<ArmFitRecord> records =
      load_arm_records(pairs, AngleUnitChoice::detect, config, &v.screenings);
  std::array<double, 2> tau{0.0, 0.0};
  if (v.pack.contains("current_monitor") && v.pack["current_monitor"].contains("time_constant_s"))
    tau = {v.pack["current_monitor"]["time_constant_s"][0].get<double>(),
           v.pack["current_monitor"]["time_constant_s"][1].get<double>()};
  apply_current_monitor(records, tau);
  for (const auto& rec : records) {
    const auto w = simulate_arm_velocities(p.model(), rec, sim);
    for (int j = 0; j < 2; ++j) {
      ValidatedRecord r;
      r.name = rec.name + (j == 0 ? " (shoulder)" : " (elbow)");
      r.signal = "velocity (motor side)";
      r.unit = "rad/s";
      for (std::size_t k = 0; k < w.size(); ++k) {
        r.time_s.push_back(rec.time_s[k] - rec.time_s.front());
        r.measured.push_back(rec.velocity_motor_rad_s[k][j]);
        r.modelled.push_back(w[k][j]);
      }
      v.records.push_back(std::move(r));
    }
  }
  finish(v);
  return v;
}

PackValidation muscle_validation(const std::string& pack_path, const nlohmann::json& pack,
                                 const std::vector<std::string>& manifests, bool all_exercises) {
  PackValidation v = validation_of(pack_path, pack, models::PackKind::muscle, "session recordings",
                                   kTorqueRequirement);
  runtime::MuscleConfigPtr cfg;
  try {
    cfg = runtime::load_muscle_pack(v.pack, pack_path, runtime::offline_study());
  } catch (const runtime::PackError& e) {
    throw InputError(pack_path, 0, std::string(e.what()).substr(pack_path.size() + 2));
  }
  for (const auto& mpath : manifests) {
    const SessionManifest m = read_session_manifest(mpath);
    for (const auto& ex : m.exercises) {
      if (!all_exercises && ex.role != ExerciseRole::validate) continue;
      const KinComExport kc = read_kincom_export(ex.kincom_path);
      std::array<EmgStream, 2> bands;
      for (const auto& [band, path] : ex.emg_path) {
        const MyoEmgLog e = read_myo_emg(path);
        bands[band].time_s = e.time_s;
        bands[band].pod = e.pod;
      }
      for (const auto& mc : cfg->muscles)
        if (bands[mc.band].time_s.empty())
          throw InputError(mpath, 0,
                           "exercise '" + ex.name + "': the pack's " +
                               models::to_string(mc.spec.muscle) + " needs band " +
                               std::to_string(mc.band) + ", which has no EMG here");
      if (bands[0].time_s.empty())
        throw InputError(mpath, 0,
                         "exercise '" + ex.name + "': band 0 has no EMG (offsets refer to it)");
      ValidatedRecord r;
      if (ex.offset_s) {
        r.alignment = Alignment{*ex.offset_s, NAN, NAN, NAN};
        r.offset_from_manifest = true;
      } else {
        if (!ex.imu_path.count(1))
          throw InputError(
              mpath, 0,
              "exercise '" + ex.name + "': no forearm IMU (band 1) to align with; set offset_s");
        r.alignment = align_kincom_to_imu(kc, read_myo_imu(ex.imu_path.at(1)),
                                          bands[0].time_s.front(), ex.name);
      }
      std::vector<double> elbow_deg;
      for (double a : kc.angle_rad) elbow_deg.push_back(a * 180.0 / std::numbers::pi);
      const ExerciseModelOutput out = simulate_exercise_torque(
          *cfg, bands, bands[0].time_s.front() + r.alignment->offset_s, elbow_deg);
      r.name = fs::path(mpath).parent_path().filename().string() + "/" + ex.name;
      r.signal = "elbow torque";
      r.unit = "N m";
      for (std::size_t k = 0; k < kc.size(); ++k)
        r.time_s.push_back(static_cast<double>(k) / kc.sample_rate_Hz);
      r.measured = kc.torque_Nm;
      r.modelled = out.torque_Nm;
      for (std::size_t mm = 0; mm < cfg->muscles.size(); ++mm) {
        r.muscles.push_back(models::to_string(cfg->muscles[mm].spec.muscle));
        std::vector<double> a;
        for (const auto& s : out.activation) a.push_back(s[mm]);
        r.activation.push_back(std::move(a));
      }
      v.records.push_back(std::move(r));
    }
  }
  if (v.records.empty())
    throw std::invalid_argument(
        "no exercise with role 'validate' in the sessions (use --all-exercises)");
  finish(v);
  return v;
}

}  // namespace

PackValidation validate_joint_motor_pack(const std::string& pack_path,
                                         const std::vector<std::string>& logs) {
  return joint_motor_validation(pack_path, read_pack_file(pack_path), logs);
}

PackValidation validate_arm_pack(const std::string& pack_path,
                                 const std::vector<std::string>& pairs) {
  return arm_validation(pack_path, read_pack_file(pack_path), pairs);
}

PackValidation validate_muscle_pack(const std::string& pack_path,
                                    const std::vector<std::string>& manifests, bool all_exercises) {
  return muscle_validation(pack_path, read_pack_file(pack_path), manifests, all_exercises);
}

std::vector<std::string> validation_data_files(const std::vector<std::string>& motor_logs,
                                               const std::vector<std::string>& arm_pairs,
                                               const std::vector<std::string>& sessions) {
  std::vector<std::string> out;
  for (const auto& l : motor_logs) out.push_back(parse_log_selection(l).path);
  for (const auto& pair : arm_pairs) {
    const auto colon = pair.find(':');
    out.push_back(pair.substr(0, colon));
    if (colon != std::string::npos) out.push_back(pair.substr(colon + 1));
  }
  for (const auto& m : sessions)
    for (const auto& f : session_files(read_session_manifest(m))) out.push_back(f);
  return out;
}

PackValidation validate_pack(const std::string& pack_path, const nlohmann::json& pack,
                             const ValidationData& data) {
  const bool motor = !data.motor_logs.empty(), arm = !data.arm_pairs.empty();
  switch (pack_kind(pack)) {
    case models::PackKind::joint_motor:
      if (motor) return joint_motor_validation(pack_path, pack, data.motor_logs);
      break;
    case models::PackKind::arm:
      if (arm) return arm_validation(pack_path, pack, data.arm_pairs);
      break;
    case models::PackKind::muscle:
      if (!data.sessions.empty())
        return muscle_validation(pack_path, pack, data.sessions, data.all_exercises);
      break;
  }
  // No data of its kind: the first validator given data refuses the pack, naming the kind.
  if (motor) return joint_motor_validation(pack_path, pack, data.motor_logs);
  if (arm) return arm_validation(pack_path, pack, data.arm_pairs);
  return muscle_validation(pack_path, pack, data.sessions, data.all_exercises);
}

}  // namespace axo::ident
