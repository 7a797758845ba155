#include "axo/ident/io/session_manifest.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/json_field_line.hpp"
#include "axo/ident/io/json_schema_check.hpp"
#include "axo/ident/io/numeric_csv.hpp"

namespace axo::ident {

namespace fs = std::filesystem;

const char* to_string(ExerciseRole r) { return r == ExerciseRole::fit ? "fit" : "validate"; }

const char* session_manifest_schema() {
  return R"({
  "type": "object",
  "required": ["format", "version", "subject", "lever_arm_m", "bands", "exercises"],
  "additionalProperties": false,
  "properties": {
    "format": {"enum": ["axo-session"]},
    "version": {"enum": [1]},
    "subject": {"type": "string", "minLength": 1},
    "lever_arm_m": {"type": "number", "minimum": 0.05, "maximum": 1.0},
    "bands": {
      "type": "object", "minProperties": 1, "additionalProperties": false,
      "patternProperties": {"^[01]$": {"enum": ["upper-arm", "forearm"]}}
    },
    "exercises": {
      "type": "array", "minItems": 1,
      "items": {
        "type": "object",
        "required": ["name", "role", "kincom", "emg"],
        "additionalProperties": false,
        "properties": {
          "name": {"type": "string", "minLength": 1},
          "role": {"enum": ["fit", "validate"]},
          "kincom": {"type": "string", "minLength": 1},
          "emg": {"type": "object", "minProperties": 1, "additionalProperties": false,
                  "patternProperties": {"^[01]$": {"type": "string", "minLength": 1}}},
          "imu": {"type": "object", "additionalProperties": false,
                  "patternProperties": {"^[01]$": {"type": "string", "minLength": 1}}},
          "offset_s": {"type": ["number", "null"], "minimum": 0},
          "lever_arm_note": {"type": "string", "minLength": 1}
        }
      }
    }
  }
})";
}

namespace {

std::string resolve_inside(const std::string& manifest, const fs::path& folder,
                           const std::string& field, const std::string& rel) {
  const fs::path p(rel);
  if (p.is_absolute())
    throw InputError(manifest, 0,
                     "field '" + field + "': '" + rel +
                         "' is absolute; paths are relative to the "
                         "manifest's folder");
  const fs::path base = fs::weakly_canonical(folder);
  const fs::path full = fs::weakly_canonical(folder / p);
  const auto [b, f] = std::mismatch(base.begin(), base.end(), full.begin(), full.end());
  if (b != base.end())
    throw InputError(manifest, 0,
                     "field '" + field + "': '" + rel + "' points outside the manifest's folder");
  std::error_code ec;
  if (!fs::is_regular_file(full, ec))
    throw InputError(manifest, 0, "field '" + field + "': file '" + rel + "' does not exist");
  return full.string();
}

}  // namespace

