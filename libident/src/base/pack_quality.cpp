#include "axo/ident/base/pack_quality.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "axo/ident/base/requirements.hpp"

namespace axo::ident {

namespace {

std::string fmt_nmse(const char* f, const std::string& what, double v, double req) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, what.c_str(), v, req);
  return buf;
}

/// A record's figure: its NMSE, or for the arm the lower of its two joints'.
std::optional<double> record_nmse(const nlohmann::json& r) {
  if (r.contains("nmse") && r["nmse"].is_number()) return r["nmse"].get<double>();
  std::optional<double> worst;
  for (const char* k : {"nmse_shoulder", "nmse_elbow"})
    if (r.contains(k) && r[k].is_number())
      worst = std::min(worst.value_or(r[k].get<double>()), r[k].get<double>());
  return worst;
}

bool has_records(const nlohmann::json& scores) {
  return scores.is_object() && scores.contains("nmse") && scores["nmse"].is_number() &&
         scores.value("records", nlohmann::json::array()).size() > 0;
}

/// "a, b, c" of at most `most` names, "and N more" after.
std::string listed(const std::vector<std::string>& names, std::size_t most = 6) {
  std::string out;
  for (std::size_t k = 0; k < names.size() && k < most; ++k) out += (k == 0 ? "" : ", ") + names[k];
  if (names.size() > most) out += " and " + std::to_string(names.size() - most) + " more";
  return out;
}

void judge_scores(const nlohmann::json& body, PackQuality& q) {
  const bool validated = has_records(body.value("validation", nlohmann::json()));
  q.judged_on = validated ? "validation" : "fit";
  const nlohmann::json& scores = body.value(q.judged_on, nlohmann::json());
  if (!scores.is_object() || !scores.contains("nmse") || !scores["nmse"].is_number()) {
    q.reasons.push_back("the pack records no " + q.judged_on + " score");
    return;
  }
  q.pooled_nmse = scores["nmse"].get<double>();
  if (q.pooled_nmse < q.requirement)
    q.reasons.push_back(fmt_nmse("%s NMSE %.4f is below the requirement %.2f", q.judged_on,
                                 q.pooled_nmse, q.requirement));
  if (!validated) return;  // the fit's own records: judged pooled (a short fragment may be poor)
  std::vector<std::string> failing;
  for (const auto& r : scores["records"])
    if (const auto v = record_nmse(r); v && *v < q.requirement)
      failing.push_back(
          fmt_nmse("%s (%.3f < %.2f)", r.value("name", std::string("?")), *v, q.requirement));
  if (!failing.empty())
    q.reasons.push_back(std::to_string(failing.size()) + " validation record" +
                        (failing.size() == 1 ? "" : "s") +
                        " below the requirement: " + listed(failing));
}

void judge_bounds(const nlohmann::json& body, PackQuality& q) {
  std::vector<std::string> at;
  for (const auto& b : body.value("at_bound", nlohmann::json::array())) {
    const std::string name = b.value("name", std::string("?")), side = b.value("bound", "");
    if (name == "current_monitor_time_constant" && side == "lower") continue;  // "no lag"
    at.push_back(name + " (" + side + ")");
  }
  if (!at.empty())
    q.reasons.push_back(std::to_string(at.size()) + " parameter" + (at.size() == 1 ? "" : "s") +
                        " on a bound: " + listed(at));
}

void judge_identified(const nlohmann::json& body, models::PackKind kind, PackQuality& q) {
  std::vector<std::string> missing;
  // Copies held for the loops: items() of a temporary would outlive it.
  if (kind == models::PackKind::joint_motor) {
    const nlohmann::json ratios = body.value("identifiable", nlohmann::json::object());
    for (const auto& [name, v] : ratios.items())
      if (!v.contains("std_error") || v["std_error"].is_null()) missing.push_back(name);
  } else if (kind == models::PackKind::arm) {
    const nlohmann::json errors = body.value("std_error", nlohmann::json::object());
    for (const auto& [name, v] : errors.items())
      if (v.is_null()) missing.push_back(name);
  }
  if (!missing.empty())
    q.reasons.push_back("not identifiable (no standard error): " + listed(missing));
  if (kind != models::PackKind::muscle) return;
  std::vector<std::string> poorly;
  for (const auto& p : body.value("poorly_identifiable", nlohmann::json::array()))
    poorly.push_back(p.get<std::string>());
  if (!poorly.empty())
    q.reasons.push_back(std::to_string(poorly.size()) + " parameter" +
                        (poorly.size() == 1 ? "" : "s") + " poorly identified: " + listed(poorly));
}

/// A refit on a joint pack marked poor rests on it: poor too.
void judge_sources(const nlohmann::json& body, PackQuality& q) {
  for (const auto& j : body.value("joint_packs", nlohmann::json::array()))
    if (j.is_object() && j.value("poor", false))
      q.reasons.push_back("built on the " + j.value("joint", std::string("?")) +
                          " pack marked poor (" + j.value("path", std::string("?")) + ")");
}

}  // namespace

PackQuality assess_pack_quality(const nlohmann::json& body, models::PackKind kind) {
  PackQuality q;
  q.requirement = kind == models::PackKind::muscle ? kTorqueRequirement : kMechanicalRequirement;
  judge_scores(body, q);
  judge_bounds(body, q);
  judge_identified(body, kind, q);
  judge_sources(body, q);
  q.poor = !q.reasons.empty();
  return q;
}

nlohmann::json to_json(const PackQuality& q) {
  return {{"poor", q.poor},
          {"judged_on", q.judged_on},
          {"pooled_nmse", q.pooled_nmse},
          {"requirement", q.requirement},
          {"reasons", q.reasons}};
}

nlohmann::json with_quality(nlohmann::json body, models::PackKind kind) {
  body["quality"] = to_json(assess_pack_quality(body, kind));
  return body;
}

std::string quality_verdict_line(const PackQuality& q, bool written) {
  if (!q.poor) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "verdict: GOOD pack: %s NMSE %.4f (requirement %.2f%s), no parameter on a "
                  "bound, every identifiable parameter determined",
                  q.judged_on.c_str(), q.pooled_nmse, q.requirement,
                  q.judged_on == "validation" ? ", every record meets it" : "; no validation logs");
    return buf;
  }
  std::string why;
  for (const auto& r : q.reasons) why += (why.empty() ? "" : "; ") + r;
  return written ? "verdict: POOR pack, written marked poor (--accept-poor): " + why +
                       ". The runtime and axo-arm refuse it unless told --allow-poor-pack"
                 : "verdict: POOR pack, not written: " + why +
                       ". Give --accept-poor to write it marked poor (the runtime refuses it)";
}

}  // namespace axo::ident
