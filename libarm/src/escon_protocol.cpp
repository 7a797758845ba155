#include "axo/arm/escon_protocol.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

const char* to_string(EsconFirmware f) {
  return f == EsconFirmware::late_2016 ? "late-2016" : "early-2016";
}

std::optional<EsconFirmware> parse_escon_firmware(std::string_view name) {
  if (name == "late-2016") return EsconFirmware::late_2016;
  if (name == "early-2016") return EsconFirmware::early_2016;
  return std::nullopt;
}

int escon_default_baud(EsconFirmware f) { return f == EsconFirmware::late_2016 ? 115200 : 9600; }

std::size_t escon_command_length(EsconFirmware f) { return f == EsconFirmware::late_2016 ? 11 : 9; }

std::string encode_escon_command(const EsconCommand& c, EsconFirmware f) {
  for (int k = 0; k < 2; ++k) {
    const std::string ch = std::to_string(k + 1);
    if (c.on[k] != 0 && c.on[k] != 1)
      throw std::invalid_argument("escon command: on" + ch + " must be 0 or 1");
    if (c.dir[k] != 0 && c.dir[k] != 1)
      throw std::invalid_argument("escon command: dir" + ch + " must be 0 or 1");
    if (c.pwm[k] < 0 || c.pwm[k] > 255)
      throw std::invalid_argument("escon command: pwm" + ch + " must be within 0-255");
  }
  char out[16];
  if (f == EsconFirmware::late_2016)
    std::snprintf(out, sizeof out, "$%d%d%03d%d%d%03d", c.on[0], c.dir[0], c.pwm[0], c.on[1],
                  c.dir[1], c.pwm[1]);
  else  // no enable field: a disabled channel is PWM 0, zero current
    std::snprintf(out, sizeof out, "$%d%03d%d%03d", c.dir[0], c.on[0] ? c.pwm[0] : 0, c.dir[1],
                  c.on[1] ? c.pwm[1] : 0);
  return out;
}

std::optional<EsconCommand> decode_escon_command(std::string_view t, EsconFirmware f) {
  if (t.size() != escon_command_length(f) || t[0] != '$') return std::nullopt;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] < '0' || t[i] > '9') return std::nullopt;
  const bool late = f == EsconFirmware::late_2016;
  const std::size_t width = late ? 5 : 4;
  EsconCommand c;
  for (int k = 0; k < 2; ++k) {
    std::size_t b = 1 + width * static_cast<std::size_t>(k);
    c.on[k] = late ? t[b++] - '0' : 1;
    c.dir[k] = t[b] - '0';
    c.pwm[k] = (t[b + 1] - '0') * 100 + (t[b + 2] - '0') * 10 + (t[b + 3] - '0');
    if (c.on[k] > 1 || c.dir[k] > 1 || c.pwm[k] > 255) return std::nullopt;
  }
  return c;
}

EsconCommand parse_command_as_firmware(std::string_view digits, EsconFirmware f) {
  char field[4];
  auto atoi_of = [&](std::size_t at, std::size_t width) {
    std::size_t n = 0;
    for (; n < width && at + n < digits.size(); ++n) field[n] = digits[at + n];
    field[n] = '\0';
    return std::atoi(field);
  };
  // analogWrite on a timer pin: 0 is off, 255 fully on, anything else its low 8 bits.
  auto analog_write = [](int v) {
    return v == 0 || v == 255 ? v : static_cast<int>(static_cast<unsigned>(v) & 0xFFu);
  };
  const bool late = f == EsconFirmware::late_2016;
  const std::size_t width = late ? 5 : 4;
  EsconCommand c;
  for (int k = 0; k < 2; ++k) {
    std::size_t b = width * static_cast<std::size_t>(k);
    c.on[k] = late ? (atoi_of(b++, 1) != 0 ? 1 : 0) : 1;
    c.dir[k] = atoi_of(b, 1) != 0 ? 1 : 0;
    c.pwm[k] = analog_write(atoi_of(b + 1, 3));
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
    ++line_;
    return skip_or_fail("longer than any measurement line");
  }
  return {};
}

EsconStreamParser::Event EsconStreamParser::skip_or_fail(const std::string& why) {
  Event e;
  expecting_block_ = false;
  pending_.reset();
  if (synchronised_) {
    e.kind = Event::Kind::error;
    e.error = "line " + std::to_string(line_) + ": " + why;
  } else {
    // Before the board measures: its boot banner or a bootloader's noise. Handed back printable.
    e.kind = Event::Kind::text;
    e.error = "line " + std::to_string(line_) + ": '";
    for (const char ch : buf_) {
      const auto u = static_cast<unsigned char>(ch);
      if (u >= 0x20 && u < 0x7f) {
        e.error += ch;
      } else {
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\x%02x", u);
        e.error += hex;
      }
    }
    e.error += "'";
  }
  buf_.clear();
  return e;
}

EsconStreamParser::Event EsconStreamParser::finish_line() {
  ++line_;
  std::string_view s(buf_);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  Event e;
  if (s.empty()) {  // blank line: tolerated
    buf_.clear();
    return e;
  }
  if (s == "$") {
    if (expecting_block_) return skip_or_fail("'$' twice without a measurement block");
    expecting_block_ = true;
    buf_.clear();
    return e;
  }
  if (s.front() != ',')
    return skip_or_fail("expected '$' or ',<channel>,<time>,<angle>,<velocity>,<current>'");
  if (!expecting_block_) return skip_or_fail("measurement block without its '$' line");
  long f[5];
  std::size_t n = 0, start = 1;
  for (;;) {
    const std::size_t comma = s.find(',', start);
    const std::string_view field =
        s.substr(start, comma == std::string_view::npos ? s.npos : comma - start);
    if (n == 5 || !parse_long(field, f[n]))
      return skip_or_fail("expected 5 integer fields after ','");
    ++n;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (n != 5) return skip_or_fail("expected 5 integer fields after ','");
  if (f[0] != 1 && f[0] != 2)
    return skip_or_fail("channel " + std::to_string(f[0]) + " (expected 1 or 2)");
  for (int k = 2; k < 5; ++k)
    if (f[k] < 0 || f[k] > kEsconAdcMax)
      return skip_or_fail("ADC count " + std::to_string(f[k]) + " outside 0..1023");
  expecting_block_ = false;
  EsconChannelCounts c{static_cast<int>(f[0]), f[1], static_cast<int>(f[2]), static_cast<int>(f[3]),
                       static_cast<int>(f[4])};
  if (c.channel == 1) {
    if (pending_)
      return skip_or_fail("sample at " + std::to_string(pending_->time_ms) +
                          " ms has no channel 2 block");
    pending_ = c;
    buf_.clear();
    return e;
  }
  if (!pending_)
    return skip_or_fail("channel 2 block at " + std::to_string(c.time_ms) +
                        " ms without channel 1");
  if (pending_->time_ms != c.time_ms)
    return skip_or_fail("channel 2 time " + std::to_string(c.time_ms) +
                        " ms differs from channel 1's " + std::to_string(pending_->time_ms) +
                        " ms");
  buf_.clear();
  e.kind = Event::Kind::sample;
  e.sample.time_ms = c.time_ms;
  e.sample.channel = {*pending_, c};
  pending_.reset();
  synchronised_ = true;
  return e;
}

}  // namespace axo::arm
