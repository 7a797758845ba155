#include "axo/ident/validate/validation_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/validate/svg_plot.hpp"
#include "axo/models/hill_muscle.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "axo/models/pack/motor_parameter_table.hpp"
#include "axo/models/pack/muscle_parameters.hpp"

namespace axo::ident {

namespace fs = std::filesystem;

namespace {

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

std::string num(double v, int prec = 4) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

/// A unit kept on one line with its number ("N&nbsp;m").
std::string nbsp(const std::string& unit) {
  std::string out;
  for (char c : unit) out += c == ' ' ? std::string("&nbsp;") : std::string(1, c);
  return out;
}

/// The unit column of a parameter table: the one table's unit for a motor, link or muscle-set
/// field; "–" for a text value (no unit applies).
std::string parameter_unit(const std::string& name, const nlohmann::json& value) {
  if (!value.is_number()) return "–";
  const std::string motor = models::motor_parameter_unit(name);
  return motor.empty() ? models::muscle_set_field_unit(name) : motor;
}

/// Renders one record's figure with gnuplot into an SVG string.
std::string plot_svg(const ValidatedRecord& r, const fs::path& work, int index) {
  const fs::path data = work / ("r" + std::to_string(index) + ".dat");
  const fs::path script = work / ("r" + std::to_string(index) + ".gp");
  const fs::path svg = work / ("r" + std::to_string(index) + ".svg");
  const std::size_t n = r.measured.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 2000);  // at most ~2000 points a line
  {
    std::ofstream d(data);
    for (std::size_t k = 0; k < n; k += stride) {
      d << r.time_s[k] << ' ' << r.measured[k] << ' ' << r.modelled[k] << ' '
        << r.measured[k] - r.modelled[k];
      for (const auto& a : r.activation) d << ' ' << a[k];
      d << '\n';
    }
  }
  const bool acts = !r.activation.empty();
  // The zoom: a few seconds around the largest residual, at full resolution (its own data file),
  // so measured and modelled can be told apart where they overlap in the full trace.
  std::size_t worst = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (std::abs(r.measured[k] - r.modelled[k]) > std::abs(r.measured[worst] - r.modelled[worst]))
      worst = k;
  const double span = n > 1 ? r.time_s.back() - r.time_s.front() : 0.0;
  const double zoom_s = std::min(4.0, span);
  double z0 = n ? r.time_s[worst] - zoom_s / 2 : 0.0;
  if (n) z0 = std::clamp(z0, r.time_s.front(), r.time_s.back() - zoom_s);
  const fs::path zoom = work / ("z" + std::to_string(index) + ".dat");
  {
    std::ofstream d(zoom);
    for (std::size_t k = 0; k < n; ++k)
      if (r.time_s[k] >= z0 && r.time_s[k] <= z0 + zoom_s)
        d << r.time_s[k] << ' ' << r.measured[k] << ' ' << r.modelled[k] << '\n';
  }
  // Measured as a thin solid line drawn last (on top), modelled as a thicker dashed line beneath:
  // told apart by style as well as colour. Time axes end at the data.
  const char* model_style = " with lines lw 2.5 dt (6,3) lc rgb '#d62728' title 'model'";
  const char* measured_style = " with lines lw 1 lc rgb '#1f77b4' title 'measured'";
  const double rows = acts ? 3 : 2;
  std::ostringstream g;
  g << "set terminal svg size 1000," << (acts ? 760 : 560)
    << " font 'DejaVu Sans,11' background rgb 'white'\n"
    << "set output " << shell_quote(svg.string()) << "\n"
    << "set multiplot\nset grid\nset autoscale xfix\nset key top right opaque box\n"
    << "set size 0.68," << 1.0 / rows << "\nset origin 0," << 1.0 - 1.0 / rows << "\n"
    << "set lmargin 11\nset rmargin 2\nset title 'full record'\n"
    << "set ylabel '" << r.signal << " [" << r.unit << "]'\n"
    << "plot " << shell_quote(data.string()) << " using 1:3" << model_style << ", '' using 1:2"
    << measured_style << "\n"
    << "set size 0.32," << 1.0 / rows << "\nset origin 0.68," << 1.0 - 1.0 / rows << "\n"
    << "set lmargin 8\nset title sprintf('zoom: %.1f s around the largest residual', " << zoom_s
    << ")\nunset ylabel\nset key off\n"
    << "plot " << shell_quote(zoom.string()) << " using 1:3" << model_style << ", '' using 1:2"
    << measured_style << "\n"
    << "unset title\nset key top right opaque box\nset size 1," << 1.0 / rows << "\nset origin 0,"
    << 1.0 - 2.0 / rows << "\nset lmargin 11\nset rmargin 2\n"
    << "set ylabel 'residual [" << r.unit << "]'\n"
    << (acts ? "" : "set xlabel 'time [s]'\n") << "plot " << shell_quote(data.string())
    << " using 1:4 with lines lw 1 lc rgb '#555555' title 'measured - model'\n";
  if (acts) {
    g << "set origin 0,0\nset xlabel 'time [s]'\nset ylabel 'activation'\nset yrange [0:1]\nplot ";
    for (std::size_t m = 0; m < r.activation.size(); ++m)
      g << (m ? ", " : "") << shell_quote(data.string()) << " using 1:" << 5 + m
        << " with lines title '" << r.muscles[m] << "'";
    g << "\n";
  }
  g << "unset multiplot\n";
  std::ofstream(script) << g.str();
  return run_gnuplot_svg(script, svg, work / "gnuplot.err", "the plot of '" + r.name + "'");
}

/// The optimizer's convergence history when the pack carries one: `convergence` as a list of
/// numbers (best objective per generation) or of {"evaluations", "best_objective"} objects.
std::string convergence_svg(const nlohmann::json& conv, const fs::path& work, int index) {
  const fs::path data = work / ("c" + std::to_string(index) + ".dat");
  const fs::path script = work / ("c" + std::to_string(index) + ".gp");
  const fs::path svg = work / ("c" + std::to_string(index) + ".svg");
  {
    std::ofstream d(data);
    std::size_t k = 0;
    for (const auto& e : conv) {
      if (e.is_number())
        d << k << ' ' << e.get<double>() << '\n';
      else if (e.is_object())
        d << e.value("evaluations", static_cast<double>(k)) << ' ' << e.value("best_objective", NAN)
          << '\n';
      ++k;
    }
  }
  std::ofstream(script)
      << "set terminal svg size 960,360 font 'DejaVu Sans,11' background rgb 'white'\n"
      << "set output " << shell_quote(svg.string()) << "\nset grid\nset logscale y\n"
      << "set autoscale xfix\nset xlabel 'evaluations'\n"
      << "set ylabel 'best objective [N^2 m^2]' noenhanced\n"
      << "plot " << shell_quote(data.string())
      << " using 1:2 with lines lw 2 title 'best so far'\n";
  return run_gnuplot_svg(script, svg, work / "gnuplot.err", "the convergence plot");
}

}  // namespace

