#include "axo/models/pack/pack_envelope.hpp"

namespace axo::models {

const char* to_string(PackKind kind) {
  switch (kind) {
    case PackKind::joint_motor:
      return "joint-motor";
    case PackKind::arm:
      return "arm";
    case PackKind::muscle:
      return "muscle";
  }
  return "?";
}

PackKind parse_pack_kind(const std::string& text) {
  for (PackKind k : {PackKind::joint_motor, PackKind::arm, PackKind::muscle})
    if (text == to_string(k)) return k;
  throw FieldError("kind", "'" + text + "' is not a pack kind (joint-motor, arm or muscle)");
}

nlohmann::json seal(const PackEnvelope& envelope, nlohmann::json body) {
  if (!body.is_object()) throw FieldError("", "a pack's body must be a JSON object");
  body.erase("checksum");
  body.erase("signature");
  body["format"] = envelope.format;
  body["version"] = envelope.version;
  body["kind"] = to_string(envelope.kind);
  body["created"] = envelope.created;
  body["tool"] = {{"name", envelope.tool.name}, {"version", envelope.tool.version}};
  if (!envelope.tool.command.empty()) body["tool"]["command"] = envelope.tool.command;
  nlohmann::json inputs = nlohmann::json::array();
  for (const PackInput& in : envelope.inputs)
    inputs.push_back({{"path", in.path}, {"sha256", in.sha256}});
  body["inputs"] = inputs;
  return seal_pack(std::move(body));
}

namespace {

std::string optional_string(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) return "";
  if (!it->is_string()) throw FieldError(where + key, "expected a string");
  return it->get<std::string>();
}

PackEnvelope read(const nlohmann::json& pack, const PackKind* expected) {
  if (!pack.is_object()) throw FieldError("", "a pack must be a JSON object");
  PackEnvelope e;
  if (string_field(pack, "format") != kPackFormat)
    throw FieldError("format", std::string("expected \"") + kPackFormat + "\"");
  e.format = kPackFormat;
  if (!pack.contains("version") || pack["version"] != kPackVersion)
    throw FieldError("version", "only version " + std::to_string(kPackVersion) + " is known");
  e.version = kPackVersion;
  if (!pack.contains("kind") || !pack["kind"].is_string())
    throw FieldError("kind", "missing or not a string");
  if (expected && pack["kind"] != to_string(*expected))
    throw FieldError("kind", std::string("expected '") + to_string(*expected) + "', found '" +
                                 pack["kind"].get<std::string>() + "'");
  e.kind = parse_pack_kind(pack["kind"].get<std::string>());
  if (!pack.contains("checksum") || !pack["checksum"].is_string())
    throw FieldError("checksum", "missing (an unsealed pack is refused)");
  if (!pack_checksum_matches(pack))
    throw FieldError("checksum", "does not match the pack's content (edited or damaged)");
  e.checksum = pack["checksum"].get<std::string>();
  e.created = optional_string(pack, "created", "");
  if (const auto t = pack.find("tool"); t != pack.end()) {
    if (!t->is_object()) throw FieldError("tool", "expected an object");
    e.tool = {optional_string(*t, "name", "tool."), optional_string(*t, "version", "tool."),
              optional_string(*t, "command", "tool.")};
  }
  if (const auto in = pack.find("inputs"); in != pack.end()) {
    if (!in->is_array()) throw FieldError("inputs", "expected a list");
    for (std::size_t k = 0; k < in->size(); ++k) {
      const std::string w = "inputs[" + std::to_string(k) + "].";
      if (!(*in)[k].is_object()) throw FieldError(w.substr(0, w.size() - 1), "expected an object");
      e.inputs.push_back(
          {optional_string((*in)[k], "path", w), optional_string((*in)[k], "sha256", w)});
    }
  }
  if (const auto s = pack.find("signature"); s != pack.end()) e.signature = *s;
  return e;
}

}  // namespace

PackEnvelope read_envelope(const nlohmann::json& pack) { return read(pack, nullptr); }

PackEnvelope read_envelope(const nlohmann::json& pack, PackKind expected) {
  return read(pack, &expected);
}

const nlohmann::json& pack_parameters(const nlohmann::json& pack) {
  if (!pack.is_object() || !pack.contains("parameters") || !pack["parameters"].is_object())
    throw FieldError("parameters", "missing");
  return pack["parameters"];
}

}  // namespace axo::models
