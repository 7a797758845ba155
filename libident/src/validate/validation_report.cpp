#include "axo/ident/validate/validation_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/validate/svg_plot.hpp"
#include "axo/ident/validate/verdict_explanation.hpp"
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

/// A path or record name that wraps only after its separators ('/', ':', '_'), never inside a
/// word: <wbr> after each, in an escaped name.
std::string wrap_at_separators(const std::string& s) {
  std::string out;
  for (char c : s) {
    out += html_escape(std::string(1, c));
    if (c == '/' || c == ':' || c == '_') out += "<wbr>";
  }
  return out;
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

/// A full record of more than three samples per pixel column is drawn as a min/max envelope over
/// as many buckets as the plot has pixels across (about 680), not as a line through every
/// sample: a line through 6000 samples of two signals is a solid band, and decimating aliases.
constexpr std::size_t kEnvelopeBuckets = 680;

// Measured as a thin solid line drawn last (on top), modelled as a thicker dashed line beneath:
// told apart by style as well as colour.
constexpr const char* kModelStyle = " with lines lw 2.5 dt (6,3) lc rgb '#d62728' title 'model'";
constexpr const char* kMeasuredStyle = " with lines lw 1 lc rgb '#1f77b4' title 'measured'";

/// Writes the full record's data file: per sample (time, measured, modelled, residual,
/// activations) or, for a long record, per bucket (mid time, then min and max of measured,
/// modelled and residual, then the activations' bucket maxima). Returns whether it is an
/// envelope.
bool write_record_data(const ValidatedRecord& r, const fs::path& data) {
  const std::size_t n = r.measured.size();
  std::ofstream d(data);
  if (n <= 3 * kEnvelopeBuckets) {
    for (std::size_t k = 0; k < n; ++k) {
      d << r.time_s[k] << ' ' << r.measured[k] << ' ' << r.modelled[k] << ' '
        << r.measured[k] - r.modelled[k];
      for (const auto& a : r.activation) d << ' ' << a[k];
      d << '\n';
    }
    return false;
  }
  for (std::size_t b = 0; b < kEnvelopeBuckets; ++b) {
    const std::size_t k0 = b * n / kEnvelopeBuckets, k1 = (b + 1) * n / kEnvelopeBuckets;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    std::vector<double> act(r.activation.size(), 0.0);
    for (std::size_t k = k0; k < k1; ++k) {
      const double v[3] = {r.measured[k], r.modelled[k], r.measured[k] - r.modelled[k]};
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], v[i]);
        hi[i] = std::max(hi[i], v[i]);
      }
      for (std::size_t m = 0; m < act.size(); ++m) act[m] = std::max(act[m], r.activation[m][k]);
    }
    d << 0.5 * (r.time_s[k0] + r.time_s[k1 - 1]);
    for (int i = 0; i < 3; ++i) d << ' ' << lo[i] << ' ' << hi[i];
    for (double a : act) d << ' ' << a;
    d << '\n';
  }
  return true;
}

/// The zoom: a few seconds around the largest residual, at full resolution (its own data file),
/// so measured and modelled can be told apart where they overlap in the full trace. Returns its
/// length in seconds.
double write_zoom_data(const ValidatedRecord& r, const fs::path& zoom) {
  const std::size_t n = r.measured.size();
  std::size_t worst = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (std::abs(r.measured[k] - r.modelled[k]) > std::abs(r.measured[worst] - r.modelled[worst]))
      worst = k;
  const double span = n > 1 ? r.time_s.back() - r.time_s.front() : 0.0;
  const double zoom_s = std::min(4.0, span);
  double z0 = n ? r.time_s[worst] - zoom_s / 2 : 0.0;
  if (n) z0 = std::clamp(z0, r.time_s.front(), r.time_s.back() - zoom_s);
  std::ofstream d(zoom);
  for (std::size_t k = 0; k < n; ++k)
    if (r.time_s[k] >= z0 && r.time_s[k] <= z0 + zoom_s)
      d << r.time_s[k] << ' ' << r.measured[k] << ' ' << r.modelled[k] << '\n';
  return zoom_s;
}

