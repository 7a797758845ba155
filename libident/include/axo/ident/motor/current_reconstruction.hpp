// Preprocessing of the logged current for the current monitor's lag
// (`axo/models/current_monitor.hpp`): its rate by central differences on the log's own clock, and
// the motor current rebuilt from it with a given monitor time constant.
#pragma once

#include <vector>

namespace axo::ident {

/// d(current)/dt at each sample: central differences inside, one-sided at the ends [A/s].
std::vector<double> current_rate_A_s(const std::vector<double>& time_s,
                                     const std::vector<double>& current_A);

/// i + tau di/dt at each sample (tau = 0 returns the logged current).
std::vector<double> motor_current_A(const std::vector<double>& current_A,
                                    const std::vector<double>& rate_A_s, double time_constant_s);

}  // namespace axo::ident