nlohmann::json screening_json(const PackValidation& p) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : p.screenings) out.push_back(to_json(s));
  return out;
}

/// One bar per screened log, its duration in grey, the excluded spans shaded red and the spans
/// where only the angle is invalid shaded amber; hand-drawn SVG (no data to plot, only spans).
std::string screening_svg(const PackValidation& p) {
  double longest = 0;
  for (const auto& s : p.screenings) longest = std::max(longest, s.duration_s);
  if (longest <= 0) return "";
  const int width = 960, left = 260, right = 20, row = 22;
  const double scale = (width - left - right) / longest;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\""
    << row * (p.screenings.size() + 1) + 10 << "\" font-family=\"DejaVu Sans\" font-size=\"11\">";
  int y = 0;
  for (const auto& s : p.screenings) {
    const std::string name = s.path.substr(s.path.find_last_of('/') + 1);
    o << "<text x=\"4\" y=\"" << y + 15 << "\">" << html_escape(name) << "</text>";
    o << "<rect x=\"" << left << "\" y=\"" << y + 4 << "\" width=\"" << s.duration_s * scale
      << "\" height=\"14\" fill=\"#ddd\"/>";
    for (const auto& f : s.findings)
      o << "<rect x=\"" << left + f.start_s * scale << "\" y=\"" << y + 4 << "\" width=\""
        << std::max(1.0, (f.end_s - f.start_s) * scale) << "\" height=\"14\" fill=\""
        << (f.excludes_velocity ? "#d62728" : "#ff9f1c") << "\" fill-opacity=\"0.75\"><title>"
        << html_escape(std::string(to_string(f.kind)) + ": " + f.reason) << "</title></rect>";
    y += row;
  }
  o << "<text x=\"" << left << "\" y=\"" << y + 15 << "\">0 s</text><text x=\""
    << width - right - 40 << "\" y=\"" << y + 15 << "\">" << num(longest, 3) << " s</text></svg>";
  return o.str();
}