/// The full record's and the residual's plot commands: lines, or the envelope of a long record
/// (the model's min and max per pixel column as thick red lines, measured's as thin blue lines
/// over them, the residual as a grey band).
struct RecordPlotLines {
  std::string full, residual;
  int first_activation_column;
};

RecordPlotLines record_plot_lines(const std::string& data, bool envelope) {
  if (!envelope)
    return {data + " using 1:3" + kModelStyle + ", '' using 1:2" + kMeasuredStyle,
            data + " using 1:4 with lines lw 1 lc rgb '#555555' title 'measured - model'", 5};
  return {data +
              " using 1:4 with lines lw 2 lc rgb '#d62728' title 'model (min, max per pixel)', "
              "'' using 1:5 with lines lw 2 lc rgb '#d62728' notitle, '' using 1:2 with lines lw "
              "0.8 lc rgb '#1f77b4' title 'measured (min, max)', '' using 1:3 with lines lw 0.8 lc "
              "rgb '#1f77b4' notitle",
          data +
              " using 1:6:7 with filledcurves fc rgb '#555555' fs transparent solid 0.6 noborder "
              "title 'measured - model (min-max)'",
          8};
}

/// Renders one record's figure with gnuplot into an SVG string: the full record (an envelope
/// when long) beside a zoom, the residual below, the activations at the bottom for exercises.
std::string plot_svg(const ValidatedRecord& r, const fs::path& work, int index) {
  const fs::path data = work / ("r" + std::to_string(index) + ".dat");
  const fs::path script = work / ("r" + std::to_string(index) + ".gp");
  const fs::path svg = work / ("r" + std::to_string(index) + ".svg");
  const fs::path zoom = work / ("z" + std::to_string(index) + ".dat");
  const bool envelope = write_record_data(r, data);
  const double zoom_s = write_zoom_data(r, zoom);
  const RecordPlotLines lines = record_plot_lines(shell_quote(data.string()), envelope);
  const bool acts = !r.activation.empty();
  const double rows = acts ? 3 : 2;
  std::ostringstream g;
  g << "set terminal svg size 1000," << (acts ? 760 : 560)
    << " font 'DejaVu Sans,11' background rgb 'white'\n"
    << "set output " << shell_quote(svg.string()) << "\n"
    << "set multiplot\nset grid\nset autoscale xfix\nset key top right opaque box\n"
    << "set size 0.68," << 1.0 / rows << "\nset origin 0," << 1.0 - 1.0 / rows << "\n"
    << "set lmargin 11\nset rmargin 2\nset title 'full record'\n"
    << "set ylabel '" << r.signal << " [" << r.unit << "]'\n"
    << "plot " << lines.full << "\n"
    << "set size 0.32," << 1.0 / rows << "\nset origin 0.68," << 1.0 - 1.0 / rows << "\n"
    << "set lmargin 8\nset title sprintf('zoom: %.1f s around the largest residual', " << zoom_s
    << ")\nunset ylabel\nset key off\n"
    << "plot " << shell_quote(zoom.string()) << " using 1:3" << kModelStyle << ", '' using 1:2"
    << kMeasuredStyle << "\n"
    << "unset title\nset key top right opaque box\nset size 1," << 1.0 / rows << "\nset origin 0,"
    << 1.0 - 2.0 / rows << "\nset lmargin 11\nset rmargin 2\n"
    << "set ylabel 'residual [" << r.unit << "]'\n"
    << (acts ? "" : "set xlabel 'time [s]'\n") << "plot " << lines.residual << "\n";
  if (acts) {
    g << "set origin 0,0\nset xlabel 'time [s]'\nset ylabel 'activation'\nset yrange [0:1]\nplot ";
    for (std::size_t m = 0; m < r.activation.size(); ++m)
      g << (m ? ", " : "") << shell_quote(data.string())
        << " using 1:" << lines.first_activation_column + static_cast<int>(m)
        << " with lines title '" << r.muscles[m] << (envelope ? " (max per pixel)" : "") << "'";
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

namespace {

nlohmann::json explanation_json(const VerdictExplanation& e) {
  nlohmann::json causes = nlohmann::json::array();
  for (const auto& c : e.causes) causes.push_back({{"seen", c.seen}, {"try", c.to_try}});
  return {{"failing_records", e.failing_records}, {"causes", causes}};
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

std::string find_documentation_site() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("AXO_DOCS_SITE"); env && *env) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share/doc/axo-ident/html");
#ifdef AXO_BUILD_SITE_DIR
  candidates.emplace_back(AXO_BUILD_SITE_DIR);
#endif
  for (const auto& c : candidates)
    if (fs::is_regular_file(c / "index.html", ec))
      return fs::absolute(c, ec).lexically_normal().string();
  return "";
}

nlohmann::json report_json(const std::vector<PackValidation>& v, const ReportContext& ctx) {
  nlohmann::json packs = nlohmann::json::array();
  bool every_pack_passes = true;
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
                     {"screening", screening_json(p)},
                     {"explanation", explanation_json(explain_verdict(p))}});
    every_pack_passes = every_pack_passes && p.every_verdict_passes();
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
      {"pass", every_pack_passes},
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

/// A reference into the docs ("docs/reference/model.md#fit-metric") as a link into the built
/// site when the report knows where it is, else as the path in the repository.
std::string doc_link(const std::string& ref, const ReportContext& ctx) {
  if (ctx.docs_site.empty()) return "<code>" + html_escape(ref) + "</code>";
  std::string page = ref.substr(5);  // without "docs/"
  const std::size_t hash = page.find('#');
  const std::string anchor = hash == std::string::npos ? "" : page.substr(hash);
  page = page.substr(0, hash == std::string::npos ? page.size() : hash);
  page = page.substr(0, page.size() - 3) + ".html";
  std::string url = "file://";
  for (char c : ctx.docs_site + "/" + page + anchor) {
    if (c == ' ')
      url += "%20";
    else
      url += c;
  }
  return "<a href=\"" + html_escape(url) + "\">" + html_escape(ref) + "</a>";
}

/// Text with its references into the docs as links (doc_link), the rest escaped.
std::string linked_text(const std::string& text, const ReportContext& ctx) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t k = text.find("docs/", at);
    if (k == std::string::npos ||
        (k > 0 && (std::isalnum(static_cast<unsigned char>(text[k - 1])) || text[k - 1] == '/'))) {
      if (k == std::string::npos) break;
      out += html_escape(text.substr(at, k + 5 - at));
      at = k + 5;
      continue;
    }
    std::size_t e = k;
    while (e < text.size() && (std::isalnum(static_cast<unsigned char>(text[e])) ||
                               std::string("/._-#").find(text[e]) != std::string::npos))
      ++e;
    while (e > k && (text[e - 1] == '.' || text[e - 1] == '#')) --e;  // a sentence's full stop
    const std::string ref = text.substr(k, e - k);
    out += html_escape(text.substr(at, k - at));
    out += ref.find(".md") != std::string::npos ? doc_link(ref, ctx) : html_escape(ref);
    at = e;
  }
  return out + html_escape(text.substr(at));
}

