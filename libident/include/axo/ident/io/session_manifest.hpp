// Recording-session manifests (`docs/reference/formats.md#session-manifests`): the JSON file that
// ties a wearer's Kin-Com exercises to their Myo EMG and IMU logs. The structure is checked against
// a JSON Schema with valijson (Debian: libvalijson-dev); the meaning (roles, bands, files that
// exist inside the manifest's folder) is checked here. Every refusal names the manifest and the
// field.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace axo::ident {

/// The manifest's `format` and `version` (its schema, session_manifest_schema(), holds them too).
inline constexpr const char* kSessionManifestFormat = "axo-session";
inline constexpr int kSessionManifestVersion = 1;

enum class ExerciseRole { fit, validate };
const char* to_string(ExerciseRole r);

struct SessionExercise {
  std::string name;
  ExerciseRole role{ExerciseRole::fit};
  std::string kincom_path;              ///< resolved against the manifest's folder
  std::map<int, std::string> emg_path;  ///< band -> file
  std::map<int, std::string> imu_path;  ///< band -> file
  std::optional<double> offset_s;       ///< Kin-Com start after band 0's first EMG sample
  /// Why this exercise's Kin-Com lever arm differs from the session's ("" when it does not).
  std::string lever_arm_note;
};

struct SessionManifest {
  std::string path;
  std::string folder;
  std::string subject;
  double lever_arm_m{};
  std::map<int, std::string> bands;  ///< band -> "upper-arm" | "forearm"
  std::vector<SessionExercise> exercises;
};

/// The JSON Schema the manifest is validated against
/// (`docs/reference/formats.md#session-manifests`).
const char* session_manifest_schema();

SessionManifest read_session_manifest(const std::string& path);

/// Every file a session consists of: the manifest, then per exercise its Kin-Com export and its
/// EMG and IMU logs by band (what a pack's provenance and a checkpoint's identity hash).
std::vector<std::string> session_files(const SessionManifest& m);

/// The manifest's text (JSON, two-space indent): file paths as given (relative to its folder),
/// read back by read_session_manifest.
std::string session_manifest_text(const SessionManifest& m);

}  // namespace axo::ident