SessionManifest read_session_manifest(const std::string& path) {
  const std::string text = read_text_file(path);
  const nlohmann::json doc = parse_json_text(path, text);
  check_against_schema(path, doc, session_manifest_schema());

  SessionManifest m;
  m.path = path;
  m.folder = fs::path(path).parent_path().string();
  if (m.folder.empty()) m.folder = ".";
  m.subject = doc["subject"].get<std::string>();
  m.lever_arm_m = doc["lever_arm_m"].get<double>();
  std::set<std::string> sides;
  for (const auto& [k, v] : doc["bands"].items()) {
    if (!sides.insert(v.get<std::string>()).second)
      throw InputError(path, json_field_line(text, {"bands"}),
                       "field 'bands': two bands are both '" + v.get<std::string>() + "'");
    // The calibration reads band 0 as the upper arm's and band 1 as the forearm's (the muscles'
    // channels in configs/fit-muscle.json, the alignment by the forearm's IMU).
    const std::string expected = k == "0" ? "upper-arm" : "forearm";
    if (v.get<std::string>() != expected)
      throw InputError(path, json_field_line(text, {"bands", k}),
                       "field 'bands." + k + "': '" + v.get<std::string>() + "', but band " + k +
                           " is the " + expected +
                           " band (band 0 on the upper arm, band 1 on the forearm, as the "
                           "calibration's channels and alignment read them): record the bands "
                           "so, or name each band's files under its number");
    m.bands[std::stoi(k)] = v.get<std::string>();
  }
  // No file named twice: each exercise is its own recording.
  std::map<std::string, std::string> named;  // resolved path -> the field that named it first
  std::set<std::string> names;
  const auto& ex = doc["exercises"];
  for (std::size_t i = 0; i < ex.size(); ++i) {
    const auto& e = ex[i];
    const std::string where = "exercises[" + std::to_string(i) + "]";
    SessionExercise s;
    s.name = e["name"].get<std::string>();
    if (!names.insert(s.name).second)
      throw InputError(path, 0, "field '" + where + ".name': exercise '" + s.name + "' repeated");
    s.role = e["role"].get<std::string>() == "fit" ? ExerciseRole::fit : ExerciseRole::validate;
    s.kincom_path =
        resolve_inside(path, m.folder, where + ".kincom", e["kincom"].get<std::string>());
    const auto once = [&](const std::string& file, const std::string& field,
                          const std::vector<JsonStep>& at) {
      const auto [it, fresh] = named.emplace(file, field);
      if (!fresh)
        throw InputError(path, json_field_line(text, at),
                         "field '" + field + "': '" + fs::path(file).filename().string() +
                             "' is already named by '" + it->second +
                             "'; each exercise is its own recording");
    };
    once(s.kincom_path, where + ".kincom", {"exercises", i, "kincom"});
    for (const char* kind : {"emg", "imu"}) {
      if (!e.contains(kind)) continue;
      for (const auto& [k, v] : e[kind].items()) {
        const int band = std::stoi(k);
        if (!m.bands.count(band))
          throw InputError(path, 0,
                           "field '" + where + "." + kind + "." + k + "': band " + k +
                               " is not declared in 'bands'");
        auto& target = std::string(kind) == "emg" ? s.emg_path : s.imu_path;
        target[band] =
            resolve_inside(path, m.folder, where + "." + kind + "." + k, v.get<std::string>());
        once(target[band], where + "." + kind + "." + k, {"exercises", i, kind, k});
      }
    }
    if (e.contains("offset_s") && !e["offset_s"].is_null())
      s.offset_s = e["offset_s"].get<double>();
    if (e.contains("lever_arm_note")) s.lever_arm_note = e["lever_arm_note"].get<std::string>();
    m.exercises.push_back(std::move(s));
  }
  return m;
}

std::vector<std::string> session_files(const SessionManifest& m) {
  std::vector<std::string> out{m.path};
  for (const auto& e : m.exercises) {
    out.push_back(e.kincom_path);
    for (const auto& [band, path] : e.emg_path) out.push_back(path);
    for (const auto& [band, path] : e.imu_path) out.push_back(path);
  }
  return out;
}

std::string session_manifest_text(const SessionManifest& m) {
  nlohmann::json j = {{"format", kSessionManifestFormat},
                      {"version", kSessionManifestVersion},
                      {"subject", m.subject},
                      {"lever_arm_m", m.lever_arm_m},
                      {"bands", nlohmann::json::object()},
                      {"exercises", nlohmann::json::array()}};
  for (const auto& [band, where] : m.bands) j["bands"][std::to_string(band)] = where;
  for (const SessionExercise& e : m.exercises) {
    nlohmann::json ex = {{"name", e.name},
                         {"role", to_string(e.role)},
                         {"kincom", e.kincom_path},
                         {"emg", nlohmann::json::object()},
                         {"imu", nlohmann::json::object()},
                         {"offset_s", e.offset_s ? nlohmann::json(*e.offset_s) : nullptr}};
    if (!e.lever_arm_note.empty()) ex["lever_arm_note"] = e.lever_arm_note;
    for (const auto& [band, file] : e.emg_path) ex["emg"][std::to_string(band)] = file;
    for (const auto& [band, file] : e.imu_path) ex["imu"][std::to_string(band)] = file;
    j["exercises"].push_back(ex);
  }
  return j.dump(2) + "\n";
}

}  // namespace axo::ident