/// The page's head: styles and the title.
void html_head(std::ostringstream& h) {
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>axo-validate "
       "report</title>\n"
    << "<style>body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:1600px}"
       "figure.plot svg,figure.screening svg{width:100%;height:auto;display:block}"
       "table{border-collapse:collapse;margin:1em 0;max-width:100%}td,th{border:1px solid "
       "#bbb;padding:.3em .6em;text-align:right}table.verdict{width:100%}"
       "td.name{overflow-wrap:normal;word-break:normal}"
       "th{background:#eee}td.l,th.l{text-align:left}.pass{color:#0a0;font-weight:bold}.fail{color:"
       "#c00;font-weight:bold}#verdict-banner{padding:.6em 1em;border:2px solid;margin:1em 0}"
       "#verdict-banner.all-pass{border-color:#0a0;background:#efe}#verdict-banner.some-fail{"
       "border-color:#c00;background:#fee}#verdict-banner "
       ".big{font-size:130%;font-weight:bold;margin:.2em 0}"
       "figure{margin:1em 0}figcaption{font-size:90%;color:#333}.bound{color:#c60}"
       "details code{overflow-wrap:anywhere}</style></head><body>\n"
    << "<h1>axo-validate report</h1>\n";
}

/// The page's first word: whether every pack passes, and for each failing one which records
/// fail, why and what to try (verdict_explanation.hpp; the console says the same).
void verdict_banner(std::ostringstream& h, const std::vector<PackValidation>& v,
                    const ReportContext& ctx) {
  std::size_t failing = 0;
  for (const auto& p : v) failing += !p.every_verdict_passes();
  if (failing == 0) {
    h << "<div id=verdict-banner class=all-pass><p class=\"big pass\">PASS: "
      << (v.size() == 1 ? std::string("the pack passes")
                        : "all " + std::to_string(v.size()) + " packs pass")
      << ", pooled and on every record</p></div>\n";
    return;
  }
  h << "<div id=verdict-banner class=some-fail><p class=\"big fail\">FAIL: " << failing << " of "
    << v.size() << (v.size() == 1 ? " pack fails" : " packs fail") << "</p>\n<ul>";
  for (const auto& p : v) {
    const VerdictExplanation e = explain_verdict(p);
    if (e.passes) continue;
    h << "<li><b>" << wrap_at_separators(p.pack_path) << "</b>: " << html_escape(verdict_words(p));
    if (!e.failing_records.empty()) {
      h << "; failing: ";
      for (std::size_t k = 0; k < e.failing_records.size(); ++k)
        h << (k ? ", " : "") << html_escape(e.failing_records[k]);
    }
    h << "<ul>";
    for (const auto& c : e.causes)
      h << "<li>" << linked_text(c.seen, ctx) << ". <i>Try:</i> " << linked_text(c.to_try, ctx)
        << ".</li>";
    h << "</ul></li>";
  }
  h << "</ul></div>\n";
}

