#include "axo/ident/muscle/calibration_settings.hpp"

#include <algorithm>
#include <stdexcept>

#include "axo/ident/muscle/muscle_fit_config.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"

namespace axo::ident {

CalibrationRunSettings default_calibration_settings(const std::string& method,
                                                    const std::string& model,
                                                    const OptimizerSettings& search) {
  check_muscle_model(model);
  CalibrationRunSettings s;
  static_cast<OptimizerSettings&>(s) = search;
  s.method = optimization_method(method).name;
  s.starts = optimization_method(method).default_starts;
  return s;
}

CalibrationRunSettings default_calibration_settings(const std::string& method,
                                                    const std::string& model) {
  check_muscle_model(model);
  return default_calibration_settings(method, model, load_muscle_fit_config(model).search);
}

CalibrationRunSettings calibration_settings(const std::string& method, const std::string& model,
                                            const CalibrationOverrides& o,
                                            const OptimizerSettings& search) {
  CalibrationRunSettings s = default_calibration_settings(method, model, search);
  if (o.starts > 0) s.starts = o.starts;
  if (o.generations > 0) s.pso.generations = o.generations;
  if (o.evaluations > 0) {
    s.cmaes.max_evaluations = o.evaluations;
    s.evaluations = o.evaluations;
  }
  s.pso.particles = o.particles;
  s.pso.neighbours = std::min(s.pso.neighbours, s.pso.particles - 1);
  if (o.polish_iterations > 0) s.polish_iterations = o.polish_iterations;
  s.seed = o.seed;
  s.threads = o.threads;
  return s;
}

CalibrationRunSettings calibration_settings(const std::string& method, const std::string& model,
                                            const CalibrationOverrides& o) {
  check_muscle_model(model);
  return calibration_settings(method, model, o, load_muscle_fit_config(model).search);
}

nlohmann::json optimizer_record(const CalibrationRunSettings& s) {
  const OptimizationMethod& m = optimization_method(s.method);
  nlohmann::json out = {{"name", m.name}, {"starts", s.starts}, {"seed", s.seed}};
  nlohmann::json algorithms = nlohmann::json::array();
  for (const auto& a : m.build(s)) {
    algorithms.push_back(a->name());
    const nlohmann::json settings = a->settings();  // items() of a temporary would dangle
    for (const auto& [k, v] : settings.items()) out[k] = v;
  }
  out["algorithms"] = algorithms;
  return out;
}

std::string method_description(const CalibrationRunSettings& s) {
  return optimization_method(s.method).description;
}

bool method_polishes(const CalibrationRunSettings& s) {
  for (const auto& a : optimization_method(s.method).build(s))
    if (dynamic_cast<const LevenbergMarquardt*>(a.get())) return true;
  return false;
}

}  // namespace axo::ident
