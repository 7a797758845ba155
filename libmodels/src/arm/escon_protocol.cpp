#include "axo/arm/escon_protocol.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace axo::arm {

namespace {

int clip_counts(double k) {
  return static_cast<int>(std::clamp(std::round(k), 0.0, static_cast<double>(kEsconAdcMax)));
}

bool parse_long(std::string_view s, long& out) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

int escon_angle_counts(double angle_deg) { return clip_counts((204.0 - angle_deg) / 0.296); }
int escon_velocity_counts(double v) { return clip_counts(v / 0.6141814 + 511.5); }
int escon_current_counts(double i) { return clip_counts(i / 0.005865 + 512.0); }

std::string encode_escon_command(const EsconCommand& c) {
  for (int k = 0; k < 2; ++k) {
    if (c.dir[k] != 0 && c.dir[k] != 1)
      throw std::invalid_argument("escon command: dir" + std::to_string(k + 1) + " must be 0 or 1");
    if (c.pwm[k] < 0 || c.pwm[k] > 255)
      throw std::invalid_argument("escon command: pwm" + std::to_string(k + 1) +
                                  " must be within 0-255");
  }
  char out[16];
  std::snprintf(out, sizeof out, "$%d%03d%d%03d", c.dir[0], c.pwm[0], c.dir[1], c.pwm[1]);
  return out;
}

std::optional<EsconCommand> decode_escon_command(std::string_view t) {
  if (t.size() != kEsconCommandLength || t[0] != '$') return std::nullopt;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] < '0' || t[i] > '9') return std::nullopt;
  EsconCommand c;
  for (int k = 0; k < 2; ++k) {
    const std::size_t b = 1 + 4 * static_cast<std::size_t>(k);
    c.dir[k] = t[b] - '0';
    c.pwm[k] = (t[b + 1] - '0') * 100 + (t[b + 2] - '0') * 10 + (t[b + 3] - '0');
    if (c.dir[k] > 1 || c.pwm[k] > 255) return std::nullopt;
  }
  return c;
}

std::string encode_escon_block(const EsconChannelCounts& c) {
  char out[96];
  std::snprintf(out, sizeof out, "$\r\n,%d,%ld,%d,%d,%d\r\n", c.channel, c.time_ms, c.angle,
                c.velocity, c.current);
  return out;
}

EsconStreamParser::EsconStreamParser() { buf_.reserve(128); }

EsconStreamParser::Event EsconStreamParser::feed(char byte) {
  if (byte == '\n') return finish_line();
  if (byte != '\r') buf_.push_back(byte);
  if (buf_.size() > 120) {  // no valid line is this long: garbage without line ends
    buf_.clear();
    ++line_;
    expecting_block_ = false;
    pending_.reset();
    Event e;
    e.kind = Event::Kind::error;
    e.error = "line " + std::to_string(line_) + ": longer than any measurement line";
    return e;
  }
  return {};
}

EsconStreamParser::Event EsconStreamParser::finish_line() {
  ++line_;
  std::string_view s(buf_);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  Event e;
  auto fail = [&](const std::string& why) {
    e.kind = Event::Kind::error;
    e.error = "line " + std::to_string(line_) + ": " + why;
    expecting_block_ = false;
    pending_.reset();
    buf_.clear();
    return e;
  };
  if (s.empty()) {  // blank line: tolerated
    buf_.clear();
    return e;
  }
  if (s == "$") {
    if (expecting_block_) return fail("'$' twice without a measurement block");
    expecting_block_ = true;
    buf_.clear();
    return e;
  }
  if (s.front() != ',')
    return fail("expected '$' or ',<channel>,<time>,<angle>,<velocity>,<current>'");
  if (!expecting_block_) return fail("measurement block without its '$' line");
  expecting_block_ = false;
  long f[5];
  std::size_t n = 0, start = 1;
  for (;;) {
    const std::size_t comma = s.find(',', start);
    const std::string_view field =
        s.substr(start, comma == std::string_view::npos ? s.npos : comma - start);
    if (n == 5 || !parse_long(field, f[n])) return fail("expected 5 integer fields after ','");
    ++n;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (n != 5) return fail("expected 5 integer fields after ','");
  if (f[0] != 1 && f[0] != 2) return fail("channel " + std::to_string(f[0]) + " (expected 1 or 2)");
  for (int k = 2; k < 5; ++k)
    if (f[k] < 0 || f[k] > kEsconAdcMax)
      return fail("ADC count " + std::to_string(f[k]) + " outside 0..1023");
  EsconChannelCounts c{static_cast<int>(f[0]), f[1], static_cast<int>(f[2]), static_cast<int>(f[3]),
                       static_cast<int>(f[4])};
  buf_.clear();
  if (c.channel == 1) {
    if (pending_)
      return fail("sample at " + std::to_string(pending_->time_ms) + " ms has no channel 2 block");
    pending_ = c;
    return e;
  }
  if (!pending_)
    return fail("channel 2 block at " + std::to_string(c.time_ms) + " ms without channel 1");
  if (pending_->time_ms != c.time_ms)
    return fail("channel 2 time " + std::to_string(c.time_ms) + " ms differs from channel 1's " +
                std::to_string(pending_->time_ms) + " ms");
  e.kind = Event::Kind::sample;
  e.sample.time_ms = c.time_ms;
  e.sample.channel = {*pending_, c};
  pending_.reset();
  return e;
}

}  // namespace axo::arm