/// When and how the report was made, and what the verdicts are against.
void provenance_and_requirements(std::ostringstream& h, const ReportContext& ctx) {
  h << "<p>Created " << html_escape(ctx.created)
    << ". <details><summary>Command line</summary><code>" << html_escape(ctx.command)
    << "</code></details></p>\n<p>NMSE fitness E = 1 - |x - x&#770;|&sup2; / |x - mean(x)|&sup2; ("
    << doc_link("docs/reference/model.md#fit-metric", ctx)
    << "); requirements: mechanical model E &ge; 0.8 (thesis 3.2.2), joint-torque estimate "
       "E &ge; 0.75 (3.2.3). How to read this page: "
    << doc_link("docs/guides/read-a-validation-report.md", ctx) << ".</p>\n";
}

/// The verdict table: one row per pack. Pooled figures can hide a record that fails (a
/// flexion/extension pair pools the sign of the exercise): the verdict says so.
void verdict_rows(std::ostringstream& h, const std::vector<PackValidation>& v) {
  h << "<h2>Verdict</h2>\n<table class=verdict><tr><th class=l>pack</th><th class=l>kind</th>"
       "<th>records</th><th>pooled NMSE</th><th>requirement</th><th>margin</th><th "
       "class=l>worst record</th><th>RMS error</th><th class=l>verdict</th></tr>\n";
  for (const auto& p : v) {
    const ValidatedRecord* worst = &p.records.front();
    for (const auto& r : p.records)
      if (r.nmse < worst->nmse) worst = &r;
    h << "<tr><td class=\"l name\">" << wrap_at_separators(p.pack_path) << "</td><td class=l>"
      << models::to_string(p.kind) << "</td><td>" << p.records.size() << "</td><td>"
      << fitness_text(p.pooled_nmse) << "</td><td>" << num(p.requirement, 3) << "</td><td>"
      << margin_text(p.pooled_nmse, p.margin()) << "</td><td class=\"l name\">"
      << wrap_at_separators(worst->name) << " " << fitness_text(worst->nmse) << "</td><td>"
      << num(p.pooled_rms, 3) << "&nbsp;" << nbsp(p.records.front().unit) << "</td><td class=\"l "
      << (p.every_verdict_passes() ? "pass" : "fail") << "\">" << html_escape(verdict_words(p))
      << "</td></tr>\n";
  }
  h << "</table>\n";
}

