// The thesis's requirements on what a pack predicts on held-out recordings (NMSE,
// docs/reference/model.md#fit-metric): the one place these figures are written.
#pragma once

namespace axo::ident {

inline constexpr double kMechanicalRequirement = 0.8;  ///< motor and arm velocity, thesis 3.2.2
inline constexpr double kTorqueRequirement = 0.75;     ///< joint-torque estimate, thesis 3.2.3

}  // namespace axo::ident
