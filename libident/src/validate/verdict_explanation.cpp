#include "axo/ident/validate/verdict_explanation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace axo::ident {

namespace {

std::string figure(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string joined(const nlohmann::json& names, std::size_t most) {
  std::string out;
  std::size_t k = 0;
  for (const auto& n : names) {
    const std::string name = n.is_object() ? n.value("name", "?") : n.get<std::string>();
    if (k == most) {
      out += ", ...";
      break;
    }
    out += (k++ ? ", " : "") + name;
  }
  return out;
}

void poor_fit_records(const PackValidation& p, std::vector<VerdictCause>& out) {
  if (!p.pack.contains("fit") || !p.pack["fit"].is_object()) return;
  for (const auto& r : p.pack["fit"].value("records", nlohmann::json::array())) {
    if (!r.contains("nmse") || !r["nmse"].is_number()) continue;
    const double nmse = r["nmse"].get<double>();
    if (nmse >= p.requirement) continue;
    out.push_back(
        {"the fit record " + r.value("name", "?") + " already scores " + fitness_text(nmse) +
             " in the pack: the model cannot make that signal, so held-out records cannot do "
             "better",
         p.kind == models::PackKind::muscle
             ? "a model with more muscles (axo-fit-muscle --model 4-muscle), or check the "
               "exercise's recording"
             : "screen the fit logs (axo-inspect --joint) and try another method (axo-fit-motor "
               "--method auto)"});
  }
}

void bounds_and_identifiability(const PackValidation& p, std::vector<VerdictCause>& out) {
  const nlohmann::json bound = p.pack.value("at_bound", nlohmann::json::array());
  if (!bound.empty())
    out.push_back({std::to_string(bound.size()) + " parameter(s) on a bound (" + joined(bound, 6) +
                       "): the bound, not the data, sets them",
                   "data that excite those parameters, or bounds the physics allows "
                   "(docs/reference/configuration.md)"});
  const nlohmann::json poorly = p.pack.value("poorly_identifiable", nlohmann::json::array());
  if (!poorly.empty())
    out.push_back({std::to_string(poorly.size()) + " parameter(s) the data do not place (" +
                       joined(poorly, 6) + ")",
                   "more or longer exercises, or a smaller model"});
}

void muscle_causes(const PackValidation& p, std::vector<VerdictCause>& out) {
  const nlohmann::json params = p.pack.value("parameters", nlohmann::json::object());
  const nlohmann::json muscles = params.value("muscles", nlohmann::json::array());
  if (muscles.is_array() && muscles.size() <= 2)
    out.push_back({"the model has " + std::to_string(muscles.size()) + " muscles (" +
                       joined(muscles, 4) +
                       "): the brachialis and brachioradialis, which also flex the elbow, are not "
                       "in it",
                   "axo-fit-muscle --model 4-muscle (needs the forearm band's channels)"});
  for (const auto& r : p.records)
    if (!p.record_passes(r) && r.alignment && !r.offset_from_manifest &&
        r.alignment->margin < kSmallAlignmentMargin)
      out.push_back({r.name + ": the Kin-Com start was found with a margin of " +
                         figure("%.3f", r.alignment->margin) + " over the next candidate",
                     "give the exercise's offset_s in the session manifest "
                     "(docs/reference/formats.md)"});
}

int fitness_decimals(double v) {
  const double gap = 1.0 - v;
  if (!(gap > 0)) return 6;
  // 1e-9: a gap of exactly 10^-k in decimal (0.9999) is a hair under it in binary.
  return std::clamp(static_cast<int>(std::ceil(1.0 - std::log10(gap) - 1e-9)), 4, 9);
}

}  // namespace

std::string fitness_text(double nmse) {
  if (!std::isfinite(nmse)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", fitness_decimals(nmse), nmse);
  return b;
}

std::string margin_text(double nmse, double margin) {
  char b[64];
  std::snprintf(b, sizeof b, "%+.*f", fitness_decimals(nmse), margin);
  return b;
}

std::string verdict_words(const PackValidation& p) {
  if (!p.pass()) return "FAIL";
  const std::size_t failing = p.records_failing();
  if (failing == 0) return "PASS";
  return "FAIL (pooled passes, " + std::to_string(failing) + " of " +
         std::to_string(p.records.size()) + " records fail)";
}

VerdictExplanation explain_verdict(const PackValidation& p) {
  VerdictExplanation e;
  e.passes = p.every_verdict_passes();
  if (e.passes) return e;
  for (const auto& r : p.records)
    if (!p.record_passes(r))
      e.failing_records.push_back(r.name + " (NMSE " + fitness_text(r.nmse) + ")");
  poor_fit_records(p, e.causes);
  bounds_and_identifiability(p, e.causes);
  if (p.kind == models::PackKind::muscle) muscle_causes(p, e.causes);
  if (e.causes.empty())
    e.causes.push_back({"no cause the pack itself shows",
                        "compare with a pack fitted another way on the same data (axo-validate "
                        "--compare) and see docs/guides/troubleshoot.md"});
  return e;
}

}  // namespace axo::ident
