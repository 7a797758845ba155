// Scoring parameter packs on held-out recordings: each record is re-simulated with the
// pack through the same model code the fitters use, and scored by NMSE
// (`docs/reference/model.md#fit-metric`) and the RMS error in physical units, against the thesis's
// requirements: mechanical model E >= 0.8 (3.2.2), joint-torque estimate E >= 0.75 (3.2.3).
//
// A pack whose checksum does not match, whose version is unknown or whose kind does not fit the
// data is refused (InputError naming the pack and the field).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/base/requirements.hpp"
#include "axo/ident/motor/log_screening.hpp"
#include "axo/ident/muscle/kincom_alignment.hpp"
#include "axo/models/pack/pack_envelope.hpp"

namespace axo::ident {

struct ValidatedRecord {
  std::string name;
  std::string signal;  ///< "velocity (motor side)" or "elbow torque"
  std::string unit;    ///< "rad/s" or "N m"
  double nmse{}, rms{};
  std::vector<double> time_s, measured, modelled;
  std::vector<std::string> muscles;             ///< exercises: activation per muscle
  std::vector<std::vector<double>> activation;  ///< [muscle][sample]
  std::optional<Alignment> alignment;           ///< exercises: found, or from the manifest
  bool offset_from_manifest{false};
  /// Exercises: the share of Kin-Com samples read as 0 N (the wearer not pushing the pad,
  /// `docs/reference/muscle-calibration.md#zero-readings`), and the RMS error over the others
  /// (none when every sample read 0 N).
  std::optional<double> zero_fraction, rms_where_read;
};

struct PackValidation {
  std::string pack_path;
  models::PackKind kind{models::PackKind::joint_motor};
  nlohmann::json pack;  ///< as read (parameters, std_error, at_bound, notes ...)
  double requirement{};
  std::vector<ValidatedRecord> records;
  /// The screening of each motor log scored (joint-motor and arm packs): what was excluded and
  /// why, drawn in the report.
  std::vector<LogScreening> screenings;
  double pooled_nmse{}, pooled_rms{};
  bool pass() const { return pooled_nmse >= requirement; }
  double margin() const { return pooled_nmse - requirement; }
  bool record_passes(const ValidatedRecord& r) const { return r.nmse >= requirement; }
  std::size_t records_failing() const;
  /// The verdict axo-validate's exit code follows: the pooled score and every record pass.
  bool every_verdict_passes() const { return pass() && records_failing() == 0; }
};

/// Motor logs (`docs/reference/formats.md`, `PATH@START:END` allowed) with a joint-motor pack.
PackValidation validate_joint_motor_pack(const std::string& pack_path,
                                         const std::vector<std::string>& logs);
/// SHOULDER_LOG:ELBOW_LOG pairs with an arm pack.
PackValidation validate_arm_pack(const std::string& pack_path,
                                 const std::vector<std::string>& pairs);
/// Session manifests with a muscle pack; only `validate` exercises unless all_exercises.
PackValidation validate_muscle_pack(const std::string& pack_path,
                                    const std::vector<std::string>& manifests, bool all_exercises);

/// The held-out data a validation is given, by kind.
struct ValidationData {
  std::vector<std::string> motor_logs;  ///< joint-motor packs
  std::vector<std::string> arm_pairs;   ///< arm packs: SHOULDER_LOG:ELBOW_LOG
  std::vector<std::string> sessions;    ///< muscle packs
  bool all_exercises{false};
};

/// Scores the pack on the data of its kind (the pack layer's PackKind): joint-motor packs on the
/// motor logs, arm packs on the arm pairs, muscle packs on the sessions. Given no data of its
/// kind, on the data there is, whose validator refuses the kind, naming it and the data.
/// `pack` is the pack read from `pack_path` (read_pack_file).
PackValidation validate_pack(const std::string& pack_path, const nlohmann::json& pack,
                             const ValidationData& data);

/// Every file a validation reads besides the packs: each motor log (without its `@START:END`), both
/// logs of each arm pair, and each session's files (session_files()), in the order given.
std::vector<std::string> validation_data_files(const std::vector<std::string>& motor_logs,
                                               const std::vector<std::string>& arm_pairs,
                                               const std::vector<std::string>& sessions);

}  // namespace axo::ident
