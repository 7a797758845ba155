// The bad-input matrix: for each format and each class of damage, the real command line
// must exit non-zero, name the file and the line (or the field), and leave the output file as it
// was (absent, or unchanged when it existed). The README shows the matrix as a table; this test
// prints it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kData = axo::test::source_dir() / "datasets/synthetic";

using axo::test::slurp;
constexpr auto run = &axo::test::run_command;

/// Lines, keeping comment lines (#) apart: header = first non-comment line.
struct Table {
  std::vector<std::string> comments, rows;  // rows[0] is the header
};

Table split(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    (line.rfind('#', 0) == 0 && t.rows.empty() ? t.comments : t.rows).push_back(line);
  return t;
}

std::string join(const Table& t) {
  std::string s;
  for (const auto& c : t.comments) s += c + "\n";
  for (const auto& r : t.rows) s += r + "\n";
  return s;
}

std::vector<std::string> fields(const std::string& row) {
  std::vector<std::string> f;
  std::stringstream ss(row);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

std::string unfields(const std::vector<std::string>& f) {
  std::string s;
  for (std::size_t k = 0; k < f.size(); ++k) s += (k ? "," : "") + f[k];
  return s;
}

/// One damage: text in, damaged text out. `col` is a numeric column to spoil, `time` says whether
/// the first column is a clock.
using Damage = std::function<std::string(const std::string&)>;

Table keep(const std::string& text, std::size_t rows) {
  Table t = split(text);
  if (t.rows.size() > rows) t.rows.resize(rows);
  return t;
}

std::map<std::string, Damage> damages(int col) {
  auto set_cell = [col](const std::string& text, std::size_t row, const std::string& v) {
    Table t = keep(text, 400);
    auto f = fields(t.rows.at(row));
    f.at(static_cast<std::size_t>(col)) = v;
    t.rows[row] = unfields(f);
    return join(t);
  };
  return {
      {"empty file", [](const std::string&) { return std::string(); }},
      {"header only", [](const std::string& s) { return join(keep(s, 1)); }},
      {"truncated last line",
       [](const std::string& s) {
         Table t = keep(s, 400);
         std::string& last = t.rows.back();
         last = last.substr(0, last.find(',') + 1);  // cut after the first field
         std::string out = join(t);
         out.pop_back();  // and no final newline
         return out;
       }},
      {"binary garbage",
       [](const std::string&) {
         std::string g;
         for (int k = 0; k < 3000; ++k) g.push_back(static_cast<char>((k * 7919 + 13) % 256));
         return g;
       }},
      {"wrong delimiter",
       [](const std::string& s) {
         std::string t = join(keep(s, 400));
         for (char& c : t)
           if (c == ',') c = ';';
         return t;
       }},
      {"missing column",
       [](const std::string& s) {
         Table t = keep(s, 400);
         for (auto& r : t.rows) r = r.substr(0, r.rfind(','));
         return join(t);
       }},
      {"extra column",
       [](const std::string& s) {
         Table t = keep(s, 400);
         t.rows[0] += ",extra";
         for (std::size_t k = 1; k < t.rows.size(); ++k) t.rows[k] += ",1";
         return join(t);
       }},
      {"non-number", [set_cell](const std::string& s) { return set_cell(s, 5, "abc"); }},
      {"NaN", [set_cell](const std::string& s) { return set_cell(s, 5, "nan"); }},
      {"inf", [set_cell](const std::string& s) { return set_cell(s, 5, "inf"); }},
      {"out of physical range",
       [set_cell](const std::string& s) { return set_cell(s, 5, "1e12"); }},
  };
}

std::map<std::string, Damage> clock_damages() {
  auto at = [](const std::string& s, std::size_t row,
               const std::function<std::string(const std::string&, const std::string&)>& f) {
    Table t = keep(s, 400);
    auto a = fields(t.rows.at(row)), b = fields(t.rows.at(row + 1));
    b[0] = f(a[0], b[0]);
    t.rows[row + 1] = unfields(b);
    return join(t);
  };
  return {
      {"time going backwards",
       [at](const std::string& s) {
         return at(s, 5, [](const std::string& a, const std::string&) {
           return std::to_string(std::stod(a) - 1.0);
         });
       }},
      {"duplicate time",
       [at](const std::string& s) {
         return at(s, 5, [](const std::string& a, const std::string&) { return a; });
       }},
  };
}

struct Format {
  std::string name;
  fs::path good;          ///< a valid file
  std::string file_name;  ///< the name the damaged copy takes
  int column;             ///< a numeric column to spoil
  bool clock;             ///< first column is a clock
  /// Command on the damaged file (in dir), writing `out`.
  std::function<std::string(const fs::path& dir, const fs::path& file, const fs::path& out)>
      command;
  std::vector<std::string> not_applicable{};
  std::map<std::string, Damage> own{};  ///< damages only this format can have
};

std::string tool(const std::string& name) {
  return (fs::path(AXO_TEST_BINARY_DIR) / "apps" / name).string();
}

/// A copy of the bundled wearer's session in dir (what axo-fit-muscle reads).
void copy_session(const fs::path& dir) {
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(kData / "wearer"))
    fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
}

