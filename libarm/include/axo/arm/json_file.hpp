// Reading a JSON document from a file on the arm (packs, keys, link configurations): the error
// names the file and what is wrong with it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace axo::arm {

/// Throws std::runtime_error "PATH: cannot open: ..." or "PATH: not a JSON document: ...".
nlohmann::json read_json_file(const std::string& path);

}  // namespace axo::arm
