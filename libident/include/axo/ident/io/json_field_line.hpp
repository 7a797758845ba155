// Where a field of a JSON document is, by line, so that a refusal can name the line a person
// edits: nlohmann::json keeps no positions, so the text is scanned (strings and nesting honoured).
#pragma once

#include <string>
#include <variant>
#include <vector>

namespace axo::ident {

/// A step into a document: an object's key or an array's index.
using JsonStep = std::variant<std::string, std::size_t>;

/// The 1-based line where the value at `path` begins in `text` (for a key, the line of the key),
/// or 0 when it is not found (the caller then names the field alone).
long json_field_line(const std::string& text, const std::vector<JsonStep>& path);

}  // namespace axo::ident
