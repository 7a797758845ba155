#include "axo/ident/motor/log_intake.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace axo::ident {

namespace {

/// Regular files in `dir` named PREFIX*.log, in name order.
std::vector<std::string> logs_in(const fs::path& dir, const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind(prefix, 0) == 0 && name.size() > prefix.size() + 4 &&
        name.compare(name.size() - 4, 4, ".log") == 0)
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool is_folder(const std::string& path) {
  std::error_code ec;
  return !path.empty() && fs::is_directory(path, ec);
}

}  // namespace

std::vector<std::string> joint_log_arguments(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    if (is_folder(a)) {
      const auto logs = logs_in(a, "motor1_");
      if (logs.empty())
        throw InputError(a, 0,
                         "this folder holds no motor1_*.log (the tested channel of a bench test)");
      out.insert(out.end(), logs.begin(), logs.end());
    } else {
      const auto at = a.rfind('@');
      if (at != std::string::npos && is_folder(a.substr(0, at)))
        throw InputError(a.substr(0, at), 0,
                         "a window (@START:END) applies to one log, not to a folder");
      out.push_back(a);
    }
  }
  return out;
}

std::vector<std::string> arm_pair_arguments(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    if (!is_folder(a)) {
      out.push_back(a);
      continue;
    }
    std::size_t found = 0;
    for (const std::string& elbow : logs_in(a, "motor1_")) {
      const fs::path e(elbow);
      const fs::path shoulder = e.parent_path() / ("motor2_" + e.filename().string().substr(7));
      std::error_code ec;
      if (!fs::is_regular_file(shoulder, ec)) continue;
      out.push_back(shoulder.string() + ":" + elbow);
      ++found;
    }
    if (found == 0)
      throw InputError(a, 0,
                       "this folder holds no pair motor2_X.log:motor1_X.log (the two-joint logs)");
  }
  return out;
}

UnusableLog::UnusableLog(const std::string& file, const std::string& problem,
                         LogScreening screening)
    : InputError(file, 0, problem), screening_(std::move(screening)) {}

SkippedLog skipped_log(const std::string& argument, const char* role, const InputError& error) {
  SkippedLog s{argument,     role,        std::nullopt, {}, std::string(error.what()),
               error.file(), error.line()};
  if (const auto* u = dynamic_cast<const UnusableLog*>(&error)) {
    const LogScreening& sc = u->screening();
    s.usable_s = sc.duration_s - sc.excluded_s;
    for (const auto& f : sc.findings)
      if (std::find(s.findings.begin(), s.findings.end(), to_string(f.kind)) == s.findings.end())
        s.findings.emplace_back(to_string(f.kind));
  }
  return s;
}

std::string skipped_table(const std::vector<SkippedLog>& skipped) {
  if (skipped.empty()) return "";
  std::size_t wide = 3;
  for (const auto& s : skipped) wide = std::max(wide, fs::path(s.log).filename().string().size());
  char buf[512];
  std::snprintf(buf, sizeof buf, "skipped logs (%zu):\n  %-*s  %-10s  %8s  %-28s  %s\n",
                skipped.size(), static_cast<int>(wide), "log", "role", "usable", "findings",
                "why skipped");
  std::string out = buf;
  for (const auto& s : skipped) {
    std::string findings;
    for (const auto& f : s.findings) findings += (findings.empty() ? "" : ", ") + f;
    char usable[32] = "-";
    if (s.usable_s) std::snprintf(usable, sizeof usable, "%.1f s", *s.usable_s);
    std::snprintf(buf, sizeof buf, "  %-*s  %-10s  %8s  %-28s  ", static_cast<int>(wide),
                  fs::path(s.log).filename().string().c_str(), s.role.c_str(), usable,
                  findings.empty() ? "-" : findings.c_str());
    out += buf + s.why + "\n";
  }
  return out;
}

nlohmann::json to_json(const std::vector<SkippedLog>& skipped) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : skipped)
    out.push_back({{"log", s.log},
                   {"role", s.role},
                   {"usable_s", s.usable_s ? nlohmann::json(*s.usable_s) : nullptr},
                   {"findings", s.findings},
                   {"why", s.why}});
  return out;
}

}  // namespace axo::ident