/// A valid controller log (docs/reference/formats.md#controller-logs), written once.
fs::path root_controller_log() {
  const fs::path p =
      fs::temp_directory_path() / ("axo-controller-" + std::to_string(::getpid()) + ".log");
  std::ofstream out(p);
  for (int k = 0; k < 300; ++k)
    out << "S," << 1000 + 5 * k << ",1,157,10,-3," << 150 + k % 7
        << ",12,85,120,1,2,100,0,0,99,-5,-20,60,0\n";
  return p;
}

std::string fit_muscle(const fs::path& dir, const fs::path&, const fs::path& out) {
  return tool("axo-fit-muscle") + " --session " + (dir / "session.json").string() +
         " --evaluations 24 --polish-iterations 1 --out " + out.string();
}

}  // namespace

TEST(BadInputMatrix, EveryFormatAndDamageIsRefusedNamingFileAndLineAndWritesNothing) {
  const std::vector<Format> formats = {
      {"motor log", kData / "elbow/motor1_rs_60_0.15.log", "motor1_bad.log", 2, true,
       [](const fs::path&, const fs::path& f, const fs::path& out) {
         return tool("axo-fit-motor") + " joint --joint elbow --fit " + f.string() + " --out " +
                out.string();
       }},
      {"input log", kData / "elbow/input_rs_60_0.15.log", "input_bad.log", 2, false,
       [](const fs::path&, const fs::path& f, const fs::path& out) {
         (void)out;  // axo-inspect writes no file
         return tool("axo-inspect") + " " + f.string();
       }},
      // docs/reference/formats.md#controller-logs: no header, 20 fields, the clock in the second:
      // "header only" is one valid row, and the clock damages are not applied (the first field is
      // the message tag).
      {"controller log",
       root_controller_log(),
       "controller_bad.log",
       4,
       false,
       [](const fs::path&, const fs::path& f, const fs::path&) {
         return tool("axo-inspect") + " " + f.string();
       },
       {"header only"}},
      {"Myo EMG", kData / "wearer/flexion-1_emg0.csv", "flexion-1_emg0.csv", 4, true, fit_muscle},
      {"Myo IMU", kData / "wearer/flexion-1_imu1.csv", "flexion-1_imu1.csv", 1, true, fit_muscle},
      {"Kin-Com export",
       kData / "wearer/flexion-1_kincom.txt",
       "flexion-1_kincom.txt",
       2,
       false,
       fit_muscle,
       {},
       {{"wrong units flag",
         [](const std::string& text) {
           std::string t = text;
           const auto at = t.find("# speed_deg_s: 60");
           return at == std::string::npos ? t : t.replace(at, 17, "# speed_rad_s: 1.05");
         }}}},
  };
  const fs::path root = fs::temp_directory_path() / ("axo-matrix-" + std::to_string(::getpid()));
  std::map<std::string, std::map<std::string, std::string>> table;  // damage -> format -> verdict
  int cases = 0;
  for (const Format& f : formats) {
    const std::string good = slurp(f.good);
    auto all = damages(f.column);
    for (const auto& [k, v] : f.own) all[k] = v;
    if (f.clock)
      for (auto& [k, v] : clock_damages())
        // docs/reference/formats.md#myo-emg-and-imu-logs: two EMG samples of one packet may share
        // an arrival time.
        if (!(f.name == "Myo EMG" && k == "duplicate time")) all[k] = v;
    for (const auto& [damage, make] : all) {
      if (std::find(f.not_applicable.begin(), f.not_applicable.end(), damage) !=
          f.not_applicable.end())
        continue;
      const fs::path dir = root / std::to_string(cases++);
      copy_session(dir);
      const fs::path file = dir / f.file_name;
      std::ofstream(file, std::ios::binary) << make(good);
      // An output that already exists must not be touched either (every other case: absent).
      const fs::path out = dir / "out.pack.json";
      const bool preexisting = cases % 2 == 0;
      if (preexisting) std::ofstream(out) << "previous\n";
      const auto r = run(f.command(dir, file, out));
      const bool refused = r.status != 0;
      // "<file>:<line>: ..." or "<file>: field '...'" (or the file named with its line elsewhere).
      const std::string name = file.string();
      const bool named = r.output.find(name + ":") != std::string::npos;
      bool line_or_field = r.output.find("field '") != std::string::npos;
      const auto at = r.output.find(name + ":");
      if (at != std::string::npos) {
        const char c = r.output[at + name.size() + 1];
        line_or_field = line_or_field || (c >= '0' && c <= '9');
      }
      const bool untouched = preexisting ? slurp(out) == "previous\n" : !fs::exists(out);
      EXPECT_TRUE(refused) << f.name << " / " << damage << ":\n" << r.output;
      EXPECT_TRUE(named && line_or_field) << f.name << " / " << damage << ":\n" << r.output;
      EXPECT_TRUE(untouched) << f.name << " / " << damage;
      std::string msg = r.output.substr(0, r.output.find('\n'));
      if (at != std::string::npos) msg = r.output.substr(at + dir.string().size() + 1);
      msg = msg.substr(0, msg.find('\n'));
      table[damage][f.name] = refused && named && line_or_field && untouched ? "ok" : "FAIL";
      if (table[damage][f.name] == "ok")
        std::printf("%-16s %-22s %s\n", f.name.c_str(), damage.c_str(), msg.substr(0, 110).c_str());
    }
  }
  // The manifest's own damages.
  const std::string manifest = slurp(kData / "wearer/session.json");
  const std::vector<std::pair<std::string, std::string>> m = {
      {"missing file", "\"flexion-1_kincom.txt\"|\"no-such-file.txt\""},
      {"file outside its folder", "\"flexion-1_kincom.txt\"|\"../outside.txt\""},
      {"non-number", "\"version\": 1|\"version\": \"one\""},
  };
  for (const auto& [damage, edit] : m) {
    const fs::path dir = root / std::to_string(cases++);
    copy_session(dir);
    std::ofstream(root / "outside.txt") << "x\n";
    std::string text = manifest;
    const std::string from = edit.substr(0, edit.find('|')), to = edit.substr(edit.find('|') + 1);
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
    std::ofstream(dir / "session.json") << text;
    const fs::path out = dir / "out.pack.json";
    const auto r = run(fit_muscle(dir, dir / "session.json", out));
    const bool ok = r.status != 0 &&
                    r.output.find((dir / "session.json").string() + ":") != std::string::npos &&
                    r.output.find("field '") != std::string::npos && !fs::exists(out);
    EXPECT_TRUE(ok) << "manifest / " << damage << ":\n" << r.output;
    table[damage]["manifest"] = ok ? "ok" : "FAIL";
    std::printf("%-16s %-22s %s\n", "manifest", damage.c_str(),
                r.output.substr(0, r.output.find('\n')).substr(0, 110).c_str());
  }
  fs::remove_all(root);
  std::printf("%zu damage classes, %d cases\n", table.size(), cases);
}
