// The solvers' own log lines (Ceres logs through glog) kept off the terminal.
#pragma once

namespace axo::ident {

/// Silences Ceres' own log lines (glog) on the terminal: rank deficiency and other solver
/// findings are reported by the tools themselves, in the pack and the summary.
void quiet_solver_logging();

}  // namespace axo::ident