void comparison_table(std::ostringstream& h, const nlohmann::json& j,
                      const std::vector<PackValidation>& v) {
  if (!j.contains("comparison")) return;
  h << "<h2>Comparison</h2><table><tr><th class=l>record</th><th>NMSE A</th><th>NMSE "
       "B</th><th>better</th></tr>\n";
  for (const auto& r : j["comparison"]["records"])
    h << "<tr><td class=\"l name\">" << wrap_at_separators(r["name"]) << "</td><td>"
      << fitness_text(r["nmse_a"]) << "</td><td>" << fitness_text(r["nmse_b"]) << "</td><td>"
      << r["better"].get<std::string>() << "</td></tr>\n";
  h << "<tr><th class=l>pooled</th><th>" << fitness_text(j["comparison"]["pooled_nmse_a"])
    << "</th><th>" << fitness_text(j["comparison"]["pooled_nmse_b"])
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
                           int& fig, const ReportContext& ctx) {
  if (p.pack.contains("convergence") && p.pack["convergence"].is_array() &&
      !p.pack["convergence"].empty())
    h << "<figure class=plot data-record=\"convergence\">"
      << convergence_svg(p.pack["convergence"], work, fig++)
      << "<figcaption>The optimizer's convergence history, as the pack records "
         "it.</figcaption></figure>\n";
  for (const auto& note : p.pack.value("notes", nlohmann::json::array()))
    if (note.is_string())
      h << "<p class=note>" << linked_text(note.get<std::string>(), ctx) << "</p>\n";
}

/// Each log's time line; the zeros read from each log (calibrations, not findings); then the
/// findings, the spans left out of the scores, or a line saying there are none.
void screening_section(std::ostringstream& h, const PackValidation& p) {
  if (p.screenings.empty()) return;
  h << "<h3>Screening</h3>\n<figure class=screening>" << screening_svg(p)
    << "<figcaption>Each log's time line: red, spans excluded from the scores (end-stop "
       "contacts and stalls with their settling, failed runs, clock gaps); amber, spans "
       "where only the angle is invalid (the sensor past its range).</figcaption></figure>\n"
    << "<table><tr><th class=l>log</th><th class=l>velocity zero (subtracted)</th><th "
       "class=l>current zero (subtracted)</th></tr>";
  std::size_t findings = 0;
  for (const auto& s : p.screenings) {
    const std::string name = s.path.substr(s.path.find_last_of('/') + 1);
    h << "<tr><td class=\"l name\">" << wrap_at_separators(name) << "</td><td class=l>"
      << num(s.velocity_zero.rad_s, 4) << " rad/s (" << html_escape(s.velocity_zero.method) << ")"
      << (s.velocity_zero.warning.empty() ? "" : ": " + html_escape(s.velocity_zero.warning))
      << "</td><td class=l>";
    if (s.current_zero.A)
      h << num(*s.current_zero.A, 4) << " A over " << s.current_zero.rows
        << " rows at rest with nothing commanded"
        << (s.current_zero.warning.empty() ? "" : ": " + html_escape(s.current_zero.warning));
    else
      h << "none (no rows at rest with nothing commanded)";
    h << "</td></tr>";
    findings += s.findings.size();
  }
  h << "</table>\n";
  if (findings == 0) {
    h << "<p>No findings: every log was scored whole.</p>\n";
    return;
  }
  h << "<table><tr><th class=l>log</th><th class=l>finding</th><th>from [s]</th><th>to "
       "[s]</th><th class=l>reason</th></tr>";
  for (const auto& s : p.screenings) {
    const std::string name = s.path.substr(s.path.find_last_of('/') + 1);
    for (const auto& f : s.findings)
      h << "<tr><td class=\"l name\">" << wrap_at_separators(name) << "</td><td class=l>"
        << to_string(f.kind) << "</td><td>" << num(f.start_s, 4) << "</td><td>" << num(f.end_s, 4)
        << "</td><td class=l>" << html_escape(f.reason) << "</td></tr>";
  }
  h << "</table>\n<p>" << findings
    << " finding(s): the spans above were left out of the scores.</p>\n";
}

