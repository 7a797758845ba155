// Which joint a set of logs came from, checked against what the user said, so that a swapped
// argument is refused rather than fitted into a pack the controller would trust.
//
// - Bench logs: the fitted acceleration per ampere k_t/J and the Coulomb current tau_c/k_t are
//   joint properties (the shoulder drives 3x the elbow's inertia and needs twice its current to
//   break away: thesis Tables 6.2, 6.3, 7.2). The fit is refused when it lies closer, in log
//   distance over both, to the other joint's reference values than to the claimed joint's.
// - Two-joint logs: the shoulder carries the arm's weight, so its mean current is far from zero
//   (0.36-0.78 A in the thesis's both/ logs) while the elbow's averages out (under 0.03 A). A pair
//   whose second log has the larger mean current magnitude is refused as swapped. (This assumes
//   the shoulder does not hang straight down on average, where its gravity current would average
//   out too; the thesis's tests and the simulated ones hold the arm out.)
#pragma once

#include <optional>
#include <string>

#include "axo/models/joint_motor.hpp"

namespace axo::ident {

struct ArmFitRecord;

/// Why `fitted` does not look like `claimed` (a sentence naming both joints' values), if it
/// does not.
std::optional<std::string> joint_mismatch(models::JointId claimed,
                                          const models::JointMotor<double>& fitted);

/// Why `record` looks like an elbow log given as the shoulder's (and the reverse), if it does.
std::optional<std::string> swapped_pair(const ArmFitRecord& record);

}  // namespace axo::ident
