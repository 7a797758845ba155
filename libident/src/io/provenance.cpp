#include "axo/ident/io/provenance.hpp"

#include <cstdlib>
#include <ctime>

#include "axo/ident/io/input_error.hpp"
#include "axo/models/pack/pack_checksum.hpp"

namespace axo::ident {

std::string iso_time_now() {
  std::time_t t = std::time(nullptr);
  if (const char* sde = std::getenv("SOURCE_DATE_EPOCH"))
    t = static_cast<std::time_t>(std::atoll(sde));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string command_line(int argc, const char* const* argv) {
  std::string out;
  for (int k = 0; k < argc; ++k) {
    std::string a = argv[k];
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789-_./=:,+@%") == std::string::npos;
    if (!out.empty()) out += ' ';
    if (plain) {
      out += a;
    } else {
      out += '\'';
      for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
      out += '\'';
    }
  }
  return out;
}

std::string command_line_without(int argc, const char* const* argv, const std::string& option) {
  std::vector<const char*> kept;
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == option) {
      ++k;  // and its value
      continue;
    }
    if (a.rfind(option + "=", 0) == 0) continue;
    kept.push_back(argv[k]);
  }
  return command_line(static_cast<int>(kept.size()), kept.data());
}

std::string file_sha256(const std::string& path) {
  // read_text_file refuses NUL bytes, which a binary input may legitimately hold; read raw here.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, 0, "cannot open for hashing");
  std::string bytes;
  char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.append(buf, n);
  std::fclose(f);
  return models::sha256_hex(bytes);
}

models::PackInput hashed_input(const std::string& path) { return {path, file_sha256(path)}; }

std::vector<models::PackInput> hashed_inputs(const std::vector<std::string>& paths) {
  std::vector<models::PackInput> out;
  for (const auto& p : paths) out.push_back(hashed_input(p));
  return out;
}

nlohmann::json to_json(const std::vector<models::PackInput>& inputs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& in : inputs) out.push_back({{"path", in.path}, {"sha256", in.sha256}});
  return out;
}

models::PackEnvelope pack_envelope(const Provenance& p, models::PackKind kind) {
  models::PackEnvelope e;
  e.kind = kind;
  e.created = p.created;
  e.tool = {p.tool, AXO_VERSION, p.command};
  e.inputs = p.inputs;
  return e;
}

}  // namespace axo::ident
