// Signed packs: an Ed25519 signature (libsodium) over a pack, so the runtime can be told
// to load only packs a known key signed.
//
// The signature covers the canonical serialisation of the pack without its `checksum` and
// `signature` fields (keys sorted, no whitespace, as pack.hpp), and is stored as
//   "signature": {"algorithm": "ed25519", "public_key": "<64 hex>", "value": "<128 hex>"}
// after which the pack is resealed (the checksum then covers the signature too). Changing any
// byte of the content breaks the checksum, and resealing a changed pack breaks the signature.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace axo::models {

using PublicKey = std::array<unsigned char, 32>;
using SecretKey = std::array<unsigned char, 64>;

struct KeyPair {
  PublicKey public_key{};
  SecretKey secret_key{};
};

/// A new key pair from libsodium's CSPRNG.
KeyPair generate_key_pair();

std::string to_hex(const unsigned char* bytes, std::size_t n);
/// Throws std::invalid_argument naming `what` unless `hex` is exactly 2 n hex digits.
template <std::size_t N>
std::array<unsigned char, N> from_hex(const std::string& hex, const std::string& what);

/// The bytes the signature covers.
std::string signed_pack_text(const nlohmann::json& pack);

/// The pack signed with `key` and resealed. Throws std::invalid_argument when the pack's checksum
/// does not match its content (sign only what you have verified).
nlohmann::json sign_pack(nlohmann::json pack, const KeyPair& key);

enum class SignatureStatus {
  unsigned_pack,  ///< no `signature` field
  malformed,      ///< a `signature` field that is not {algorithm: ed25519, public_key, value}
  invalid,        ///< the signature does not verify against its own public key
  other_key,      ///< valid, but made by another key than the trusted one
  valid,          ///< valid (and by the trusted key, when one is given)
};
const char* to_string(SignatureStatus s);

SignatureStatus pack_signature_status(const nlohmann::json& pack,
                                      const std::optional<PublicKey>& trusted = std::nullopt);

/// Key files: {"format": "axo-key", "version": 1, "algorithm": "ed25519", "public_key": hex} and,
/// for the secret half, also "secret_key": hex. Reading throws std::invalid_argument naming the
/// source and field.
nlohmann::json public_key_json(const PublicKey& key);
nlohmann::json secret_key_json(const KeyPair& key);
PublicKey public_key_from_json(const nlohmann::json& j, const std::string& source);
KeyPair key_pair_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace axo::models
