// Parameter packs (`docs/reference/formats.md#packs`): the JSON documents the fitters write,
// axo-validate scores and the runtime loads.
//
// This header holds what every side agrees on: the canonical serialisation (keys sorted, no
// whitespace, the `checksum` field removed), its SHA-256 (libsodium), and sealing a pack (adding
// the checksum) and verifying it. Building a pack from fitted parameters lives with the fitters;
// loading one into the controller lives with the runtime.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace axo::models {

inline constexpr const char* kPackFormat = "axo-pack";
inline constexpr int kPackVersion = 1;

/// Canonical serialisation: the pack without its `checksum`, keys sorted, no whitespace.
std::string canonical_pack_text(const nlohmann::json& pack);

/// "sha256:<hex>" of the canonical serialisation.
std::string pack_checksum(const nlohmann::json& pack);

/// Lower-case hex SHA-256 of arbitrary bytes.
std::string sha256_hex(const std::string& bytes);

/// Returns the pack with its `checksum` field set.
nlohmann::json seal_pack(nlohmann::json pack);

/// True when the pack carries a checksum and it matches its content.
bool pack_checksum_matches(const nlohmann::json& pack);

/// j[key] when j is an object and j[key] a string; otherwise `fallback`. Never throws (unlike
/// nlohmann's value(), which throws when the field has another type: found by the fuzzer).
std::string string_field(const nlohmann::json& j, const char* key,
                         const std::string& fallback = "");

}  // namespace axo::models
