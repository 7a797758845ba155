#include "axo/ident/io/json_schema_check.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/numeric_csv.hpp"

namespace axo::ident {

namespace {

std::string field_path(const std::vector<std::string>& context) {
  // valijson's context reads "<root>", "[exercises]", "[0]", ...
  std::string out;
  for (const auto& c : context) {
    if (c == "<root>") continue;
    std::string s = c;
    if (s.size() >= 2 && s.front() == '[' && s.back() == ']') s = s.substr(1, s.size() - 2);
    const bool index = !s.empty() && std::all_of(s.begin(), s.end(), ::isdigit);
    if (index) {
      out.push_back('[');
      out.append(s);
      out.push_back(']');
    } else {
      if (!out.empty()) out.push_back('.');
      out.append(s);
    }
  }
  return out.empty() ? "(top level)" : out;
}

const valijson::Schema& compiled(const std::string& schema_text) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<valijson::Schema>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[schema_text];
  if (!slot) {
    auto sch = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser;
    const nlohmann::json doc = nlohmann::json::parse(schema_text);
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    parser.populateSchema(adapter, *sch);
    slot = std::move(sch);
  }
  return *slot;
}

}  // namespace

nlohmann::json parse_json_text(const std::string& path, const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t byte = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const long line = 1 + static_cast<long>(std::count(
                              text.begin(), text.begin() + static_cast<long>(byte), '\n'));
    std::string what = e.what();
    const auto tag = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] "
    if (tag != std::string::npos) what = what.substr(tag + 2);
    throw InputError(path, text.empty() ? 0 : line, "not valid JSON: " + what);
  } catch (const nlohmann::json::exception& e) {
    // E.g. a number too large for a double (out_of_range 406), found by the fuzzer: no byte
    // position is given, so no line either.
    std::string what = e.what();
    const auto tag = what.find("] ");
    if (tag != std::string::npos) what = what.substr(tag + 2);
    throw InputError(path, 0, "not valid JSON: " + what);
  }
}

void check_against_schema(const std::string& path, const nlohmann::json& document,
                          const std::string& schema_text) {
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(document);
  if (validator.validate(compiled(schema_text), adapter, &results)) return;
  // Report the innermost (most specific) violation: the one with the longest context.
  valijson::ValidationResults::Error best, err;
  while (results.popError(err))
    if (err.context.size() > best.context.size()) best = err;
  throw InputError(path, 0, "field '" + field_path(best.context) + "': " + best.description);
}

nlohmann::json configuration_with_patch(const char* defaults_text, const std::string& user_path) {
  nlohmann::json j = nlohmann::json::parse(defaults_text);
  if (!user_path.empty()) {
    const nlohmann::json patch = parse_json_text(user_path, read_text_file(user_path));
    if (!patch.is_object()) throw InputError(user_path, 0, "a configuration must be a JSON object");
    j.merge_patch(patch);
  }
  return j;
}

}  // namespace axo::ident
