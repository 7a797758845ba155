#include "axo/ident/synth/synthetic_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "axo/ident/muscle/muscle_exercise_model.hpp"
#include "axo/models/pack/muscle_parameters.hpp"
#include "axo/models/pack/pack_envelope.hpp"

namespace axo::ident {

namespace {

constexpr double kEpoch0 = 1485951230.0;  // 2017-02-01, the thesis's recordings

/// Elbow angle of an isokinetic exercise: triangle wave between lo and hi at `speed`.
std::vector<double> kincom_angles(const SessionExerciseSpec& e, double rate) {
  const double half = (e.angle_hi_deg - e.angle_lo_deg) / e.speed_deg_s;
  const std::size_t n = static_cast<std::size_t>(std::llround(2 * half * e.repetitions * rate));
  std::vector<double> a(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate;
    const double phase = std::fmod(t, 2 * half);
    const double deg = phase < half ? e.angle_lo_deg + e.speed_deg_s * phase
                                    : e.angle_hi_deg - e.speed_deg_s * (phase - half);
    a[k] = std::round(deg * 100.0) / 100.0;  // the export's 0.01 deg resolution, seen by both
  }
  return a;
}

}  // namespace

runtime::MuscleRuntimeConfig bundled_wearer_truth() {
  using models::Muscle;
  runtime::MuscleRuntimeConfig c;
  c.model = "4-muscle";
  c.emg_rate_Hz = 80.0;
  c.geometry = models::MuscleGeometry::excursion;
  // docs/reference/model.md#reference-values, the thesis's 4-muscle column (C1, C2, A, d, L_max,
  // L_CE0, L_ts, F_CEmax, xi, S_PE, S_SE, phi_m, phi_v); channel map of thesis 9.4.
  c.muscles = {
      {{Muscle::biceps,
        {-0.06, -0.59, 0.56, 0.07, 864, 148, 203, 1511, 0.93, 14.12, 9.92, 0.11, 0.20}},
       0,
       4},
      {{Muscle::triceps,
        {-0.62, -0.55, 0.24, 0.03, 581, 191, 323, 4293, 0.95, 2.91, 1.61, 0.54, 0.75}},
       0,
       8},
      {{Muscle::brachialis,
        {-0.71, -0.55, 0.97, 0.08, 790, 233, 280, 3121, 0.99, 1.32, 9.34, 0.94, 0.14}},
       0,
       4},
      {{Muscle::brachioradialis,
        {-0.92, -0.16, 0.05, 0.01, 306, 124, 102, 4692, 0.74, 16.61, 15.52, 0.93, 0.92}},
       1,
       4},
  };
  return c;
}

std::vector<SessionExerciseSpec> bundled_wearer_exercises() {
  return {{"flexion-1", true, "fit", 60, 10, 130, 10, 3.0, 0.5},
          {"extension-1", false, "fit", 60, 10, 130, 10, 2.5, 0.5},
          {"flexion-2", true, "validate", 60, 15, 120, 5, 3.5, 0.4},
          {"extension-2", false, "validate", 60, 15, 120, 5, 2.0, 0.6}};
}

runtime::MuscleRuntimeConfig second_wearer_truth() {
  using models::Muscle;
  runtime::MuscleRuntimeConfig c = bundled_wearer_truth();
  c.muscles[0].spec.hill = {-0.35, -0.45, 0.30, 0.05, 780,  170, 240,
                            2400,  0.80,  8.0,  6.0,  0.45, 0.35};
  c.muscles[1].spec.hill = {-0.75, 0.40, 0.45, 0.05, 650,  210, 300,
                            5200,  0.85, 5.0,  4.0,  0.40, 0.55};
  c.muscles[2].spec.hill = {-0.50, -0.70, 0.60, 0.06, 720,  200, 260,
                            2600,  0.90,  3.0,  7.0,  0.60, 0.30};
  c.muscles[3].spec.hill = {-0.80, -0.30, 0.20, 0.03, 420,  150, 140,
                            3600,  0.70,  10.0, 12.0, 0.70, 0.60};
  return c;
}

runtime::MuscleRuntimeConfig two_muscle_truth(const runtime::MuscleRuntimeConfig& four) {
  runtime::MuscleRuntimeConfig c = four;
  c.model = "2-muscle";
  c.muscles.clear();
  double flexor_force = 0;
  for (const auto& m : four.muscles) {
    if (m.spec.muscle != models::Muscle::triceps) flexor_force += m.spec.hill.F_CEmax_N;
    if (m.spec.muscle == models::Muscle::biceps || m.spec.muscle == models::Muscle::triceps)
      c.muscles.push_back(m);
  }
  if (c.muscles.size() != 2)
    throw std::invalid_argument("two_muscle_truth: needs a biceps and a triceps");
  // The biceps alone flexes the elbow: it gets the flexors' summed force (inside the bounds).
  for (auto& m : c.muscles)
    if (m.spec.muscle == models::Muscle::biceps)
      m.spec.hill.F_CEmax_N = std::min(9500.0, flexor_force);
  return c;
}

std::vector<SessionExerciseSpec> thesis_protocol_exercises() {
  return {{"flexion-1", true, "fit", 60, 10, 130, 10, 3.0, 0.5},
          {"extension-1", false, "fit", 60, 10, 130, 10, 2.5, 0.5},
          {"flexion-2", true, "fit", 60, 10, 130, 10, 2.2, 0.35},
          {"extension-2", false, "fit", 60, 10, 130, 10, 3.2, 0.65},
          {"flexion-3", true, "fit", 60, 10, 130, 10, 2.8, 0.6},
          {"extension-3", false, "fit", 60, 10, 130, 10, 2.0, 0.4},
          {"flexion-4", true, "validate", 60, 10, 130, 10, 3.5, 0.45},
          {"extension-4", false, "validate", 60, 10, 130, 10, 2.6, 0.55},
          {"flexion-5", true, "validate", 60, 10, 130, 10, 2.4, 0.55},
          {"extension-5", false, "validate", 60, 10, 130, 10, 3.0, 0.45}};
}

namespace {

// Both bands are always worn, whatever the model uses: the forearm band's IMU aligns the Kin-Com.
constexpr int kBands = 2;

/// One exercise as recorded: both bands' EMG, the Kin-Com's start on the Myo clock, its angles.
struct Recorded {
  std::array<EmgStream, 2> emg;
  double kincom_start;
  std::vector<double> angle;
};

/// Both bands' EMG of one exercise from `epoch` for `duration` s: two samples per packet, a few
/// microseconds apart, packets every 20-30 ms; the agonists' pods driven by the effort.
void record_emg(const runtime::MuscleRuntimeConfig& truth, const SessionExerciseSpec& e,
                const SessionNoise& noise, double epoch, double duration, RandomStream& rng,
                Recorded& r) {
  for (int b = 0; b < kBands; ++b) {
    double t = epoch + 0.005 * rng.uniform();
    while (t < epoch + duration) {
      // Two samples per packet, a few microseconds apart, packets every 20-30 ms.
      for (int s = 0; s < 2; ++s) {
        const double ts = t + 2e-6 * s;
        const double rel = ts - r.kincom_start;
        const double rep =
            std::clamp(rel / (2 * (e.angle_hi_deg - e.angle_lo_deg) / e.speed_deg_s), 0.0, 1e9);
        const double active = rel >= 0 ? 1.0 : 0.2;  // resting during the lead-in
        const double wave = 0.75 + 0.25 * std::sin(2 * std::numbers::pi * rep);
        std::array<int, 8> pods{};
        for (int p = 0; p < 8; ++p) {
          double drive = noise.emg_background;
          for (const auto& m : truth.muscles)
            if (m.band == b && m.pod == p + 1) {
              const bool agonist = models::is_flexor(m.spec.muscle) == e.flexion;
              drive = std::max(drive, active * (agonist ? e.effort * wave : 0.08));
            }
          const double x = std::round(drive * 120.0 * rng.normal());
          pods[p] = static_cast<int>(std::clamp(x, -128.0, 127.0));
        }
        r.emg[b].time_s.push_back(ts);
        r.emg[b].pod.push_back(pods);
      }
      t += 0.020 + 0.010 * rng.uniform();
    }
  }
}

/// The Kin-Com's export of one exercise: its angles and speeds, the force of the modelled torque
/// at the lever (never negative: the pad only reads pushes) with the force noise.
KinComExportRows kincom_rows(const SessionExerciseSpec& e, const Recorded& r,
                             const ExerciseModelOutput& model, const std::string& subject,
                             double lever_arm_m, const SessionNoise& noise, RandomStream& rng) {
  KinComExportRows kc;
  kc.subject = subject;
  kc.exercise = e.flexion ? Exercise::flexion : Exercise::extension;
  kc.speed_deg_s = e.speed_deg_s;
  kc.lever_arm_m = lever_arm_m;
  for (std::size_t j = 0; j < r.angle.size(); ++j) {
    const double vel = j + 1 < r.angle.size() ? (r.angle[j + 1] - r.angle[j]) * 100.0 : 0.0;
    const double sign = e.flexion ? 1.0 : -1.0;
    kc.angle_deg.push_back(r.angle[j]);
    kc.velocity_deg_s.push_back(vel);
    kc.force_N.push_back(std::max(
        0.0, sign * model.torque_Nm[j] / lever_arm_m + noise.force_noise_N * rng.normal()));
  }
  return kc;
}

/// One band's IMU: gravity in the band's frame (the upper arm still; the forearm band turning
/// with the elbow, rolled by `roll` about the forearm) with noise.
MyoImuRows imu_rows(int b, const Recorded& r, double roll, RandomStream& rng) {
  MyoImuRows imu;
  const double t0 = r.emg[b].time_s.front(), t1 = r.emg[b].time_s.back();
  for (double t = t0 + 0.003; t < t1; t += 0.02) {
    double ax = 0, ay = -1, az = 0;  // upper arm hanging: still
    if (b == 1) {
      const double j =
          std::clamp((t - r.kincom_start) * 100.0, 0.0, static_cast<double>(r.angle.size() - 1));
      const double th = r.angle[static_cast<std::size_t>(j)] * std::numbers::pi / 180.0;
      // Gravity in the forearm frame: x along the forearm, (y, z) rotated by the roll.
      const double along = -std::cos(th), across = -std::sin(th);
      ax = along;
      ay = across * std::cos(roll);
      az = across * std::sin(roll);
    }
    imu.time_s.push_back(t);
    // The noise is drawn last column first: the order the bundled dataset was made in.
    std::array<double, 3> a{}, g{};
    for (int k = 2; k >= 0; --k) g[k] = 0.5 * rng.normal();
    az += 0.01 * rng.normal();
    ay += 0.01 * rng.normal();
    ax += 0.01 * rng.normal();
    a = {ax, ay, az};
    imu.accel_g.push_back(a);
    imu.gyro_deg_s.push_back(g);
  }
  return imu;
}

}  // namespace

SyntheticSession simulate_session(const runtime::MuscleRuntimeConfig& truth_in,
                                  const std::vector<SessionExerciseSpec>& exercises,
                                  std::uint64_t seed, const std::string& subject, bool true_offsets,
                                  const std::optional<Provenance>& provenance,
                                  const SessionNoise& noise) {
  runtime::MuscleRuntimeConfig truth = truth_in;
  SyntheticSession out;
  std::vector<Recorded> rec;
  double epoch = kEpoch0;
  // 1. EMG streams, Kin-Com angles and timing.
  for (const auto& e : exercises) {
    RandomStream rng(derive_seed(seed, e.name + "/emg"));
    Recorded r;
    r.angle = kincom_angles(e, 100.0);
    const double duration = e.lead_in_s + static_cast<double>(r.angle.size()) / 100.0 + 1.0;
    r.kincom_start = epoch + e.lead_in_s + 0.01 * rng.uniform();
    record_emg(truth, e, noise, epoch, duration, rng, r);
    rec.push_back(std::move(r));
    epoch += duration + 60.0;
  }
  // 2. The effective EMG rate pooled over the fit records of band 0
  // (docs/reference/model.md#emg-to-muscle-activation).
  double samples = 0, span = 0;
  for (std::size_t k = 0; k < exercises.size(); ++k)
    if (exercises[k].role == "fit") {
      samples += static_cast<double>(rec[k].emg[0].time_s.size() - 1);
      span += rec[k].emg[0].time_s.back() - rec[k].emg[0].time_s.front();
    }
  truth.emg_rate_Hz = samples / span;

  // 3. Files.
  SessionManifest manifest;
  manifest.subject = subject;
  manifest.lever_arm_m = kSimulatedLeverArm_m;
  manifest.bands = {{0, "upper-arm"}, {1, "forearm"}};
  for (std::size_t k = 0; k < exercises.size(); ++k) {
    const auto& e = exercises[k];
    const Recorded& r = rec[k];
    RandomStream rng(derive_seed(seed, e.name + "/measure"));
    const ExerciseModelOutput model =
        simulate_exercise_torque(truth, r.emg, r.kincom_start, r.angle);
    out.files[e.name + "_kincom.txt"] =
        kincom_export_text(kincom_rows(e, r, model, subject, manifest.lever_arm_m, noise, rng));
    SessionExercise ex;
    ex.name = e.name;
    ex.role = e.role == "fit" ? ExerciseRole::fit : ExerciseRole::validate;
    ex.kincom_path = e.name + "_kincom.txt";
    // The forearm band's roll about the forearm is unknown to the tools.
    const double roll = 2 * std::numbers::pi * rng.uniform();
    for (int b = 0; b < kBands; ++b) {
      const std::string en = e.name + "_emg" + std::to_string(b) + ".csv";
      out.files[en] = myo_emg_text(r.emg[b].time_s, r.emg[b].pod);
      ex.emg_path[b] = en;
      const std::string in = e.name + "_imu" + std::to_string(b) + ".csv";
      out.files[in] = myo_imu_text(imu_rows(b, r, roll, rng));
      ex.imu_path[b] = in;
    }
    out.offset_s[e.name] = r.kincom_start - r.emg[0].time_s.front();
    if (true_offsets) ex.offset_s = out.offset_s[e.name];
    manifest.exercises.push_back(ex);
  }
  out.files["session.json"] = session_manifest_text(manifest);

  nlohmann::json offsets = nlohmann::json::object();
  for (const auto& [n, o] : out.offset_s) offsets[n] = o;
  truth.emg_mode = "causal";
  out.truth_pack = models::seal(
      pack_envelope(provenance.value_or(Provenance{"axo-simulate", "", iso_time_now(), {}}),
                    models::PackKind::muscle),
      {{"parameters", models::to_json(static_cast<const models::MuscleSetParameters&>(truth))},
       {"alignment_truth", offsets},
       {"notes",
        {"ground truth of the synthetic wearer session; offsets are the Kin-Com starts after "
         "band 0's first EMG sample"}}});
  return out;
}

}  // namespace axo::ident
