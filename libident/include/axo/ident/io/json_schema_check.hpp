// JSON Schema (draft 4/7 subset) validation with valijson (Debian: libvalijson-dev), turning the
// first, most specific violation into an InputError that names the file and the field.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace axo::ident {

/// Parses `text` as JSON, or throws InputError with the line of the syntax error.
nlohmann::json parse_json_text(const std::string& path, const std::string& text);

/// A tool's compiled-in configuration (`defaults_text`, from configs/) with the user's file merged
/// over it (RFC 7386 merge patch), or the defaults alone when `user_path` is empty; throws
/// InputError naming the file when it is not JSON or not an object.
nlohmann::json configuration_with_patch(const char* defaults_text, const std::string& user_path);

/// Throws InputError("<path>: field '<a.b[2].c>': <what is wrong>") on the first violation.
void check_against_schema(const std::string& path, const nlohmann::json& document,
                          const std::string& schema_text);

}  // namespace axo::ident
