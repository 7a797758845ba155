// axo-controller-sim's report of one scenario: report.json (every figure and check) and a
// self-contained report.html (the verdict, the figures' table, the traces as inline SVG).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "axo/ident/scenarios/controller_scenarios.hpp"

namespace axo::ident {

/// The scenario's figures, checks and verdict, on top of `context` (the command's settings).
nlohmann::json controller_report_json(const ControllerScenarioResult& r,
                                      const nlohmann::json& context);
/// Writes DIR/report.json and DIR/report.html (figures by gnuplot, inline SVG).
void write_controller_report(const std::string& dir, const ControllerScenarioResult& r,
                             const nlohmann::json& context);

}  // namespace axo::ident
