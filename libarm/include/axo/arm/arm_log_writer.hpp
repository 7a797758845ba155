// Writes the controller log off the control path.
//
// The control loop hands each tick's record to push(), which copies it into a fixed ring buffer
// (single producer, single consumer, no lock, no allocation) and returns. A writer thread drains
// the ring every few milliseconds, formats the rows (arm_log_format.hpp) and writes them to
// DIR/arm.log, and with `e3` also DIR/arm.e3.log in the thesis's 19-integer rows
// (`docs/reference/formats.md#controller-logs`). If the disk falls so far behind that the ring
// fills, records are dropped and counted (never blocking the controller); close() drains what is
// left and reports the count.
#pragma once

#include <array>
#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "axo/arm/arm_log_format.hpp"

namespace axo::arm {

class ArmLogWriter {
 public:
  /// Creates DIR if needed and opens the log file(s); throws std::runtime_error naming the path
  /// and the reason when it cannot. `capacity` records (default 60 s at 200 Hz).
  ArmLogWriter(const std::string& dir, bool e3, std::size_t capacity = 12000);
  ~ArmLogWriter();
  ArmLogWriter(const ArmLogWriter&) = delete;
  ArmLogWriter& operator=(const ArmLogWriter&) = delete;

  /// Real-time safe: copies the record or, when the ring is full, counts it as dropped.
  void push(const ArmLogRecord& r) noexcept;
  /// A free-text event ("pack reloaded ...") written as a '#' comment line in order with the rows.
  /// Not for the control path's every tick: it allocates.
  void note(const std::string& text);
  /// Drains, flushes, fsyncs and closes; idempotent. Returns the number of records dropped.
  std::size_t close();

 private:
  void run();
  void drain();

  std::string path_, e3_path_;
  std::FILE* file_{nullptr};
  std::FILE* e3_file_{nullptr};
  std::vector<ArmLogRecord> ring_;
  std::atomic<std::size_t> head_{0}, tail_{0};  ///< written by producer / consumer
  std::atomic<std::size_t> dropped_{0};
  std::atomic<bool> stop_{false};
  std::string line_buf_;
  long last_e3_ms_{-1};
  std::thread thread_;
  struct Notes;
  std::unique_ptr<Notes> notes_;
};

}  // namespace axo::arm
