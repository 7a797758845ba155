#include "axo/ident/synth/emg_replay.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>

#include "axo/arm/emg_source.hpp"
#include "axo/ident/io/myo_log.hpp"

namespace axo::ident {

void replay_emg(const std::vector<std::string>& files, double speed, double skip_s, FILE* out) {
  std::vector<arm::EmgRow> rows;
  for (std::size_t b = 0; b < files.size(); ++b) {
    const MyoEmgLog log = read_myo_emg(files[b]);
    for (std::size_t k = 0; k < log.size(); ++k)
      rows.push_back({static_cast<int>(b), log.time_s[k], log.pod[k]});
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const arm::EmgRow& a, const arm::EmgRow& b) { return a.time_s < b.time_s; });
  if (rows.empty()) return;
  std::signal(SIGPIPE, SIG_DFL);  // the reader went away: end quietly
  const double t0 = rows.front().time_s + skip_s;
  const auto start = std::chrono::steady_clock::now();
  for (const arm::EmgRow& r : rows) {
    if (r.time_s < t0) continue;
    std::this_thread::sleep_until(start +
                                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>((r.time_s - t0) / speed)));
    std::fputs(arm::emg_row_text(r).c_str(), out);
    std::fputc('\n', out);
    std::fflush(out);
  }
}

}  // namespace axo::ident
