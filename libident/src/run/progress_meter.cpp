#include "axo/ident/run/progress_meter.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace axo::ident {

namespace {
std::mutex& sink_mutex() {
  static std::mutex m;
  return m;
}
ProgressSink& sink() {
  static ProgressSink s;
  return s;
}
}  // namespace

ProgressSink set_progress_sink(ProgressSink s) {
  std::lock_guard<std::mutex> lock(sink_mutex());
  std::swap(sink(), s);
  return s;
}

ProgressMode progress_mode_for(int fd, bool quiet) {
  if (quiet) return ProgressMode::quiet;
  return ::isatty(fd) ? ProgressMode::terminal : ProgressMode::plain;
}

ProgressMeter::ProgressMeter(std::string task, double budget, std::string units, ProgressMode mode,
                             std::FILE* out)
    : task_(std::move(task)),
      units_(std::move(units)),
      budget_(budget),
      mode_(mode),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  if (!(budget > 0)) throw std::invalid_argument("ProgressMeter: budget must be positive");
  // The sink learns of the phase when it begins, not at its first update.
  bool any = false;
  {
    std::lock_guard<std::mutex> lock(sink_mutex());
    any = static_cast<bool>(sink());
  }
  if (any) {
    const ProgressMode mode = mode_;
    mode_ = ProgressMode::quiet;  // the event only: a terminal line waits for real progress
    update(0.0, "");
    mode_ = mode;
  }
}

ProgressMeter::~ProgressMeter() { finish(); }

void ProgressMeter::set_budget(double budget) {
  if (!(budget > 0)) throw std::invalid_argument("ProgressMeter: budget must be positive");
  budget_ = budget;
}

namespace {
std::string seconds_text(double s) {
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.1f s", s);
  else
    std::snprintf(b, sizeof b, "%d min %02d s", static_cast<int>(s / 60),
                  static_cast<int>(std::fmod(s, 60)));
  return b;
}
}  // namespace

std::string ProgressMeter::line(double done, const std::string& status) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = std::clamp(done / budget_, 0.0, 1.0);
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  char b[160];
  std::snprintf(b, sizeof b, "%s: %.0f/%.0f %s (%3.0f%%)", task_.c_str(), done, budget_,
                units_.c_str(), 100 * frac);
  std::string s = b;
  if (!status.empty()) s += ", " + status;
  std::snprintf(b, sizeof b, ", %.0f %s/s", rate, units_.c_str());
  s += b;
  s += ", " + seconds_text(elapsed) + " elapsed";
  if (rate > 0 && frac < 1) s += ", ~" + seconds_text((budget_ - done) / rate) + " left";
  return s;
}

void ProgressMeter::update(double done, const std::string& status,
                           std::optional<double> best_objective) {
  const auto now = std::chrono::steady_clock::now();
  if (!evented_ || now - last_event_ >= std::chrono::milliseconds(500)) {
    std::lock_guard<std::mutex> lock(sink_mutex());
    if (sink()) {
      evented_ = true;
      last_event_ = now;
      const double elapsed = std::chrono::duration<double>(now - start_).count();
      const double rate = elapsed > 0 ? done / elapsed : 0.0;
      ProgressEvent e{task_,          done, budget_, units_,       status,
                      best_objective, rate, elapsed, std::nullopt, line(done, status)};
      if (rate > 0 && done < budget_) e.remaining_s = (budget_ - done) / rate;
      sink()(e);
    }
  }
  if (mode_ == ProgressMode::quiet) return;
  if (mode_ == ProgressMode::terminal) {
    if (drawn_ && now - last_ < std::chrono::milliseconds(500)) return;
    std::fprintf(out_, "\r\033[K%s", line(done, status).c_str());
    std::fflush(out_);
    drawn_ = true;
    last_ = now;
    return;
  }
  const int tenths = static_cast<int>(std::floor(10 * std::clamp(done / budget_, 0.0, 1.0)));
  if (tenths <= tenths_shown_) return;
  tenths_shown_ = tenths;
  if (now - last_ < std::chrono::seconds(1)) return;  // short work: the caller's summary suffices
  last_ = now;
  std::fprintf(out_, "%s\n", line(done, status).c_str());
  std::fflush(out_);
}

void ProgressMeter::finish() {
  if (mode_ == ProgressMode::terminal && drawn_) {
    std::fprintf(out_, "\n");
    std::fflush(out_);
  }
  drawn_ = false;
}

}  // namespace axo::ident
