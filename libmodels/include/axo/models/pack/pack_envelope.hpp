// The envelope every pack shares (`docs/reference/formats.md#packs`): format, version, kind, when
// and by what it was made, the SHA-256 of its inputs, its checksum and, when signed, its
// signature. A pack is its envelope plus a body whose `parameters` the per-kind codecs read and
// write (motor_parameters.hpp, muscle_parameters.hpp).
//
// `seal` is the one way a pack is made: it sets the envelope's fields on the body and adds the
// checksum. `read_envelope` is the one way a pack is checked before its body is trusted: format,
// version, kind (when one is expected), and a checksum that matches the content. Both throw
// FieldError naming the field.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "axo/models/pack/field_error.hpp"
#include "axo/models/pack/pack_checksum.hpp"

namespace axo::models {

enum class PackKind { joint_motor, arm, muscle };

/// "joint-motor", "arm", "muscle": the `kind` field.
const char* to_string(PackKind kind);
/// Throws FieldError("kind", ...) for any other text.
PackKind parse_pack_kind(const std::string& text);

struct PackTool {
  std::string name;     ///< the command that made the pack
  std::string version;  ///< its version
  std::string command;  ///< the command line, quoted for a shell (empty when not recorded)
};

struct PackInput {
  std::string path;
  std::string sha256;  ///< lower-case hex of the file's bytes
};

struct PackEnvelope {
  std::string format{kPackFormat};
  int version{kPackVersion};
  PackKind kind{PackKind::joint_motor};
  std::string created;  ///< "YYYY-MM-DDThh:mm:ssZ" (empty in packs that did not record it)
  PackTool tool;
  std::vector<PackInput> inputs;
  std::string checksum;                     ///< "sha256:<hex>" as read, or as seal computed it
  std::optional<nlohmann::json> signature;  ///< as found; pack_signature.hpp verifies it
};

/// The pack: `body` (an object holding `parameters` and whatever the kind records) with the
/// envelope's format, version, kind, created, tool and inputs set, and its checksum. The
/// envelope's checksum and signature are not used: sealing an edited pack drops a signature.
nlohmann::json seal(const PackEnvelope& envelope, nlohmann::json body);

/// The envelope of a pack, refusing (FieldError) a document that is not an object, another
/// format or version, an unknown kind, a missing checksum or one that does not match the content.
/// `created`, `tool` and `inputs` are read when present (packs from before they were recorded
/// load), refused when of the wrong type.
PackEnvelope read_envelope(const nlohmann::json& pack);

/// As above, and refuses a pack of another kind ("expected 'arm', found 'muscle'").
PackEnvelope read_envelope(const nlohmann::json& pack, PackKind expected);

/// The pack's `parameters` object, which the kind's codec reads; FieldError when it is missing or
/// not an object.
const nlohmann::json& pack_parameters(const nlohmann::json& pack);

}  // namespace axo::models
