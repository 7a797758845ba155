// What a file is and a one-line summary of it (axo-inspect): the kind is told from the file's
// first line by the formats' own header constants (motor_log.hpp, input_log.hpp, myo_log.hpp,
// kincom_export.hpp, arm_log_format.hpp, session_manifest.hpp, the pack envelope), then the file
// is read by its strict reader, which throws InputError naming the file and line.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "axo/ident/io/motor_log.hpp"

namespace axo::ident {

/// What axo-inspect prints of a file and what its --json gives: the same figures, once as the
/// line a person reads (numbers to the precision that matters) and once as JSON (exact doubles, SI
/// units in the key names): {"file", "kind", "summary", "figures": {...}}.
struct FileSummary {
  std::string text;
  nlohmann::json json;
};

FileSummary describe_file(const std::string& path, AngleUnitChoice unit = AngleUnitChoice::detect);

/// "<name>: <kind>, <size, span, rate and ranges>" of a motor, input, controller, Myo EMG or IMU
/// log, a Kin-Com export, a session manifest or a pack (its checksum checked). A file of no known
/// kind is read as a motor log (whose reader then names the problem).
/// describe_file(path, unit).text.
std::string summarize_file(const std::string& path, AngleUnitChoice unit = AngleUnitChoice::detect);

}  // namespace axo::ident