/// Each record's figures and plot.
void record_sections(std::ostringstream& h, const PackValidation& p, const fs::path& work,
                     int& fig) {
  for (const auto& r : p.records) {
    h << "<h3>" << wrap_at_separators(r.name) << "</h3>\n<p>NMSE " << fitness_text(r.nmse) << " ("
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
      << (r.measured.size() > 3 * kEnvelopeBuckets
              ? ": the full record as each signal's min and max per pixel column (measured thin "
                "blue over the model's thick red) and a zoom on its largest residual at full "
                "resolution (measured solid, modelled dashed); the residual below"
              : ": measured (solid, on top) and modelled (dashed), the full record and a zoom on "
                "its largest residual; the residual below")
      << (r.activation.empty() ? "" : ", muscle activations at the bottom")
      << ".</figcaption></figure>\n";
  }
}

/// The self-check the headless test reads, at whatever width the page is opened: every figure
/// holds a drawn SVG (data-plots); the page fits the window, every name fits its cell (it wraps
/// only at its separators, so a name too long for its cell overflows it rather than breaking
/// inside a word), every plot takes at least 80 % of its column, and the banner is there
/// (data-layout: "fits ..." or what does not).
void page_script(std::ostringstream& h) {
  h << "<script>\nwindow.addEventListener('load',function(){"
       "var f=document.querySelectorAll('figure.plot'),ok=0;"
       "f.forEach(function(x){var s=x.querySelector('svg');if(s&&s.querySelectorAll('path')."
       "length>0&&s.getBoundingClientRect().width>0)ok++;});"
       "document.body.setAttribute('data-plots',ok+'/'+f.length);\n"
       "var d=document.documentElement,bad=[];"
       "document.querySelectorAll('table').forEach(function(t,i){"
       "if(t.getBoundingClientRect().right>d.clientWidth+1)bad.push('table'+i);});"
       "if(d.scrollWidth>d.clientWidth)bad.push('page '+d.scrollWidth+'px');"
       "document.querySelectorAll('td.name').forEach(function(c){"
       "if(c.scrollWidth>c.clientWidth+1)bad.push('name '+c.textContent);});"
       "document.querySelectorAll('figure.plot').forEach(function(x){"
       "var s=x.querySelector('svg'),w=x.parentElement.clientWidth;"
       "if(s&&s.getBoundingClientRect().width<0.8*w)bad.push('plot '+x.getAttribute("
       "'data-record')+' '+Math.round(s.getBoundingClientRect().width)+'px of '+w);});"
       "if(!document.getElementById('verdict-banner'))bad.push('no verdict banner');"
       "document.body.setAttribute('data-layout',bad.length?'overflows: '+bad.join(', '):"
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
  html_head(h);
  verdict_banner(h, v, ctx);
  provenance_and_requirements(h, ctx);
  verdict_rows(h, v);
  comparison_table(h, j, v);
  int fig = 0;
  for (const auto& p : v) {
    h << "<h2>" << wrap_at_separators(p.pack_path) << " (" << models::to_string(p.kind)
      << ")</h2>\n";
    parameter_tables(h, p);
    convergence_and_notes(h, p, work, fig, ctx);
    screening_section(h, p);
    record_sections(h, p, work, fig);
  }
  page_script(h);
  write_file_atomically((fs::path(dir) / "report.json").string(), j.dump(2) + "\n");
  write_file_atomically((fs::path(dir) / "report.html").string(), h.str());
  fs::remove_all(work);
}

}  // namespace axo::ident
