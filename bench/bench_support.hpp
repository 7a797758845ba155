// What axo-bench's subcommands share: the clock, timing loops, the simulated sessions they run
// on, and the figures every table reports (validation NMSE, the kernel's cost).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "axo/ident/muscle/muscle_calibration.hpp"
#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/synth/synthetic_session.hpp"

namespace axo::bench {

using Clock = std::chrono::steady_clock;
/// Seconds since t0.
double since(Clock::time_point t0);

/// Pooled NMSE of the validation exercises for the parameters x (NaN when x is infeasible).
double validation_nmse(const ident::FastMuscleObjective& obj, const ident::CalibrationData& data,
                       const std::vector<double>& x);

/// Nanoseconds per (grid sample x muscle) of one batched evaluation on one core.
double kernel_cost(const ident::FastMuscleObjective& obj, const ident::ReferenceMuscleObjective& p,
                   std::uint64_t seed);

/// The first time the trace (seconds, value) is at or below `level`.
std::optional<double> time_to(const std::vector<std::pair<double, double>>& trace, double level);

/// Seconds per call of f, repeated for at least a second.
double seconds_per_call(const std::function<void()>& f);

/// A simulated session written under `work` (true offsets), its manifest's path.
std::string bench_session(const std::string& work, const std::string& name,
                          const runtime::MuscleRuntimeConfig& truth,
                          const std::vector<ident::SessionExerciseSpec>& exercises,
                          std::uint64_t seed);

double median(std::vector<double> v);

}  // namespace axo::bench