nlohmann::json report_json(const std::vector<PackValidation>& v, const ReportContext& ctx) {
  nlohmann::json packs = nlohmann::json::array();
  for (const auto& p : v) {
    nlohmann::json recs = nlohmann::json::array();
    for (const auto& r : p.records) {
      nlohmann::json j = {{"name", r.name},
                          {"signal", r.signal},
                          {"unit", r.unit},
                          {"nmse", r.nmse},
                          {"rms", r.rms},
                          {"samples", r.measured.size()},
                          {"pass", p.record_passes(r)},
                          {"margin", r.nmse - p.requirement}};
      if (r.alignment) {
        j["alignment"] = {{"offset_s", r.alignment->offset_s},
                          {"source", r.offset_from_manifest ? "manifest" : "cross-correlation"}};
        if (!r.offset_from_manifest) {
          j["alignment"]["peak"] = r.alignment->peak;
          j["alignment"]["margin"] = r.alignment->margin;
        }
      }
      if (r.zero_fraction)
        j["kincom_zero_readings"] = {
            {"fraction", *r.zero_fraction},
            {"rms_where_read", r.rms_where_read ? nlohmann::json(*r.rms_where_read) : nullptr}};
      recs.push_back(j);
    }
    packs.push_back({{"path", p.pack_path},
                     {"kind", models::to_string(p.kind)},
                     {"checksum", p.pack.value("checksum", "")},
                     {"requirement", p.requirement},
                     {"pooled_nmse", p.pooled_nmse},
                     {"pooled_rms", p.pooled_rms},
                     {"unit", p.records.front().unit},
                     // The verdict: the pooled score and every record (as the console and the
                     // exit code); pooled_pass is the pooled score's alone.
                     {"pass", p.every_verdict_passes()},
                     {"pooled_pass", p.pass()},
                     {"margin", p.margin()},
                     {"records_failing", p.records_failing()},
                     {"records_scored", p.records.size()},
                     {"records", recs},
                     {"parameters", p.pack.value("parameters", nlohmann::json::object())},
                     {"std_error", p.pack.value("std_error", nlohmann::json::object())},
                     {"at_bound", p.pack.value("at_bound", nlohmann::json::array())},
                     {"screening", screening_json(p)}});
  }
  nlohmann::json out = {
      {"format", "axo-report"},
      {"version", 1},
      {"created", ctx.created},
      {"tool", {{"name", "axo-validate"}, {"version", AXO_VERSION}, {"command", ctx.command}}},
      {"inputs", to_json(hashed_inputs(ctx.inputs))},
      {"requirements",
       {{"mechanical_model_nmse", kMechanicalRequirement},
        {"joint_torque_nmse", kTorqueRequirement}}},
      {"packs", packs}};
  if (ctx.compare && v.size() == 2) {
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t k = 0; k < std::min(v[0].records.size(), v[1].records.size()); ++k)
      rows.push_back({{"name", v[0].records[k].name},
                      {"nmse_a", v[0].records[k].nmse},
                      {"nmse_b", v[1].records[k].nmse},
                      {"better", v[0].records[k].nmse >= v[1].records[k].nmse ? "a" : "b"}});
    out["comparison"] = {{"a", v[0].pack_path},
                         {"b", v[1].pack_path},
                         {"pooled_nmse_a", v[0].pooled_nmse},
                         {"pooled_nmse_b", v[1].pooled_nmse},
                         {"records", rows}};
  }
  return out;
}

