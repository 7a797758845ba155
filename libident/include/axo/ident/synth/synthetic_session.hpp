// The simulated muscle-calibration session: a wearer with known muscle parameters does isokinetic
// Kin-Com exercises while two Myo bands record; the files are written in the
// `docs/reference/formats.md` 3, 4 and 6 formats (Kin-Com export, Myo EMG and IMU logs, session
// manifest).
//
// EMG: per pod, zero-mean noise whose amplitude follows each muscle's drive (agonists active in
// the exercise's effort, a little co-contraction), int8 with saturation, delivered two samples per
// Bluetooth packet at irregular arrival times (75-85 Hz effective). The Kin-Com torque is what the
// offline muscle model (muscle_exercise_model.hpp) computes from that EMG with the true parameters,
// plus measurement noise, so a calibration can recover the truth. IMU: the forearm band's
// accelerometer reads gravity in the forearm's frame (elbow angle, an unknown roll about the
// forearm), the upper-arm band's stays still; both at 50 Hz with noise.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/io/provenance.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace axo::ident {

struct SessionExerciseSpec {
  std::string name;
  bool flexion{true};
  std::string role{"fit"};
  double speed_deg_s{60.0};
  double angle_lo_deg{10.0}, angle_hi_deg{130.0};
  int repetitions{10};
  double lead_in_s{3.0};  ///< Myo recording before the Kin-Com starts
  double effort{0.5};     ///< agonist drive, 0..1
};

/// The Kin-Com lever arm of every simulated session (the thesis's, B.1), in its manifest and
/// exports.
inline constexpr double kSimulatedLeverArm_m = 0.22;

/// What the recording adds to the model: the EMG's background drive in every pod (a fraction of
/// full activation; at rest and under the agonists' drive) and the Kin-Com force noise.
struct SessionNoise {
  double emg_background{0.03};
  double force_noise_N{0.5};  ///< standard deviation, at the Kin-Com's lever arm
};

struct SyntheticSession {
  std::map<std::string, std::string> files;  ///< file name -> content (manifest included)
  nlohmann::json truth_pack;                 ///< the muscle pack behind the data (sealed)
  std::map<std::string, double> offset_s;    ///< true Kin-Com start after band 0's first sample
};

/// `truth` gives the muscles, channels, geometry; its emg_rate_Hz is replaced by the effective
/// rate of the generated fit records (`docs/reference/model.md#emg-to-muscle-activation`). With
/// `true_offsets` the manifest gives each exercise's true offset_s (the data are the same): a
/// calibration then sees no alignment error, and the fit MSE at the truth is the floor of the
/// torque measurement: the force noise, (sigma_F l)^2, where the Kin-Com read, and the truth's
/// own torque against the effort where it read 0 N (muscle/kincom_zero_readings.hpp). The truth
/// pack's envelope comes from `provenance` (by default axo-simulate, now, no command).
SyntheticSession simulate_session(const runtime::MuscleRuntimeConfig& truth,
                                  const std::vector<SessionExerciseSpec>& exercises,
                                  std::uint64_t seed, const std::string& subject = "S-SYN",
                                  bool true_offsets = false,
                                  const std::optional<Provenance>& provenance = std::nullopt,
                                  const SessionNoise& noise = {});

/// The bundled wearer: the thesis's 4-muscle values (`docs/reference/model.md#reference-values`,
/// all admissible) on the thesis channel map; 2 flexion and 2 extension exercises, one of each for
/// validation.
runtime::MuscleRuntimeConfig bundled_wearer_truth();
std::vector<SessionExerciseSpec> bundled_wearer_exercises();

/// A second wearer, for recovery and speed studies: other admissible values inside the
/// `docs/reference/model.md#calibration-bounds-and-constraints` bounds (a stronger, slower subject:
/// larger forces, longer delays, other poles).
runtime::MuscleRuntimeConfig second_wearer_truth();

/// A wearer whose torque a 2-muscle model generates: the biceps (carrying all of the flexion: its
/// F_CEmax is the three flexors' summed, at most 9500 N) and the triceps of `four_muscle`.
runtime::MuscleRuntimeConfig two_muscle_truth(const runtime::MuscleRuntimeConfig& four_muscle);

/// The thesis's protocol (appendix B): 3 flexion and 3 extension isokinetic exercises of 10
/// repetitions for fitting, 2 + 2 for validation, at 60 deg/s over 10-130 deg.
std::vector<SessionExerciseSpec> thesis_protocol_exercises();

}  // namespace axo::ident
