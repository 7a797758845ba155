#include "axo/ident/muscle/muscle_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/json_schema_check.hpp"
#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "axo/ident/muscle/fourier_resample.hpp"
#include "axo/ident/muscle/muscle_exercise_model.hpp"
#include "axo/ident/muscle/session_checks.hpp"
#include "axo/models/emg_chain.hpp"

namespace axo::ident {

double muscle_constraint_violation(double C1, double C2, double L_max, double L_CE0,
                                   double L_ts) noexcept {
  double v = std::max(0.0, L_CE0 + L_ts - L_max + 1e-9);
  if (!(C1 < 0 && C2 < 0)) {
    if (C1 >= 0 && C2 >= 0)
      v += std::min(C1, C2) + 1e-9;  // one must turn negative
    else if (std::abs(C1) <= std::abs(C2))
      v += std::abs(C2) - std::abs(C1) + 1e-9;  // opposite signs
  }
  return v;
}

double muscle_constraint_violation(const double* p) noexcept {
  using models::hill_value;
  using models::HillParameter;
  return muscle_constraint_violation(
      hill_value(p, HillParameter::C1), hill_value(p, HillParameter::C2),
      hill_value(p, HillParameter::L_max), hill_value(p, HillParameter::L_CE0),
      hill_value(p, HillParameter::L_ts));
}

namespace {

/// One exercise's recordings as read: both bands' EMG and the Kin-Com export, and what the
/// session's checks need of them.
struct RawExercise {
  std::array<std::vector<double>, 2> t;
  std::array<std::vector<std::array<int, 8>>, 2> pod;
  KinComExport kc;
  const SessionExercise* ex;
  ExerciseRecording recording;
};

/// Every exercise's files read; the bands the model needs must have EMG. `emg_rate_Hz`: the
/// effective EMG rate pooled over the fit records of band 0
/// (docs/reference/model.md#emg-to-muscle-activation).
std::vector<RawExercise> read_exercises(const std::string& manifest, const SessionManifest& m,
                                        const MuscleModelSetup& setup, double& emg_rate_Hz) {
  std::vector<RawExercise> raw;
  double samples = 0, span = 0;
  for (const auto& ex : m.exercises) {
    RawExercise r{{}, {}, read_kincom_export(ex.kincom_path), &ex, {}};
    for (const auto& [band, path] : ex.emg_path) {
      const MyoEmgLog e = read_myo_emg(path);
      r.t[band] = e.time_s;
      r.pod[band] = e.pod;
    }
    for (const auto& [band, path] : ex.imu_path)
      r.recording.gravity_turn_deg[band] = gravity_turn_deg(read_myo_imu(path));
    if (!r.t[0].empty()) r.recording.emg_span_s = r.t[0].back() - r.t[0].front();
    r.recording.kincom_duration_s = r.kc.duration_s();
    r.recording.kincom_lever_arm_m = r.kc.lever_arm_m;
    for (const auto& [band, pod] : setup.channel)
      if (r.t[band].empty())
        throw InputError(manifest, 0,
                         "exercise '" + ex.name + "': the model needs band " +
                             std::to_string(band) + ", which has no EMG here");
    if (ex.role == ExerciseRole::fit) {
      samples += static_cast<double>(r.t[0].size() - 1);
      span += r.t[0].back() - r.t[0].front();
    }
    raw.push_back(std::move(r));
  }
  if (!(span > 0))
    throw InputError(manifest, 0, "no fit exercise with EMG: cannot define the EMG rate");
  emg_rate_Hz = samples / span;
  return raw;
}

/// The thesis's EMG mode: the raw EMG between the Kin-Com's start and end resampled to its
/// sample count (as if equally spaced), then the chain at 100 Hz; no lead-in.
void thesis_mode_envelopes(const std::string& manifest, const RawExercise& r,
                           const MuscleModelSetup& setup, double start, CalibrationExercise& e) {
  const double end = start + static_cast<double>(r.kc.size()) / r.kc.sample_rate_Hz;
  e.psi.assign(r.kc.size(), {});
  for (std::size_t k = 0; k < setup.channel.size(); ++k) {
    const auto [band, pod] = setup.channel[k];
    std::vector<double> raw;
    for (std::size_t s2 = 0; s2 < r.t[band].size(); ++s2)
      if (r.t[band][s2] >= start && r.t[band][s2] < end) raw.push_back(r.pod[band][s2][pod - 1]);
    if (raw.size() < 10)
      throw InputError(manifest, 0,
                       "exercise '" + e.name + "': too few EMG samples inside the Kin-Com window");
    const std::vector<double> res = fourier_resample(raw, r.kc.size());
    models::EmgEnvelope env(r.kc.sample_rate_Hz);
    for (std::size_t j2 = 0; j2 < res.size(); ++j2) e.psi[j2][k] = env.step(res[j2]);
  }
  e.window_start = 0;
}

/// One exercise on the calibration's grid: aligned (from the manifest, or by the forearm IMU),
/// its envelopes, elbow angles and measured torque.
CalibrationExercise calibration_exercise(const std::string& manifest, const RawExercise& r,
                                         const MuscleModelSetup& setup, double emg_rate_Hz,
                                         const AlignmentOptions& alignment) {
  CalibrationExercise e;
  e.name = r.ex->name;
  e.fit = r.ex->role == ExerciseRole::fit;
  if (r.ex->offset_s) {
    e.alignment = Alignment{*r.ex->offset_s, NAN, NAN, NAN};
    e.offset_from_manifest = true;
  } else {
    if (!r.ex->imu_path.count(1))
      throw InputError(manifest, 0,
                       "exercise '" + e.name + "': no forearm IMU to align with; set offset_s");
    e.alignment = align_kincom_to_imu(r.kc, read_myo_imu(r.ex->imu_path.at(1)), r.t[0].front(),
                                      e.name, alignment);
  }
  std::array<EmgStream, 2> bands;
  for (int b = 0; b < 2; ++b) {
    bands[b].time_s = r.t[b];
    bands[b].pod = r.pod[b];
  }
  std::vector<double> elbow;
  for (double a : r.kc.angle_rad) elbow.push_back(a * 180.0 / std::numbers::pi);
  const double start = r.t[0].front() + e.alignment.offset_s;
  if (setup.thesis_emg_mode) {
    thesis_mode_envelopes(manifest, r, setup, start, e);
    e.elbow_deg = elbow;
  } else {
    ExerciseGrid g = exercise_grid(setup.channel, emg_rate_Hz, bands, start, elbow);
    e.psi = std::move(g.psi);
    e.elbow_deg = std::move(g.elbow_deg);
    e.window_start = g.window_start;
  }
  e.torque_Nm = r.kc.torque_Nm;
  return e;
}

}  // namespace

CalibrationData load_calibration_data(const std::string& manifest, const MuscleModelSetup& setup,
                                      const AlignmentOptions& alignment) {
  CalibrationData d;
  d.setup = setup;
  const SessionManifest m = read_session_manifest(manifest);
  const std::vector<RawExercise> raw = read_exercises(manifest, m, setup, d.emg_rate_Hz);
  std::vector<ExerciseRecording> recordings;
  for (const RawExercise& r : raw) recordings.push_back(r.recording);
  d.warnings = check_session_recordings(manifest, m, recordings);
  for (const RawExercise& r : raw)
    d.exercises.push_back(calibration_exercise(manifest, r, setup, d.emg_rate_Hz, alignment));
  return d;
}

CalibrationData early_calibration_data(const CalibrationData& data, std::size_t max_fit_samples,
                                       std::size_t min_exercise) {
  std::size_t total = 0;
  for (const auto& e : data.exercises)
    if (e.fit) total += e.torque_Nm.size();
  if (total <= max_fit_samples) return data;
  const double keep = static_cast<double>(max_fit_samples) / static_cast<double>(total);
  std::size_t fit_count = 0;
  for (const auto& e : data.exercises) fit_count += e.fit;
  const std::size_t kept =
      min_exercise == 0 ? fit_count
                        : std::clamp<std::size_t>(max_fit_samples / min_exercise, 1, fit_count);
  CalibrationData out = data;
  out.exercises.clear();
  for (const auto& e : data.exercises) {
    if (!e.fit) continue;
    if (out.exercises.size() == kept) break;
    CalibrationExercise c = e;
    const auto n = min_exercise == 0 ? std::max<std::size_t>(
                                           1, static_cast<std::size_t>(std::floor(
                                                  keep * static_cast<double>(e.torque_Nm.size()))))
                                     : std::min(e.torque_Nm.size(), max_fit_samples / kept);
    c.torque_Nm.resize(n);
    c.psi.resize(e.window_start + n);
    c.elbow_deg.resize(e.window_start + n);
    out.exercises.push_back(std::move(c));
  }
  return out;
}

std::vector<double> MuscleModelSetup::vector_bounds(
    const std::array<double, models::kHillParameterCount>& b) const {
  std::vector<double> v;
  for (std::size_t m = 0; m < muscles.size(); ++m) v.insert(v.end(), b.begin(), b.end());
  return v;
}

std::vector<double> ReferenceMuscleObjective::lower() const {
  return data_.setup.vector_bounds(data_.setup.lower);
}
std::vector<double> ReferenceMuscleObjective::upper() const {
  return data_.setup.vector_bounds(data_.setup.upper);
}

runtime::MuscleRuntimeConfig ReferenceMuscleObjective::config(const std::vector<double>& x) const {
  runtime::MuscleRuntimeConfig c;
  c.model = data_.setup.model;
  c.emg_rate_Hz = data_.emg_rate_Hz;
  c.geometry = data_.setup.geometry;
  for (std::size_t m = 0; m < data_.setup.muscles.size(); ++m) {
    runtime::MuscleChannel ch;
    ch.spec.muscle = data_.setup.muscles[m];
    ch.spec.hill =
        models::hill_parameters_from(&x[models::hill_index(m, models::HillParameter::C1)]);
    ch.band = data_.setup.channel[m].first;
    ch.pod = data_.setup.channel[m].second;
    c.muscles.push_back(ch);
  }
  return c;
}

std::vector<double> ReferenceMuscleObjective::torque(const std::vector<double>& x,
                                                     const CalibrationExercise& e) const {
  const runtime::MuscleRuntimeConfig c = config(x);
  std::vector<models::MuscleSpec> specs;
  for (const auto& m : c.muscles) specs.push_back(m.spec);
  models::MuscleTorqueModel model(specs, c.geometry, 0.01);
  std::vector<double> out;
  out.reserve(e.torque_Nm.size());
  for (std::size_t j = 0; j < e.psi.size(); ++j) {
    const double tau = model.step(e.psi[j], e.elbow_deg[j], 0.0);
    if (j >= e.window_start) out.push_back(tau);
  }
  return out;
}

Evaluation ReferenceMuscleObjective::operator()(const std::vector<double>& x) const {
  double violation = 0;
  for (std::size_t m = 0; m < data_.setup.muscles.size(); ++m)
    violation += muscle_constraint_violation(&x[models::hill_index(m, models::HillParameter::C1)]);
  if (violation > 0) return {INFINITY, violation};  // Deb's rules only compare violations here
  double se = 0;
  std::size_t n = 0;
  for (const auto& e : data_.exercises) {
    if (!e.fit) continue;
    const std::vector<double> tau = torque(x, e);
    for (std::size_t k = 0; k < tau.size(); ++k)
      se += (tau[k] - e.torque_Nm[k]) * (tau[k] - e.torque_Nm[k]);
    n += tau.size();
  }
  return {se / static_cast<double>(n), 0.0};
}

std::vector<double> encode(const runtime::MuscleRuntimeConfig& c, const MuscleModelSetup& setup) {
  std::vector<double> x;
  for (models::Muscle want : setup.muscles) {
    bool found = false;
    for (const auto& m : c.muscles)
      if (m.spec.muscle == want) {
        const auto& h = m.spec.hill;
        x.insert(x.end(), {h.C1, h.C2, h.A, h.d_s, h.L_max_mm, h.L_CE0_mm, h.L_ts_mm, h.F_CEmax_N,
                           h.xi, h.S_PE, h.S_SE, h.phi_m, h.phi_v});
        found = true;
        break;
      }
    if (!found)
      throw std::invalid_argument(std::string("encode: no ") + models::to_string(want) +
                                  " in the configuration");
  }
  return x;
}

}  // namespace axo::ident
