#include "axo/models/pack/pack_signature.hpp"

#include <sodium.h>

#include <stdexcept>

#include "axo/models/pack/pack_checksum.hpp"

namespace axo::models {

namespace {
void init_sodium() {
  if (sodium_init() < 0) throw std::runtime_error("libsodium could not be initialised");
}
}  // namespace

KeyPair generate_key_pair() {
  init_sodium();
  KeyPair k;
  crypto_sign_keypair(k.public_key.data(), k.secret_key.data());
  return k;
}

std::string to_hex(const unsigned char* bytes, std::size_t n) {
  std::string hex(2 * n + 1, '\0');
  sodium_bin2hex(hex.data(), hex.size(), bytes, n);
  hex.pop_back();
  return hex;
}

template <std::size_t N>
std::array<unsigned char, N> from_hex(const std::string& hex, const std::string& what) {
  std::array<unsigned char, N> out{};
  std::size_t len = 0;
  if (hex.size() != 2 * N ||
      sodium_hex2bin(out.data(), N, hex.data(), hex.size(), nullptr, &len, nullptr) != 0 ||
      len != N)
    throw std::invalid_argument(what + ": expected " + std::to_string(2 * N) + " hex digits");
  return out;
}
template PublicKey from_hex<32>(const std::string&, const std::string&);
template SecretKey from_hex<64>(const std::string&, const std::string&);

std::string signed_pack_text(const nlohmann::json& pack) {
  if (!pack.is_object()) throw std::invalid_argument("pack: not a JSON object");
  nlohmann::json copy = pack;
  copy.erase("checksum");
  copy.erase("signature");
  return copy.dump();
}

nlohmann::json sign_pack(nlohmann::json pack, const KeyPair& key) {
  init_sodium();
  if (!pack_checksum_matches(pack))
    throw std::invalid_argument("sign_pack: the pack's checksum does not match its content");
  const std::string text = signed_pack_text(pack);
  std::array<unsigned char, crypto_sign_BYTES> sig{};
  crypto_sign_detached(sig.data(), nullptr, reinterpret_cast<const unsigned char*>(text.data()),
                       text.size(), key.secret_key.data());
  pack["signature"] = {{"algorithm", "ed25519"},
                       {"public_key", to_hex(key.public_key.data(), key.public_key.size())},
                       {"value", to_hex(sig.data(), sig.size())}};
  return seal_pack(std::move(pack));
}

const char* to_string(SignatureStatus s) {
  switch (s) {
    case SignatureStatus::unsigned_pack:
      return "unsigned";
    case SignatureStatus::malformed:
      return "malformed signature";
    case SignatureStatus::invalid:
      return "signature does not verify";
    case SignatureStatus::other_key:
      return "signed by another key";
    case SignatureStatus::valid:
      return "valid signature";
  }
  return "?";
}

SignatureStatus pack_signature_status(const nlohmann::json& pack,
                                      const std::optional<PublicKey>& trusted) {
  init_sodium();
  if (!pack.is_object() || !pack.contains("signature")) return SignatureStatus::unsigned_pack;
  const nlohmann::json& s = pack["signature"];
  if (!s.is_object() || string_field(s, "algorithm") != "ed25519" || !s.contains("public_key") ||
      !s["public_key"].is_string() || !s.contains("value") || !s["value"].is_string())
    return SignatureStatus::malformed;
  PublicKey pk;
  std::array<unsigned char, crypto_sign_BYTES> sig;
  try {
    pk = from_hex<32>(s["public_key"].get<std::string>(), "signature.public_key");
    sig = from_hex<64>(s["value"].get<std::string>(), "signature.value");
  } catch (const std::invalid_argument&) {
    return SignatureStatus::malformed;
  }
  const std::string text = signed_pack_text(pack);
  if (crypto_sign_verify_detached(sig.data(), reinterpret_cast<const unsigned char*>(text.data()),
                                  text.size(), pk.data()) != 0)
    return SignatureStatus::invalid;
  if (trusted && sodium_memcmp(trusted->data(), pk.data(), pk.size()) != 0)
    return SignatureStatus::other_key;
  return SignatureStatus::valid;
}

nlohmann::json public_key_json(const PublicKey& key) {
  return {{"format", "axo-key"},
          {"version", 1},
          {"algorithm", "ed25519"},
          {"public_key", to_hex(key.data(), key.size())}};
}

nlohmann::json secret_key_json(const KeyPair& key) {
  nlohmann::json j = public_key_json(key.public_key);
  j["secret_key"] = to_hex(key.secret_key.data(), key.secret_key.size());
  return j;
}

namespace {
void check_key_envelope(const nlohmann::json& j, const std::string& source) {
  auto bad = [&](const std::string& field, const std::string& why) {
    throw std::invalid_argument(source + ": field '" + field + "': " + why);
  };
  if (!j.is_object()) throw std::invalid_argument(source + ": not a JSON object");
  if (string_field(j, "format") != "axo-key") bad("format", "expected \"axo-key\"");
  if (!j.contains("version") || j["version"] != 1) bad("version", "only version 1 is known");
  if (string_field(j, "algorithm") != "ed25519") bad("algorithm", "expected \"ed25519\"");
  if (!j.contains("public_key") || !j["public_key"].is_string()) bad("public_key", "missing");
}
}  // namespace

PublicKey public_key_from_json(const nlohmann::json& j, const std::string& source) {
  check_key_envelope(j, source);
  return from_hex<32>(j["public_key"].get<std::string>(), source + ": field 'public_key'");
}

KeyPair key_pair_from_json(const nlohmann::json& j, const std::string& source) {
  KeyPair k;
  k.public_key = public_key_from_json(j, source);
  if (!j.contains("secret_key") || !j["secret_key"].is_string())
    throw std::invalid_argument(source + ": field 'secret_key': missing (a public key file?)");
  k.secret_key = from_hex<64>(j["secret_key"].get<std::string>(), source + ": field 'secret_key'");
  // An Ed25519 secret key carries its public key in its second half.
  if (sodium_memcmp(k.secret_key.data() + 32, k.public_key.data(), 32) != 0)
    throw std::invalid_argument(source + ": field 'public_key': does not belong to the secret key");
  return k;
}

}  // namespace axo::models
