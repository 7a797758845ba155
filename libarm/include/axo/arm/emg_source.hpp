// Live EMG for axo-arm's admittance and torque modes:
// `docs/reference/formats.md#myo-emg-and-imu-logs` EMG rows as a Myo bridge streams them, read
// without blocking the control loop.
//
// A source is `-` (standard input), a FIFO, a UNIX stream socket (connected to), or a regular file
// (read as it grows, like `tail -f`). A row is either band-prefixed, `<band>,<time>,<pod1>..<pod8>`
// (one source carrying both bands), or plain `<time>,<pod1>..<pod8>`, which takes the source's own
// band (the first --emg is band 0, the second band 1). Header lines (`time,...`, `band,...`) are
// skipped. A malformed row is counted and dropped, not fatal: EMG is the wearer's intent, not the
// arm's state, and the estimator ramps its output to zero when EMG goes stale
// (torque_estimator.hpp). poll() reads what is there and returns; it allocates nothing once
// running.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace axo::arm {

struct EmgRow {
  int band{};
  double time_s{};
  std::array<int, 8> pods{};
};

/// One band-prefixed row as the sources read it: "band,time,pod1,...,pod8" (time to 1 us).
std::string emg_row_text(const EmgRow& row);

class EmgSource {
 public:
  /// Opens `spec`; throws std::runtime_error naming it and the reason.
  EmgSource(const std::string& spec, int default_band);
  ~EmgSource();
  EmgSource(const EmgSource&) = delete;
  EmgSource& operator=(const EmgSource&) = delete;

  /// Reads what is available and calls `sink` for each complete row, in order.
  template <class Sink>
  void poll(Sink&& sink) {
    rows_.clear();
    read_available();
    for (const EmgRow& r : rows_) sink(r);
  }
  std::size_t rows_read() const noexcept { return good_; }
  std::size_t rows_rejected() const noexcept { return bad_; }

 private:
  void read_available();
  void finish_line();
  int fd_{-1};
  bool owns_fd_{true}, ended_{false}, regular_file_{false};
  int default_band_{0};
  std::array<char, 256> line_{};
  std::size_t line_len_{0};
  bool overlong_{false};
  std::vector<EmgRow> rows_;
  std::size_t good_{0}, bad_{0};
};

/// Parses one row as described above; false for a header, blank or malformed line (`malformed`
/// tells the two apart).
bool parse_emg_row(const char* begin, const char* end, int default_band, EmgRow& row,
                   bool& malformed) noexcept;

}  // namespace axo::arm
