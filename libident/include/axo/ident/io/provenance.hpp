// Where a result came from: the time, the exact command, and the SHA-256 of each input file, as
// every pack records them (`docs/reference/formats.md#packs`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace axo::ident {

/// UTC now as "YYYY-MM-DDThh:mm:ssZ"; SOURCE_DATE_EPOCH, when set, replaces now (reproducible
/// builds convention).
std::string iso_time_now();

/// The command line, arguments single-quoted where the shell would need it.
std::string command_line(int argc, const char* const* argv);

/// Lower-case hex SHA-256 of a file's bytes; throws InputError when it cannot be read.
std::string file_sha256(const std::string& path);

/// [{"path": p, "sha256": h}, ...]
nlohmann::json input_records(const std::vector<std::string>& paths);

/// Reads a pack, refusing invalid JSON or a checksum that does not match its content.
nlohmann::json read_pack_file(const std::string& path);

}  // namespace axo::ident