namespace {

/// The page's head and the requirements the verdicts are against.
void html_head(std::ostringstream& h, const ReportContext& ctx) {
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>axo-validate "
       "report</title>\n"
    << "<style>body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:1100px}"
       "svg{max-width:100%;height:auto}"
       "table{border-collapse:collapse;margin:1em 0;max-width:100%}td,th{border:1px solid "
       "#bbb;padding:.3em .6em;text-align:right}td.path{overflow-wrap:anywhere}"
       "th{background:#eee}td.l,th.l{text-align:left}.pass{color:#0a0;font-weight:bold}.fail{color:"
       "#c00;font-weight:bold}"
       "figure{margin:1em "
       "0}figcaption{font-size:90%;color:#333}.bound{color:#c60}</style></head><body>\n"
    << "<h1>axo-validate report</h1>\n<p>Created " << html_escape(ctx.created) << " by <code>"
    << html_escape(ctx.command)
    << "</code>. NMSE fitness E = 1 - |x - x&#770;|&sup2; / |x - mean(x)|&sup2; "
    << "(docs/reference/model.md#fit-metric); requirements: mechanical model E &ge; 0.8 (thesis "
       "3.2.2), "
       "joint-torque "
       "estimate E &ge; 0.75 (3.2.3).</p>\n<h2>Verdict</h2>\n<table><tr><th class=l>pack</th><th "
       "class=l>kind</th>"
       "<th>records</th><th>pooled NMSE</th><th>requirement</th><th>margin</th><th>worst "
       "record</th>"
       "<th>RMS error</th><th>verdict</th></tr>\n";
}

/// One row of the verdict table per pack. Pooled figures can hide a record that fails (a
/// flexion/extension pair pools the sign of the exercise): the verdict says so.
void verdict_rows(std::ostringstream& h, const std::vector<PackValidation>& v) {
  for (const auto& p : v) {
    const ValidatedRecord* worst = &p.records.front();
    int failing = 0;
    for (const auto& r : p.records) {
      if (r.nmse < worst->nmse) worst = &r;
      failing += r.nmse < p.requirement;
    }
    // The console's words: one verdict everywhere.
    const std::string verdict = !p.pass() ? "fail>FAIL"
                                : failing ? "fail>FAIL (pooled passes, " + std::to_string(failing) +
                                                " of " + std::to_string(p.records.size()) +
                                                " records fail)"
                                          : "pass>PASS";
    h << "<tr><td class=\"l path\">" << html_escape(p.pack_path) << "</td><td class=l>"
      << models::to_string(p.kind) << "</td><td>" << p.records.size() << "</td><td>"
      << num(p.pooled_nmse) << "</td><td>" << num(p.requirement, 3) << "</td><td>"
      << (p.margin() >= 0 ? "+" : "") << num(p.margin(), 3) << "</td><td>"
      << html_escape(worst->name) << " " << num(worst->nmse) << "</td><td>" << num(p.pooled_rms, 3)
      << "&nbsp;" << nbsp(p.records.front().unit) << "</td><td class=" << verdict << "</td></tr>\n";
  }
  h << "</table>\n";
}

void comparison_table(std::ostringstream& h, const nlohmann::json& j,
                      const std::vector<PackValidation>& v) {
  if (!j.contains("comparison")) return;
  h << "<h2>Comparison</h2><table><tr><th class=l>record</th><th>NMSE A</th><th>NMSE "
       "B</th><th>better</th></tr>\n";
  for (const auto& r : j["comparison"]["records"])
    h << "<tr><td class=l>" << html_escape(r["name"]) << "</td><td>" << num(r["nmse_a"])
      << "</td><td>" << num(r["nmse_b"]) << "</td><td>" << r["better"].get<std::string>()
      << "</td></tr>\n";
  h << "<tr><th class=l>pooled</th><th>" << num(j["comparison"]["pooled_nmse_a"]) << "</th><th>"
    << num(j["comparison"]["pooled_nmse_b"])
    << "</th><th></th></tr></table>\n<p>A = " << html_escape(v[0].pack_path)
    << ", B = " << html_escape(v[1].pack_path) << "</p>\n";
}

/// Every scalar of a pack's parameters with its standard error and bound flag, as the pack states
/// them (nested objects and arrays by their path).
void parameter_rows(std::ostringstream& h, const nlohmann::json& o, const std::string& pre,
                    const nlohmann::json& se, const std::vector<std::string>& bounds) {
  for (const auto& [k, val] : o.items()) {
    const std::string name = pre.empty() ? k : pre + "." + k;
    if (val.is_object()) {
      parameter_rows(h, val, name, se, bounds);
      continue;
    }
    if (val.is_array()) {
      for (std::size_t i = 0; i < val.size(); ++i)
        if (val[i].is_object())
          parameter_rows(h, val[i], name + "[" + std::to_string(i) + "]", se, bounds);
      continue;
    }
    std::string shown = val.is_number() ? num(val.get<double>(), 6) : val.dump();
    std::string err = "-";
    if (se.contains(k) && se[k].is_number()) err = num(se[k].get<double>(), 3);
    const bool at = std::find(bounds.begin(), bounds.end(), k) != bounds.end();
    h << "<tr><td class=l>" << html_escape(name) << "</td><td>" << html_escape(shown)
      << "</td><td class=l>" << html_escape(parameter_unit(k, val)) << "</td><td>" << err
      << "</td><td class=l>"
      << (at ? "<span class=bound>at a bound: a limit, not an estimate</span>" : "")
      << "</td></tr>\n";
  }
}

/// A muscle pack's 13 parameters, one column per muscle.
void muscle_parameter_table(std::ostringstream& h, const PackValidation& p,
                            const nlohmann::json& params, const nlohmann::json& se,
                            const std::vector<std::string>& bounds) {
  h << "</table>\n<table><tr><th class=l>muscle</th>";
  for (const auto& mu : params["muscles"])
    h << "<th>" << html_escape(mu.value("name", "?")) << " (band " << mu["channel"].value("band", 0)
      << ", pod " << mu["channel"].value("pod", 0) << ")</th>";
  h << "</tr>\n";
  for (const models::HillParameterInfo& f : models::kHillParameterTable) {
    const char* k = f.name;
    h << "<tr><td class=l>" << k << " [" << f.unit << "]</td>";
    for (const auto& mu : params["muscles"]) {
      const std::string full = mu.value("name", "?") + "." + k;
      h << "<td>" << (mu.contains(k) && mu[k].is_number() ? num(mu[k].get<double>(), 5) : "-");
      if (se.contains(full) && se[full].is_number())
        h << " &plusmn; " << num(se[full].get<double>(), 2);
      if (std::find(bounds.begin(), bounds.end(), full) != bounds.end())
        h << " <span class=bound>(at a bound)</span>";
      for (const auto& q : p.pack.value("poorly_identifiable", nlohmann::json::array()))
        if (q == full) h << " <span class=bound>(poorly identified)</span>";
      h << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<p>&plusmn;: marginal standard error (local); <i>at a bound</i>: a limit, "
       "not an estimate; <i>poorly identified</i>: the data do not place it within half its "
       "search range (see the pack's notes)</p>\n<table>";
}

/// The pack's parameters with standard errors and bound flags, as the pack states them.
void parameter_tables(std::ostringstream& h, const PackValidation& p) {
  const nlohmann::json& params = p.pack.value("parameters", nlohmann::json::object());
  const nlohmann::json& se = p.pack.value("std_error", nlohmann::json::object());
  std::vector<std::string> bounds;
  for (const auto& b : p.pack.value("at_bound", nlohmann::json::array()))
    bounds.push_back(b.value("name", ""));
  h << "<table><tr><th class=l>parameter</th><th>value</th><th class=l>unit</th><th>standard "
       "error</th><th class=l>note</th></tr>\n";
  if (p.kind == models::PackKind::muscle && params.contains("muscles") &&
      params["muscles"].is_array()) {
    nlohmann::json top = params;
    top.erase("muscles");
    parameter_rows(h, top, "", se, bounds);
    muscle_parameter_table(h, p, params, se, bounds);
  } else {
    parameter_rows(h, params, "", se, bounds);
  }
  h << "</table>\n";
}

/// The optimizer's convergence history and the pack's notes.
void convergence_and_notes(std::ostringstream& h, const PackValidation& p, const fs::path& work,
                           int& fig) {
  if (p.pack.contains("convergence") && p.pack["convergence"].is_array() &&
      !p.pack["convergence"].empty())
    h << "<figure class=plot data-record=\"convergence\">"
      << convergence_svg(p.pack["convergence"], work, fig++)
      << "<figcaption>The optimizer's convergence history, as the pack records "
         "it.</figcaption></figure>\n";
  for (const auto& note : p.pack.value("notes", nlohmann::json::array()))
    if (note.is_string()) h << "<p class=note>" << html_escape(note.get<std::string>()) << "</p>\n";
}

/// Each log's time line and findings, with the zeros read from it.
void screening_section(std::ostringstream& h, const PackValidation& p) {
  if (p.screenings.empty()) return;
  h << "<h3>Screening</h3>\n<figure class=screening>" << screening_svg(p)
    << "<figcaption>Each log's time line: red, spans excluded from the scores (end-stop "
       "contacts and stalls with their settling, failed runs, clock gaps); amber, spans "
       "where only the angle is invalid (the sensor past its range).</figcaption></figure>\n"
    << "<table><tr><th class=l>log</th><th class=l>finding</th><th>from [s]</th><th>to "
       "[s]</th><th class=l>reason</th></tr>";
  std::size_t shown = 0;
  for (const auto& s : p.screenings) {
    const std::string name = s.path.substr(s.path.find_last_of('/') + 1);
    h << "<tr><td class=l>" << html_escape(name) << "</td><td class=l>velocity zero</td><td>"
      << "</td><td></td><td class=l>" << num(s.velocity_zero.rad_s, 4) << " rad/s ("
      << html_escape(s.velocity_zero.method) << ")"
      << (s.velocity_zero.warning.empty() ? "" : ": " + html_escape(s.velocity_zero.warning))
      << "</td></tr>";
    if (s.current_zero.A)
      h << "<tr><td class=l>" << html_escape(name) << "</td><td class=l>current zero</td><td>"
        << "</td><td></td><td class=l>" << num(*s.current_zero.A, 4) << " A over "
        << s.current_zero.rows << " rows at rest with nothing commanded"
        << (s.current_zero.warning.empty() ? "" : ": " + html_escape(s.current_zero.warning))
        << "</td></tr>";
    for (const auto& f : s.findings) {
      h << "<tr><td class=l>" << html_escape(name) << "</td><td class=l>" << to_string(f.kind)
        << "</td><td>" << num(f.start_s, 4) << "</td><td>" << num(f.end_s, 4) << "</td><td class=l>"
        << html_escape(f.reason) << "</td></tr>";
      ++shown;
    }
  }
  h << "</table>\n";
  if (shown == 0) h << "<p>No findings: every log was scored whole.</p>\n";
}

/// Each record's figures and plot.
void record_sections(std::ostringstream& h, const PackValidation& p, const fs::path& work,
                     int& fig) {
  for (const auto& r : p.records) {
    h << "<h3>" << html_escape(r.name) << "</h3>\n<p>NMSE " << num(r.nmse) << " ("
      << (r.nmse >= p.requirement ? "<span class=pass>pass</span>" : "<span class=fail>fail</span>")
      << " against " << num(p.requirement, 3) << "), RMS error " << num(r.rms, 3) << " " << r.unit
      << ".";
    if (r.zero_fraction && *r.zero_fraction > 0) {
      h << " The Kin-Com read 0 N on " << num(100 * *r.zero_fraction, 3)
        << " % of the samples (the wearer not pushing the pad; the model is scored against 0 "
           "there)";
      if (r.rms_where_read)
        h << "; RMS error where it read " << num(*r.rms_where_read, 3) << " " << r.unit;
      h << ".";
    }
    if (r.alignment) {
      if (r.offset_from_manifest)
        h << " Kin-Com start " << num(r.alignment->offset_s, 5)
          << " s after the first EMG sample (from the manifest).";
      else
        h << " Kin-Com start found at " << num(r.alignment->offset_s, 5)
          << " s after the first EMG sample, peak " << num(r.alignment->peak)
          << ", margin over the next peak " << num(r.alignment->margin, 3) << ".";
    }
    h << "</p>\n<figure class=plot data-record=\"" << html_escape(r.name) << "\">"
      << plot_svg(r, work, fig++) << "<figcaption>" << html_escape(r.signal)
      << ": measured (solid, on top) and modelled (dashed), the full record and a zoom on its "
         "largest residual; the residual below"
      << (r.activation.empty() ? "" : ", muscle activations at the bottom")
      << ".</figcaption></figure>\n";
  }
}

/// The self-check the headless test reads.
void page_script(std::ostringstream& h) {
  h << "<script>\n// Self-check for the headless test: every figure holds a drawn SVG.\n"
       "window.addEventListener('load',function(){var "
       "f=document.querySelectorAll('figure.plot'),ok=0;"
       "f.forEach(function(x){var "
       "s=x.querySelector('svg');if(s&&s.querySelectorAll('path').length>0&&"
       "s.getBoundingClientRect().width>0)ok++;});document.body.setAttribute('data-plots',ok+'/"
       "'+f.length);\n"
       // ... and the page fits the window: no horizontal scroll, no table wider than its box.
       "var d=document.documentElement,wide=[];document.querySelectorAll('table').forEach("
       "function(t,i){if(t.getBoundingClientRect().right>d.clientWidth+1)wide.push('table'+i);});"
       "if(d.scrollWidth>d.clientWidth)wide.push('page '+d.scrollWidth+'px');"
       "document.body.setAttribute('data-layout',wide.length?'overflows: '+wide.join(', '):"
       "'fits '+d.clientWidth+'px');});\n"
       "</script>\n</body></html>\n";
}

}  // namespace

void write_report(const std::string& dir, const std::vector<PackValidation>& v,
                  const ReportContext& ctx) {
  if (!gnuplot_available())
    throw std::runtime_error("gnuplot not found: install gnuplot-nox (scripts/setup.sh does)");
  prepare_output_folder(dir);
  const fs::path work = fs::temp_directory_path() / ("axo-report-" + std::to_string(::getpid()));
  fs::create_directories(work);
  const nlohmann::json j = report_json(v, ctx);
  std::ostringstream h;
  html_head(h, ctx);
  verdict_rows(h, v);
  comparison_table(h, j, v);
  int fig = 0;
  for (const auto& p : v) {
    h << "<h2>" << html_escape(p.pack_path) << " (" << models::to_string(p.kind) << ")</h2>\n";
    parameter_tables(h, p);
    convergence_and_notes(h, p, work, fig);
    screening_section(h, p);
    record_sections(h, p, work, fig);
  }
  page_script(h);
  write_file_atomically((fs::path(dir) / "report.json").string(), j.dump(2) + "\n");
  write_file_atomically((fs::path(dir) / "report.html").string(), h.str());
  fs::remove_all(work);
}

}  // namespace axo::ident
