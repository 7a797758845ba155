// The ESCON logger board link (`docs/reference/formats.md#the-escon-logger-board-link`): the lab's
// microcontroller board wired to both ESCON drivers, spoken over a serial line.
//
//   computer -> board   "$<dir1><pwm1><dir2><pwm2>"   exactly 8 digits after '$', nothing else
//   board -> computer   every 10 ms, per channel: "$\r\n" then ",<ch>,<time
//   ms>,<angle>,<vel>,<cur>\r\n"
//                       (10-bit ADC counts; both blocks of one sample carry the same time)
//
// This header is the protocol alone, both directions (the runtime encodes commands and decodes
// measurements; the simulated board does the reverse), with no I/O: the serial port and the
// control loop live beside it (serial_port.hpp, escon_link.hpp). The ADC conversions are the ones
// the lab's logs were written with, so a link measurement and a motor log agree in SI units.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace axo::arm {

/// One channel's block: the board's clock and three 10-bit ADC counts.
struct EsconChannelCounts {
  int channel{};  ///< 1 (inputs A0-A2) or 2 (A3-A5)
  long time_ms{};
  int angle{}, velocity{}, current{};
};

/// Both channels of one sample (index 0 = channel 1, 1 = channel 2).
struct EsconSample {
  long time_ms{};
  std::array<EsconChannelCounts, 2> channel{};
};

/// One command: direction digit and 8-bit PWM per channel (index 0 = channel 1).
struct EsconCommand {
  std::array<int, 2> dir{};
  std::array<int, 2> pwm{};
  bool operator==(const EsconCommand&) const = default;
};

inline constexpr int kEsconAdcMax = 1023;
inline constexpr int kEsconPwmZeroBand = 25;  ///< PWM below this commands zero current
inline constexpr int kEsconPwmTop = 230;      ///< top of the driver's 10-90 % set-value band
inline constexpr std::size_t kEsconCommandLength = 9;  ///< '$' and 8 digits

// ADC counts to the units of `docs/reference/formats.md#motor-logs`.
inline constexpr double escon_angle_deg(int k) { return 204.0 - 0.296 * k; }
inline constexpr double escon_velocity_rad_s(int k) { return (k - 511.5) * 0.6141814; }
inline constexpr double escon_current_A(int k) { return (k - 512) * 0.005865; }
/// The inverses, rounded to the nearest count and clipped to 0..1023 (the simulated board).
int escon_angle_counts(double angle_deg);
int escon_velocity_counts(double velocity_rad_s);
int escon_current_counts(double current_A);

/// "$10460025". Throws std::invalid_argument for a direction other than 0/1 or PWM outside 0-255.
std::string encode_escon_command(const EsconCommand& c);
/// Parses exactly "$" + 8 digits; nullopt for anything else (the board ignores it).
std::optional<EsconCommand> decode_escon_command(std::string_view text);

/// "$\r\n,<ch>,<time>,<a>,<v>,<c>\r\n" for one channel.
std::string encode_escon_block(const EsconChannelCounts& c);

/// Assembles measurement blocks from the byte stream, line by line. Lenient about line ends (CR LF
/// or LF) and blanks, strict about content: a line that is neither "$" nor a well-formed block,
/// counts outside 0..1023, a channel other than 1/2, a block without its "$", or a sample whose two
/// channels disagree on the time is an error, reported with the line number. Allocates only while
/// a line grows past its reserve (never for well-formed input after the first line).
class EsconStreamParser {
 public:
  struct Event {
    enum class Kind { none, sample, error } kind{Kind::none};
    EsconSample sample{};
    std::string error;  ///< "line 12: ..." for errors
  };

  EsconStreamParser();
  /// Feeds one byte; returns a sample when one completes, an error when a line is malformed.
  Event feed(char byte);
  long line() const noexcept { return line_; }

 private:
  Event finish_line();
  std::string buf_;
  long line_{0};
  bool expecting_block_{false};
  std::optional<EsconChannelCounts> pending_;
};

}  // namespace axo::arm
