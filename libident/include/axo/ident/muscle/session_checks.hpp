// A session checked against its own recordings before any work (the manifest's own checks are in
// io/session_manifest.hpp): what a lab can get wrong that the files' formats cannot show.
//
//  - `offset_s`: the Kin-Com record must lie inside band 0's EMG recording (offset_s plus the
//    record's length at most the EMG's span); refused with the manifest's line. Beyond
//    kPlausibleOffsetS (a lab starts the Kin-Com within a minute of the armbands) a warning.
//  - the lever arm: every Kin-Com export's lever arm is the manifest's `lever_arm_m` (to 0.5 mm),
//    unless the exercise gives `lever_arm_note` (why it differs): then a warning.
//  - the bands: on the forearm the accelerometer's gravity turns with the elbow, on the upper arm
//    it stays still. An exercise whose band 0 turns (kGravityTurnDeg or more, three times band
//    1's) while band 1 stays still has its armbands swapped; refused, naming the files.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/session_manifest.hpp"

namespace axo::ident {

inline constexpr double kPlausibleOffsetS = 60.0;
inline constexpr double kGravityTurnDeg = 10.0;
inline constexpr double kLeverArmToleranceM = 0.0005;

/// What the checks need of one exercise's recordings.
struct ExerciseRecording {
  double emg_span_s{};  ///< band 0: last minus first sample time
  double kincom_duration_s{};
  double kincom_lever_arm_m{};
  std::array<std::optional<double>, 2> gravity_turn_deg;  ///< per band with an IMU
};

/// How far the accelerometer's direction turns over a log: the 95th percentile of its angle from
/// the mean direction [deg] (a still band: about a degree of noise).
double gravity_turn_deg(const MyoImuLog& imu);

/// Runs the checks above on `m` (read from `manifest_path`) and `recordings` (one per exercise, in
/// the manifest's order). Throws InputError naming the manifest, its line and the problem;
/// returns the warnings, one line each.
std::vector<std::string> check_session_recordings(const std::string& manifest_path,
                                                  const SessionManifest& m,
                                                  const std::vector<ExerciseRecording>& recordings);

}  // namespace axo::ident
