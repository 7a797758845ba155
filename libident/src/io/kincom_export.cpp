#include "axo/ident/io/kincom_export.hpp"

#include <map>
#include <numbers>
#include <sstream>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/number_text.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/value_checks.hpp"

namespace axo::ident {

const char* to_string(Exercise e) { return e == Exercise::flexion ? "flexion" : "extension"; }

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

namespace {

using Metadata = std::map<std::string, std::pair<std::string, long>>;  ///< key -> value, line

/// The metadata block: leading lines that start with '#' (blank lines allowed), the first the
/// format's own. `meta_lines` receives the block's last line.
Metadata read_metadata(const std::string& path, const std::string& text, long& meta_lines) {
  std::istringstream in(text);
  std::string raw;
  long line_no = 0;
  meta_lines = 0;
  bool magic = false;
  Metadata meta;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string l = trim(raw);
    if (l.empty()) {
      meta_lines = line_no;
      continue;
    }
    if (l[0] != '#') break;
    meta_lines = line_no;
    const std::string body = trim(l.substr(1));
    if (!magic) {
      if ("# " + body != kKinComFirstLine)
        throw InputError(
            path, line_no,
            std::string("expected the first line '") + kKinComFirstLine + "', found '" + l + "'");
      magic = true;
      continue;
    }
    const auto colon = body.find(':');
    if (colon == std::string::npos)
      throw InputError(path, line_no, "metadata line '" + l + "' is not '# key: value'");
    const std::string key = trim(body.substr(0, colon));
    const std::string value = trim(body.substr(colon + 1));
    if (meta.count(key)) throw InputError(path, line_no, "metadata key '" + key + "' repeated");
    meta[key] = {value, line_no};
  }
  if (!magic)
    throw InputError(path, 1,
                     text.empty()
                         ? std::string("empty file: a Kin-Com export begins with the line '") +
                               kKinComFirstLine + "'"
                         : std::string("expected the first line '") + kKinComFirstLine + "'");
  return meta;
}

/// The export's fields from its metadata: every key known, every one present, numbers in range.
void read_fields(const std::string& path, const Metadata& meta, KinComExport& k) {
  static const char* known[] = {"subject",     "exercise",    "mode",
                                "speed_deg_s", "lever_arm_m", "sample_rate_hz"};
  for (const auto& [key, v] : meta) {
    bool ok = false;
    for (const char* kk : known) ok = ok || key == kk;
    if (!ok) throw InputError(path, v.second, "unknown metadata key '" + key + "'");
  }
  auto need = [&](const char* key) -> const std::pair<std::string, long>& {
    const auto it = meta.find(key);
    if (it == meta.end())
      throw InputError(path, 0, std::string("metadata key '") + key + "' is missing");
    return it->second;
  };
  auto number = [&](const char* key, double lo, double hi, const char* unit) {
    const auto& [v, l] = need(key);
    const double x = parse_finite_number(path, l, key, v.c_str());
    check_range(path, l, key, x, lo, hi, unit);
    return x;
  };
  k.subject = need("subject").first;
  const auto& [v, l] = need("exercise");
  if (v == "flexion")
    k.exercise = Exercise::flexion;
  else if (v == "extension")
    k.exercise = Exercise::extension;
  else
    throw InputError(path, l, "unknown exercise '" + v + "' (expected flexion or extension)");
  k.mode = need("mode").first;
  k.speed_deg_s = number("speed_deg_s", 0.0, 500.0, "deg/s");
  k.lever_arm_m = number("lever_arm_m", 0.05, 1.0, "m");
  k.sample_rate_Hz = number("sample_rate_hz", 1.0, 10000.0, "Hz");
}

}  // namespace

KinComExport read_kincom_export(const std::string& path) {
  const std::string text = read_text_file(path);
  KinComExport k;
  k.path = path;
  long meta_lines = 0;
  read_fields(path, read_metadata(path, text, meta_lines), k);
  NumericCsvOptions opt;
  opt.skip_lines = meta_lines;
  const NumericTable t =
      parse_numeric_csv(path, text, {"angle_deg", "velocity_deg_s", "force_n"}, opt);
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  const double sign = k.exercise == Exercise::flexion ? 1.0 : -1.0;
  k.line = t.line;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    check_range(path, t.line[r], "angle_deg", t.at(r, 0), -30.0, 180.0, "deg");
    check_range(path, t.line[r], "velocity_deg_s", t.at(r, 1), -1000.0, 1000.0, "deg/s");
    check_range(path, t.line[r], "force_n", t.at(r, 2), 0.0, 5000.0, "N");
    k.angle_rad.push_back(t.at(r, 0) * kDegToRad);
    k.velocity_rad_s.push_back(t.at(r, 1) * kDegToRad);
    k.force_N.push_back(t.at(r, 2));
    k.torque_Nm.push_back(sign * t.at(r, 2) * k.lever_arm_m);
  }
  return k;
}

std::string kincom_export_text(const KinComExportRows& r) {
  std::string out = std::string(kKinComFirstLine) + "\n# subject: " + r.subject +
                    "\n# exercise: " + to_string(r.exercise) + "\n# mode: " + r.mode +
                    "\n# speed_deg_s: " + fixed(r.speed_deg_s, 0) +
                    "\n# lever_arm_m: " + fixed_trimmed(r.lever_arm_m) +
                    "\n# sample_rate_hz: " + fixed_trimmed(r.sample_rate_Hz) + "\n" +
                    kKinComColumns + "\n";
  for (std::size_t j = 0; j < r.angle_deg.size(); ++j)
    out += fixed(r.angle_deg[j], 2) + "," + fixed(r.velocity_deg_s[j], 2) + "," +
           fixed(r.force_N[j], 1) + "\n";
  return out;
}

}  // namespace axo::ident
