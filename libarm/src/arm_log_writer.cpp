#include "axo/arm/arm_log_writer.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "axo/arm/e3_protocol.hpp"

namespace axo::arm {

struct ArmLogWriter::Notes {
  std::mutex mutex;
  // A note is written when the ring has been drained up to the tick count at which it was made.
  std::deque<std::pair<std::size_t, std::string>> pending;
};

namespace {

std::FILE* open_or_throw(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  return f;
}

E3Measurement to_e3(const ArmLogRecord& r) {
  E3Measurement m;
  m.time_ms = static_cast<long>(r.t_s * 1000.0);
  for (int j = 0; j < 2; ++j) {
    const ArmLogJoint& s = r.joint[j];
    E3JointState& o = m.joint[j];
    o.id = j;
    o.theta_ref_rad = s.theta_ref_rad;
    o.dtheta_ref_rad_s = s.dtheta_ref_rad_s;
    o.integral_error_rad_s = s.integral_error_rad_s;
    o.theta_rad = s.theta_rad;
    o.dtheta_rad_s = s.dtheta_rad_s;
    o.current_A = s.current_cmd_A;
    o.pwm = s.pwm;
    o.dir = s.dir;
  }
  return m;
}

}  // namespace

ArmLogWriter::ArmLogWriter(const std::string& dir, bool e3, std::size_t capacity)
    : ring_(capacity + 1), notes_(std::make_unique<Notes>()) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the log folder: " + ec.message());
  path_ = (std::filesystem::path(dir) / "arm.log").string();
  file_ = open_or_throw(path_);
  if (e3) {
    e3_path_ = (std::filesystem::path(dir) / "arm.e3.log").string();
    e3_file_ = open_or_throw(e3_path_);
  }
  const std::string header = arm_log_header();
  std::fwrite(header.data(), 1, header.size(), file_);
  line_buf_.reserve(1 << 16);
  thread_ = std::thread([this] { run(); });
}

ArmLogWriter::~ArmLogWriter() { close(); }

void ArmLogWriter::push(const ArmLogRecord& r) noexcept {
  const std::size_t h = head_.load(std::memory_order_relaxed);
  const std::size_t next = (h + 1) % ring_.size();
  if (next == tail_.load(std::memory_order_acquire)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  ring_[h] = r;
  head_.store(next, std::memory_order_release);
}

void ArmLogWriter::note(const std::string& text) {
  std::lock_guard<std::mutex> lock(notes_->mutex);
  notes_->pending.emplace_back(head_.load(std::memory_order_acquire), text);
}

void ArmLogWriter::drain() {
  if (!file_) return;
  const std::size_t h = head_.load(std::memory_order_acquire);
  std::size_t t = tail_.load(std::memory_order_relaxed);
  std::string e3_buf;
  auto flush_notes_up_to = [&](std::size_t pos) {
    std::lock_guard<std::mutex> lock(notes_->mutex);
    while (!notes_->pending.empty() && notes_->pending.front().first == pos) {
      // Appended piece by piece into the reserved buffer: no temporary string, so a drain that
      // comes late (a starved writer thread) allocates nothing either.
      line_buf_.append("# ");
      line_buf_.append(notes_->pending.front().second);
      line_buf_.push_back('\n');
      notes_->pending.pop_front();
    }
  };
  flush_notes_up_to(t);
  while (t != h) {
    append_arm_log_row(ring_[t], line_buf_);
    if (e3_file_) {
      // The thesis's rows carry whole milliseconds: a row in the same millisecond as the previous
      // one (the stop row, written right after the last tick) is left out of that file.
      const E3Measurement m = to_e3(ring_[t]);
      if (m.time_ms > last_e3_ms_) {
        e3_buf += encode_e3_row(m) + "\n";
        last_e3_ms_ = m.time_ms;
      }
    }
    t = (t + 1) % ring_.size();
    tail_.store(t, std::memory_order_release);
    flush_notes_up_to(t);
    if (line_buf_.size() > (1 << 15)) {
      std::fwrite(line_buf_.data(), 1, line_buf_.size(), file_);
      line_buf_.clear();
    }
  }
  if (!line_buf_.empty()) std::fwrite(line_buf_.data(), 1, line_buf_.size(), file_);
  line_buf_.clear();
  if (e3_file_ && !e3_buf.empty()) std::fwrite(e3_buf.data(), 1, e3_buf.size(), e3_file_);
  std::fflush(file_);
  if (e3_file_) std::fflush(e3_file_);
}

void ArmLogWriter::run() {
  while (!stop_.load(std::memory_order_acquire)) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::size_t ArmLogWriter::close() {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  if (file_) {
    drain();
    {
      std::lock_guard<std::mutex> lock(notes_->mutex);
      for (auto& n : notes_->pending) {
        const std::string l = "# " + n.second + "\n";
        std::fwrite(l.data(), 1, l.size(), file_);
      }
      notes_->pending.clear();
    }
    std::fflush(file_);
    ::fsync(::fileno(file_));
    std::fclose(file_);
    file_ = nullptr;
  }
  if (e3_file_) {
    std::fflush(e3_file_);
    ::fsync(::fileno(e3_file_));
    std::fclose(e3_file_);
    e3_file_ = nullptr;
  }
  return dropped_.load();
}

}  // namespace axo::arm
