#include "axo/ident/io/pack_file.hpp"

#include "axo/ident/io/json_schema_check.hpp"
#include "axo/ident/io/numeric_csv.hpp"

namespace axo::ident {

nlohmann::json read_pack_file(const std::string& path) {
  nlohmann::json pack = parse_json_text(path, read_text_file(path));
  reading_pack_file(path, [&] { return models::read_envelope(pack); });
  return pack;
}

models::PackKind pack_kind(const nlohmann::json& pack) {
  return models::parse_pack_kind(pack.at("kind").get<std::string>());
}

}  // namespace axo::ident
