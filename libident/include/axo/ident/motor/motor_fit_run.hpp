// One run of axo-fit-motor as a library call: the logs read (with their `@START:END` windows),
// the fits, the pack with its provenance (every input hashed), and the summary a person reads.
// `joint`: the two-stage fit of the thesis and, unless turned off, the one-stage fit beside it;
// `arm`: the full-arm refit from two joint-motor packs on two-joint logs.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/ident/motor/motor_pack.hpp"

namespace axo::ident {

struct MotorFitOutcome {
  nlohmann::json pack;  ///< sealed
  std::string summary;  ///< parameters with their errors, bound flags, the NMSE table
};

struct JointFitRequest {
  models::JointId joint{models::JointId::elbow};
  std::vector<std::string> fit_logs, validate_logs;  ///< LOG or LOG\@START:END
  bool one_stage{true};
  /// The pack's parameters; unset: the better-validating fit, or the one-stage fit without
  /// validation logs.
  std::optional<JointFitMethod> method;
  bool check_joint{true};  ///< refuse logs that look like the other joint's
  MotorFitConfig config;
  Provenance provenance;  ///< tool, command, time; the logs are added to its inputs
};

MotorFitOutcome run_joint_fit(JointFitRequest request);

struct ArmRefitRequest {
  std::string shoulder_pack, elbow_pack;
  std::vector<std::string> fit_pairs, validate_pairs;  ///< SHOULDER_LOG:ELBOW_LOG
  AngleUnitChoice unit{AngleUnitChoice::detect};
  bool check_pairs{true};  ///< refuse a pair whose first log does not carry the arm's weight
  MotorFitConfig config;
  Provenance provenance;  ///< the logs and both packs are added to its inputs
};

MotorFitOutcome run_arm_refit(ArmRefitRequest request);

}  // namespace axo::ident
