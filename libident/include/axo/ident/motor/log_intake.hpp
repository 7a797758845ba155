// What a motor fit takes in: the log arguments as the user gave them (files, windows and
// folders) turned into the logs to read, and the logs that could not be used, with why.
//
// A folder stands for the lab's own naming (docs/reference/formats.md#motor-logs): for a joint
// fit, every `motor1_*.log` in it (the tested channel of a bench test; the `motor2_*` channel is
// unconnected there and the joint fit does not read the `input_*` logs); for the arm refit, every
// pair `motor2_X.log:motor1_X.log` of which both files exist (in the two-joint logs motor2 is the
// shoulder). Folders are read in name order, so a run is the same wherever it starts.
//
// A log that cannot be used (unreadable, unconnected, too short, too little excitation, nothing
// left after the screening) is skipped, never aborting the others: it becomes a SkippedLog, and
// the fit prints one table of them at its end and records them in the pack. Only when no fit log
// is left does the fit stop, with the table.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/motor/log_screening.hpp"

namespace axo::ident {

/// Joint-fit log arguments with each folder replaced by its `motor1_*.log` files. Throws
/// InputError naming a folder that holds none, or a folder given a window ("FOLDER@START:END").
std::vector<std::string> joint_log_arguments(const std::vector<std::string>& args);

/// Arm-refit pair arguments with each folder replaced by its `motor2_X.log:motor1_X.log` pairs.
/// Throws InputError naming a folder that holds no such pair.
std::vector<std::string> arm_pair_arguments(const std::vector<std::string>& args);

/// A log left out of a fit.
struct SkippedLog {
  std::string log;                    ///< the argument as given (a pair for the arm)
  std::string role;                   ///< "fit" or "validation"
  std::optional<double> usable_s;     ///< after the screening; unset when it was not screened
  std::vector<std::string> findings;  ///< the screening's kinds of finding, once each
  std::string why;                    ///< the problem, as the error said it
  std::string file;                   ///< the file the error names, and its line (0: none)
  long line{0};
};

/// A log that the screening left nothing usable in: an InputError that carries the screening,
/// so that its skip can say how much was usable and what was found.
class UnusableLog : public InputError {
 public:
  UnusableLog(const std::string& file, const std::string& problem, LogScreening screening);
  const LogScreening& screening() const { return screening_; }

 private:
  LogScreening screening_;
};

/// The skip of `argument` for the error that refused it.
SkippedLog skipped_log(const std::string& argument, const char* role, const InputError& error);

/// One table of skipped logs (log, usable seconds, findings, why skipped), as printed; empty
/// when nothing was skipped.
std::string skipped_table(const std::vector<SkippedLog>& skipped);

/// As recorded in packs (`skipped_logs`).
nlohmann::json to_json(const std::vector<SkippedLog>& skipped);

}  // namespace axo::ident
