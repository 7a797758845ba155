#include "axo/ident/io/json_field_line.hpp"

#include <algorithm>
#include <cctype>

namespace axo::ident {

namespace {

/// A cursor over the text that skips whitespace and whole values.
struct Scanner {
  const std::string& s;
  std::size_t i{0};

  void space() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  /// Past a string starting at i (on its quote); returns its content (escapes kept raw).
  std::string string() {
    std::string out;
    ++i;
    while (i < s.size() && s[i] != '"') {
      if (s[i] == '\\' && i + 1 < s.size()) out += s[i++];
      out += s[i++];
    }
    ++i;
    return out;
  }
  /// Past one value of any kind.
  void value() {
    space();
    if (i >= s.size()) return;
    if (s[i] == '"') {
      string();
      return;
    }
    if (s[i] == '{' || s[i] == '[') {
      int depth = 0;
      while (i < s.size()) {
        const char c = s[i];
        if (c == '"') {
          string();
          continue;
        }
        if (c == '{' || c == '[') ++depth;
        if (c == '}' || c == ']') --depth;
        ++i;
        if (depth == 0) return;
      }
      return;
    }
    while (i < s.size() && s[i] != ',' && s[i] != '}' && s[i] != ']') ++i;
  }
  /// From an object's or array's opening bracket at i, to the member `step`; false if absent.
  bool enter(const JsonStep& step) {
    space();
    if (i >= s.size()) return false;
    const bool object = s[i] == '{';
    if (!object && s[i] != '[') return false;
    ++i;
    for (std::size_t index = 0;; ++index) {
      space();
      if (i >= s.size() || s[i] == '}' || s[i] == ']') return false;
      if (object) {
        const std::size_t key_at = i;
        const std::string key = string();
        space();
        ++i;  // ':'
        if (std::holds_alternative<std::string>(step) && std::get<std::string>(step) == key) {
          space();
          key_pos = key_at;
          return true;
        }
      } else if (std::holds_alternative<std::size_t>(step) &&
                 std::get<std::size_t>(step) == index) {
        space();
        key_pos = i;
        return true;
      }
      value();
      space();
      if (i < s.size() && s[i] == ',') ++i;
    }
  }
  std::size_t key_pos{0};
};

}  // namespace

long json_field_line(const std::string& text, const std::vector<JsonStep>& path) {
  Scanner sc{text};
  for (const JsonStep& step : path)
    if (!sc.enter(step)) return 0;
  const std::size_t at = path.empty() ? 0 : sc.key_pos;
  return 1 +
         static_cast<long>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

}  // namespace axo::ident
