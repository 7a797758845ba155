#include "axo/runtime/muscle_runtime_config.hpp"

#include <cmath>

#include "axo/models/pack.hpp"

namespace axo::runtime {

namespace {

struct Bound {
  const char* name;
  double lo, hi;
};
// MODEL.md section 6, the authors' search bounds.
const Bound kBounds[13] = {{"C1", -1, 1},         {"C2", -1, 1},           {"A", 0.01, 1},
                           {"d", 0.01, 0.1},      {"L_max_mm", 200, 900},  {"L_CE0_mm", 100, 400},
                           {"L_ts_mm", 100, 400}, {"F_CEmax", 500, 10000}, {"xi", 0.5, 1},
                           {"S_PE", 1, 20},       {"S_SE", 1, 20},         {"phi_m", 0.1, 1},
                           {"phi_v", 0.1, 1}};

[[noreturn]] void refuse(const std::string& source, const std::string& field,
                         const std::string& why) {
  throw PackError(source + ": field '" + field + "': " + why);
}

double number(const nlohmann::json& j, const std::string& source, const std::string& field) {
  if (!j.is_number()) refuse(source, field, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) refuse(source, field, "not finite");
  return v;
}

}  // namespace

namespace {
MuscleConfigPtr load_muscle_pack_body(const nlohmann::json& pack, const std::string& source,
                                      const PackTrust& trust);
}

MuscleConfigPtr load_muscle_pack(const nlohmann::json& pack, const std::string& source,
                                 const PackTrust& trust) {
  try {
    return load_muscle_pack_body(pack, source, trust);
  } catch (const nlohmann::json::exception& e) {  // a field of the wrong type, say
    throw PackError(source + ": malformed pack: " + e.what());
  }
}

namespace {
MuscleConfigPtr load_muscle_pack_body(const nlohmann::json& pack, const std::string& source,
                                      const PackTrust& trust) {
  if (!pack.is_object()) throw PackError(source + ": not a JSON object");
  if (models::string_field(pack, "format") != models::kPackFormat)
    refuse(source, "format", "expected \"axo-pack\"");
  if (!pack.contains("version") || pack["version"] != models::kPackVersion)
    refuse(source, "version", "only version 1 is known");
  if (models::string_field(pack, "kind") != "muscle")
    refuse(source, "kind", "expected 'muscle', found '" + models::string_field(pack, "kind") + "'");
  if (!pack.contains("checksum") || !pack["checksum"].is_string())
    refuse(source, "checksum", "missing");
  if (!models::pack_checksum_matches(pack))
    refuse(source, "checksum", "does not match the content");
  check_pack_trust(pack, source, trust);
  if (!pack.contains("parameters") || !pack["parameters"].is_object())
    refuse(source, "parameters", "missing");
  const nlohmann::json& p = pack["parameters"];
  auto cfg = std::make_shared<MuscleRuntimeConfig>();
  cfg->source = source;
  cfg->checksum = pack["checksum"];
  cfg->model = models::string_field(p, "model");
  if (models::string_field(p, "emg_mode") != "causal")
    refuse(source, "parameters.emg_mode",
           "'" + models::string_field(p, "emg_mode") +
               "': the runtime runs only 'causal' calibrations");
  cfg->emg_rate_Hz =
      number(p.value("emg_rate_hz", nlohmann::json()), source, "parameters.emg_rate_hz");
  if (!(cfg->emg_rate_Hz > 2 * models::kEmgHighPassHz) || cfg->emg_rate_Hz > 1000)
    refuse(source, "parameters.emg_rate_hz", "must lie in (60, 1000] Hz for the 30 Hz high-pass");
  cfg->torque_rate_Hz =
      number(p.value("torque_rate_hz", nlohmann::json()), source, "parameters.torque_rate_hz");
  if (cfg->torque_rate_Hz != 100.0)
    refuse(source, "parameters.torque_rate_hz", "the runtime's grid is 100 Hz");
  try {
    cfg->geometry = models::parse_muscle_geometry(models::string_field(p, "geometry"));
  } catch (const std::invalid_argument& e) {
    refuse(source, "parameters.geometry", e.what());
  }
  if (!p.contains("muscles") || !p["muscles"].is_array() || p["muscles"].empty() ||
      p["muscles"].size() > models::kMaxMuscles)
    refuse(source, "parameters.muscles", "expected a list of 1 to 4 muscles");
  for (std::size_t k = 0; k < p["muscles"].size(); ++k) {
    const nlohmann::json& m = p["muscles"][k];
    const std::string w = "parameters.muscles[" + std::to_string(k) + "]";
    MuscleChannel ch;
    try {
      ch.spec.muscle = models::parse_muscle(models::string_field(m, "name"));
    } catch (const std::invalid_argument& e) {
      refuse(source, w + ".name", e.what());
    }
    if (!m.contains("channel")) refuse(source, w + ".channel", "missing");
    ch.band = static_cast<int>(
        number(m["channel"].value("band", nlohmann::json()), source, w + ".channel.band"));
    ch.pod = static_cast<int>(
        number(m["channel"].value("pod", nlohmann::json()), source, w + ".channel.pod"));
    if (ch.band < 0 || ch.band > 1) refuse(source, w + ".channel.band", "must be 0 or 1");
    if (ch.pod < 1 || ch.pod > 8) refuse(source, w + ".channel.pod", "must be 1..8");
    double v[13];
    for (int b = 0; b < 13; ++b) {
      const std::string f = w + "." + kBounds[b].name;
      if (!m.contains(kBounds[b].name)) refuse(source, f, "missing");
      v[b] = number(m[kBounds[b].name], source, f);
      if (v[b] < kBounds[b].lo || v[b] > kBounds[b].hi)
        refuse(source, f,
               std::to_string(v[b]) + " is outside the bounds [" + std::to_string(kBounds[b].lo) +
                   ", " + std::to_string(kBounds[b].hi) +
                   "] of docs/reference/model.md#calibration-bounds-and-constraints");
    }
    ch.spec.hill = {v[0], v[1], v[2], v[3],  v[4],  v[5], v[6],
                    v[7], v[8], v[9], v[10], v[11], v[12]};
    if (!(v[4] > v[5] + v[6])) refuse(source, w + ".L_max_mm", "must exceed L_CE0_mm + L_ts_mm");
    if (!models::excitation_poles_admissible(v[0], v[1]))
      refuse(source, w + ".C1",
             "C1, C2 outside the admissible set of thesis 9.2.1 (both negative, or "
             "opposite signs with |C1| > |C2|)");
    cfg->muscles.push_back(ch);
  }
  return cfg;
}

}  // namespace

}  // namespace axo::runtime
