// What a muscle calibration runs: the method and its algorithms' settings, the starts, the seed,
// the threads; the tool's defaults (the method's starts and the configuration's tuned search
// settings, configs/fit-muscle.json `search`) and the user's overrides; the record of it all that
// a pack and a checkpoint carry.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "axo/ident/optim/methods.hpp"

namespace axo::ident {

/// What a calibration runs: the method (optim/methods.hpp: "cmaes-lm", the default of
/// axo-fit-muscle; "pso-lm"; "pso"; "nlopt") with its algorithms' settings, the number of starts,
/// the seed and the threads.
struct CalibrationRunSettings : OptimizerSettings {
  std::string method{"cmaes-lm"};  ///< the first of optimization_methods(), the tool's default
  int starts{200};                 ///< the thesis's multistart
  std::uint64_t seed{1};
  int threads{1};
  /// Optional, not part of the result: sees the best objective of the current start after every
  /// generation or iteration (axo-bench's time-to-precision figures).
  std::function<void(double best_objective)> on_generation;
};

/// axo-fit-muscle's defaults for a method and model (one place for both the tool and axo-bench):
/// the method's starts (optim/methods.hpp: the thesis's 200 for pso and nlopt, 1 for the polished
/// methods) and the algorithms' settings of `search`, the configuration's `search.MODEL`
/// (configs/fit-muscle.json; why those values: docs/results/calibration-speed.md). Throws
/// std::invalid_argument for an unknown method or model.
CalibrationRunSettings default_calibration_settings(const std::string& method,
                                                    const std::string& model,
                                                    const OptimizerSettings& search);
/// The same with the built-in configuration's search settings.
CalibrationRunSettings default_calibration_settings(const std::string& method,
                                                    const std::string& model);

/// What a user sets (axo-fit-muscle's options); 0 means the method's default.
struct CalibrationOverrides {
  int starts{0};
  int generations{0};   ///< PSO
  long evaluations{0};  ///< CMA-ES, and the methods counted in evaluations
  int particles{PsoSettings{}.particles};
  int polish_iterations{0};  ///< 0: the configuration's (search.MODEL.polish.iterations)
  std::uint64_t seed{1};
  int threads{1};
};

/// default_calibration_settings(method, model, search) with the user's overrides (a PSO ring
/// never wider than the swarm).
CalibrationRunSettings calibration_settings(const std::string& method, const std::string& model,
                                            const CalibrationOverrides& overrides,
                                            const OptimizerSettings& search);
/// The same with the built-in configuration's search settings.
CalibrationRunSettings calibration_settings(const std::string& method, const std::string& model,
                                            const CalibrationOverrides& overrides);

/// The method, its algorithms and every setting the result depends on, by name (with the starts
/// and the seed): the pack's `optimizer` block and the checkpoint's identity.
nlohmann::json optimizer_record(const CalibrationRunSettings& s);
/// The method in words ("our CMA-ES, then Ceres LM polish").
std::string method_description(const CalibrationRunSettings& s);
/// True when the method ends in the least-squares polish (its result then has standard errors).
bool method_polishes(const CalibrationRunSettings& s);

}  // namespace axo::ident
