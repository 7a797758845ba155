// The ESCON logger board link (`docs/reference/formats.md#the-escon-logger-board-link`): the lab's
// microcontroller board wired to both ESCON drivers (per channel an enable, a direction and a PWM
// pin out; angle, velocity and current in on 10-bit ADC inputs), spoken over a serial line.
//
//   computer -> board   "$<on1><dir1><pwm1><on2><dir2><pwm2>"   '$' and exactly 10 digits
//                       (the firmware the lab ran for the thesis's logs, late 2016 on; the earlier
//                       firmware took "$<dir1><pwm1><dir2><pwm2>", 8 digits, no enable fields)
//   board -> computer   per channel "$\r\n" then ",<ch>,<time ms>,<angle>,<vel>,<cur>\r\n"
//                       (10-bit ADC counts; both blocks of one sample carry the same time)
//
// The late-2016 firmware answers, it does not stream: after a reset (opening its port resets an
// Arduino-class board) it boots, prints one text line "Scheduler running", and sends no
// measurement until the first command arrives; from then on one sample per command it reads. It
// checks nothing: each field goes through C's atoi (parse_command_as_firmware below reads a
// command the way it does).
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

/// The board's firmware generation (configs/arm-link.json "firmware").
enum class EsconFirmware {
  /// "$" + 10 digits with the enable fields, 115200 baud, one sample per command: the firmware of
  /// the thesis's logs, and the default.
  late_2016,
  /// "$" + 8 digits, no enable fields (a disabled channel is sent as PWM 0), 9600 baud.
  early_2016,
};

const char* to_string(EsconFirmware f);
/// "late-2016" or "early-2016"; nullopt for anything else.
std::optional<EsconFirmware> parse_escon_firmware(std::string_view name);
/// The baud rate each generation runs at: 115200 (late 2016), 9600 (early 2016).
int escon_default_baud(EsconFirmware f);
/// '$' and the digits: 11 (late 2016) or 9 (early 2016).
std::size_t escon_command_length(EsconFirmware f);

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

/// One command: enable digit (0 = driver disabled), direction digit and 8-bit PWM per channel
/// (index 0 = channel 1).
struct EsconCommand {
  std::array<int, 2> on{};
  std::array<int, 2> dir{};
  std::array<int, 2> pwm{};
  bool operator==(const EsconCommand&) const = default;
};

inline constexpr int kEsconAdcMax = 1023;
inline constexpr int kEsconPwmZeroBand = 25;  ///< PWM below this commands zero current
inline constexpr int kEsconPwmTop = 230;      ///< top of the driver's 10-90 % set-value band
inline constexpr std::string_view kEsconBootBanner = "Scheduler running";

// ADC counts to the units of `docs/reference/formats.md#motor-logs`.
inline constexpr double escon_angle_deg(int k) { return 204.0 - 0.296 * k; }
inline constexpr double escon_velocity_rad_s(int k) { return (k - 511.5) * 0.6141814; }
inline constexpr double escon_current_A(int k) { return (k - 512) * 0.005865; }
/// The inverses, rounded to the nearest count and clipped to 0..1023 (the simulated board).
int escon_angle_counts(double angle_deg);
int escon_velocity_counts(double velocity_rad_s);
int escon_current_counts(double current_A);

/// The disabling command: both drivers off (on 0), direction 0, PWM 0.
inline constexpr EsconCommand kEsconDisable{};

/// "$1104601025" (late 2016) or "$10460025" (early 2016; a channel with on = 0 is written as
/// PWM 000, since that firmware has no enable field). Throws std::invalid_argument for an on or
/// direction digit other than 0/1 or a PWM outside 0-255.
std::string encode_escon_command(const EsconCommand& c, EsconFirmware f = EsconFirmware::late_2016);
/// Parses exactly "$" and the generation's digits, each field within its range (on, dir 0/1,
/// PWM 0-255); nullopt for anything else. An early-2016 command reads as enabled on both channels.
std::optional<EsconCommand> decode_escon_command(std::string_view text,
                                                 EsconFirmware f = EsconFirmware::late_2016);

/// What the firmware makes of the characters after a '$' (10 for late 2016, 8 for early 2016,
/// which has no enable field and reads as enabled), whatever they are: each
/// field through C's atoi (leading blanks, a sign, digits up to the first other character; 0 when
/// there are none), then as the pins take it: an enable or direction pin is high for any non-zero
/// value (digitalWrite), and the PWM is Arduino's analogWrite of the value (0 stays off, 255 is
/// fully on, anything else keeps its low 8 bits). Fewer characters read as if padded with NULs.
EsconCommand parse_command_as_firmware(std::string_view digits,
                                       EsconFirmware f = EsconFirmware::late_2016);

/// "$\r\n,<ch>,<time>,<a>,<v>,<c>\r\n" for one channel.
std::string encode_escon_block(const EsconChannelCounts& c);

/// Assembles measurement blocks from the byte stream, line by line. Lenient about line ends (CR LF
/// or LF) and blanks, strict about content once the board measures: a line that is neither "$"
/// nor a well-formed block, counts outside 0..1023, a channel other than 1/2, a block without its
/// "$", or a sample whose two channels disagree on the time is an error, reported with the line
/// number. Before the first complete sample, a line that is not part of a block (the boot banner,
/// a bootloader's noise) is handed back as text and skipped, not taken for a fault. Allocates only
/// while a line grows past its reserve (never for well-formed input after the first line).
class EsconStreamParser {
 public:
  struct Event {
    enum class Kind { none, sample, error, text } kind{Kind::none};
    EsconSample sample{};
    std::string error;  ///< "line 12: ..." for errors; the skipped line (printable) for text
  };

  EsconStreamParser();
  /// Feeds one byte; returns a sample when one completes, an error when a line is malformed, the
  /// line when text before the first sample is skipped.
  Event feed(char byte);
  long line() const noexcept { return line_; }
  /// True once a complete sample has been read (from then on every line must be protocol).
  bool synchronised() const noexcept { return synchronised_; }

 private:
  Event finish_line();
  Event skip_or_fail(const std::string& why);
  std::string buf_;
  long line_{0};
  bool expecting_block_{false};
  bool synchronised_{false};
  std::optional<EsconChannelCounts> pending_;
};

}  // namespace axo::arm
