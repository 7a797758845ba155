#include "axo/models/pack/pack_checksum.hpp"

#include <sodium.h>

#include <array>
#include <stdexcept>

namespace axo::models {

std::string sha256_hex(const std::string& bytes) {
  std::array<unsigned char, crypto_hash_sha256_BYTES> digest{};
  crypto_hash_sha256(digest.data(), reinterpret_cast<const unsigned char*>(bytes.data()),
                     bytes.size());
  std::array<char, 2 * crypto_hash_sha256_BYTES + 1> hex{};
  sodium_bin2hex(hex.data(), hex.size(), digest.data(), digest.size());
  return std::string(hex.data());
}

std::string canonical_pack_text(const nlohmann::json& pack) {
  if (!pack.is_object()) throw std::invalid_argument("pack: not a JSON object");
  nlohmann::json copy = pack;
  copy.erase("checksum");
  // nlohmann::json keeps object keys sorted (std::map) and dump() without indent writes no
  // whitespace; strings stay UTF-8.
  return copy.dump();
}

std::string pack_checksum(const nlohmann::json& pack) {
  return "sha256:" + sha256_hex(canonical_pack_text(pack));
}

nlohmann::json seal_pack(nlohmann::json pack) {
  pack["checksum"] = pack_checksum(pack);
  return pack;
}

bool pack_checksum_matches(const nlohmann::json& pack) {
  if (!pack.is_object() || !pack.contains("checksum") || !pack["checksum"].is_string())
    return false;
  return pack["checksum"].get<std::string>() == pack_checksum(pack);
}

std::string string_field(const nlohmann::json& j, const char* key, const std::string& fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

}  // namespace axo::models
