#include "axo/ident/scenarios/scenario_report.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/validate/svg_plot.hpp"

namespace axo::ident {

namespace fs = std::filesystem;

nlohmann::json controller_report_json(const ControllerScenarioResult& r,
                                      const nlohmann::json& context) {
  nlohmann::json j = context;
  j["scenario"] = to_string(r.scenario);
  j["mismatch"] = r.mismatch;
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  const char* names[2] = {"shoulder", "elbow"};
  for (int k = 0; k < 2; ++k) {
    const JointFigures& f = r.joint[k];
    j["joints"][names[k]] = {{"target_rad", f.target_rad},
                             {"overshoot_rad", num(f.overshoot_rad)},
                             {"settling_time_s", num(f.settling_time_s)},
                             {"steady_state_error_rad", num(f.steady_state_error_rad)}};
  }
  std::vector<std::string> failed;
  for (const auto& [name, ok] : controller_checks(r)) {
    j["checks"][name] = ok;
    if (!ok) failed.push_back(name);
  }
  j["verdict"] = failed.empty() ? "pass" : "fail";
  j["failed_checks"] = failed;
  j["checks_tolerance"] = {{"no_overshoot_rad", kNoOvershootTolerance_rad},
                           {"zero_steady_state_error_rad", kZeroSteadyStateErrorTolerance_rad},
                           {"load_share_required", kRequiredLoadShare}};
  if (r.load_share) j["load_share"] = *r.load_share;
  if (r.estimator_nmse) j["estimator_torque_nmse"] = *r.estimator_nmse;
  const auto& st = r.run.stats;
  j["run"] = {{"stopped", arm::to_string(r.run.reason)},
              {"ticks", st.ticks},
              {"max_abs_current_A", {st.max_abs_current_A[0], st.max_abs_current_A[1]}}};
  j["notes"] = r.notes;
  return j;
}

namespace {
std::string join_names(const nlohmann::json& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n.get<std::string>();
  return out;
}
}  // namespace

void write_controller_report(const std::string& dir, const ControllerScenarioResult& r,
                             const nlohmann::json& context) {
  if (!gnuplot_available())
    throw std::runtime_error("gnuplot not found: install gnuplot-nox (scripts/setup.sh does)");
  fs::create_directories(dir);
  check_folder_writable(dir);
  const fs::path work =
      fs::temp_directory_path() / ("axo-controller-report-" + std::to_string(::getpid()));
  fs::create_directories(work);
  const nlohmann::json j = controller_report_json(r, context);
  auto fmt = [](const nlohmann::json& v, int prec = 4) {
    if (!v.is_number()) return std::string("-");
    char b[48];
    std::snprintf(b, sizeof b, "%.*g", prec, v.get<double>());
    return std::string(b);
  };
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>axo-controller-sim "
       "report</title>\n<style>body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:"
       "1100px}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid "
       "#bbb;padding:.3em "
       ".6em;text-align:right}th{background:#eee}td.l,th.l{text-align:left}.pass{color:#0a0;"
       "font-weight:bold}.fail{color:#c00;font-weight:bold}figure{margin:1em 0}</style></head>"
       "<body>\n<h1>axo-controller-sim: "
    << to_string(r.scenario) << "</h1>\n<p>Plant dynamics x " << fmt(1.0 + r.mismatch)
    << " against the arm pack; the loop is axo-arm's own (" << j["run"]["ticks"].get<long>()
    << " ticks at 200 Hz, stopped: " << j["run"]["stopped"].get<std::string>()
    << ").</p>\n<p class=verdict>Verdict: <b class="
    << (j["verdict"] == "pass" ? "pass>PASS" : "fail>FAIL") << "</b>"
    << (j["failed_checks"].empty() ? std::string(": every check met")
                                   : ": not met: " + join_names(j["failed_checks"]))
    << ".</p>\n<table><tr><th class=l>joint</th><th>target [rad]</th><th>overshoot [rad]</th>"
       "<th>settling time (2 %) [s]</th><th>steady-state error [rad]</th><th>no overshoot "
       "(&le; "
    << fmt(kNoOvershootTolerance_rad, 3) << " rad)</th><th>zero steady-state error (&le; "
    << fmt(kZeroSteadyStateErrorTolerance_rad, 3) << " rad)</th></tr>\n";
  for (const char* n : {"shoulder", "elbow"}) {
    const auto& f = j["joints"][n];
    h << "<tr><td class=l>" << n << "</td><td>" << fmt(f["target_rad"]) << "</td><td>"
      << fmt(f["overshoot_rad"]) << "</td><td>" << fmt(f["settling_time_s"]) << "</td><td>"
      << fmt(f["steady_state_error_rad"]) << "</td>";
    for (const char* what : {"_no_overshoot", "_zero_steady_state_error"}) {
      const std::string check = std::string(n) + what;
      h << "<td>";
      if (j["checks"].contains(check))
        h << (j["checks"][check].get<bool>() ? "<span class=pass>PASS</span>"
                                             : "<span class=fail>FAIL</span>");
      else
        h << "-";
      h << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (r.load_share)
    h << "<p>Load share carried by the arm: <b>" << fmt(100 * *r.load_share, 3)
      << " %</b> (requirement 50 %, thesis 3.2.4): "
      << (*r.load_share >= kRequiredLoadShare ? "<span class=pass>PASS</span>"
                                              : "<span class=fail>FAIL</span>")
      << ".</p>\n";
  if (r.estimator_nmse)
    h << "<p>Estimated against true wearer torque: NMSE " << fmt(*r.estimator_nmse) << ".</p>\n";
  const bool with_wearer = r.scenario != ControllerScenario::trajectory;
  std::vector<PlotPanel> panels{
      {"shoulder [rad]",
       {{"true angle", r.theta_rad[0], "#1f77b4", ""},
        {with_wearer ? "hold" : "reference", r.reference_rad[0], "#d62728", "2"}}},
      {"elbow [rad]",
       {{"true angle", r.theta_rad[1], "#1f77b4", ""},
        {with_wearer ? "wearer's intent" : "reference", r.reference_rad[1], "#d62728", "2"}}},
      {"current [A]",
       {{"shoulder", r.current_A[0], "#2ca02c", ""}, {"elbow", r.current_A[1], "#9467bd", ""}}}};
  if (with_wearer) {
    PlotPanel p{"elbow torque [N m]",
                {{"wearer (true)", r.wearer_torque_Nm, "#1f77b4", ""},
                 {"estimated", r.estimated_torque_Nm, "#d62728", "2"}}};
    if (r.load_share) p.lines.push_back({"load", r.load_torque_Nm, "#7f7f7f", "3"});
    panels.push_back(p);
  }
  h << "<figure class=plot data-record=\"" << to_string(r.scenario) << "\">"
    << render_svg_plot(r.time_s, panels, work, "scenario")
    << "<figcaption>True joint angles against the reference (or the wearer's intent), the "
       "currents commanded"
    << (with_wearer ? ", and the wearer's elbow torque with the on-arm estimate" : "")
    << ".</figcaption></figure>\n";
  for (const auto& n : r.notes) h << "<p class=note>" << n << "</p>\n";
  h << "</body></html>\n";
  write_file_atomically((fs::path(dir) / "report.json").string(), j.dump(2) + "\n");
  write_file_atomically((fs::path(dir) / "report.html").string(), h.str());
  fs::remove_all(work);
}

}  // namespace axo::ident
