#include "axo/ident/validate/validation_series.hpp"

#include <filesystem>
#include <set>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/number_text.hpp"

namespace axo::ident {

namespace {

namespace fs = std::filesystem;

std::string safe_name(std::string s) {
  for (char& c : s)
    if (c == '/' || c == ':' || c == '@' || c == ' ' || c == '\\') c = '_';
  return s;
}

/// "rad/s" -> "rad_s", "N m" -> "N_m": a unit inside a column name.
std::string unit_tag(const std::string& unit) { return safe_name(unit); }

}  // namespace

std::string series_csv(const ValidatedRecord& r) {
  const std::string u = unit_tag(r.unit);
  std::string s = "time_s,measured_" + u + ",modelled_" + u + ",residual_" + u + "\n";
  for (std::size_t k = 0; k < r.time_s.size(); ++k)
    s += shortest(r.time_s[k]) + "," + shortest(r.measured[k]) + "," + shortest(r.modelled[k]) +
         "," + shortest(r.measured[k] - r.modelled[k]) + "\n";
  return s;
}

std::vector<std::string> write_validation_series(const std::string& folder,
                                                 const std::vector<PackValidation>& results) {
  std::vector<std::string> written;
  std::set<std::string> used;
  for (const auto& v : results) {
    std::string stem = fs::path(v.pack_path).filename().string();
    if (stem.size() > 5 && stem.ends_with(".json")) stem.resize(stem.size() - 5);
    stem = safe_name(stem);
    std::string dir = stem;
    for (int n = 2; used.count(dir); ++n) dir = stem + "-" + std::to_string(n);
    used.insert(dir);
    const fs::path pack_dir = fs::path(folder) / dir;
    fs::create_directories(pack_dir);
    std::set<std::string> names;
    for (const auto& r : v.records) {
      std::string name = safe_name(r.name);
      for (int n = 2; names.count(name); ++n) name = safe_name(r.name) + "-" + std::to_string(n);
      names.insert(name);
      const std::string path = (pack_dir / (name + ".csv")).string();
      write_file_atomically(path, series_csv(r));
      written.push_back(path);
    }
  }
  return written;
}

}  // namespace axo::ident
