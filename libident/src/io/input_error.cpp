#include "axo/ident/io/input_error.hpp"

namespace axo::ident {

namespace {
std::string format(const std::string& file, long line, const std::string& problem) {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + problem;
  return file + ": " + problem;
}
}  // namespace

InputError::InputError(std::string file, long line, std::string problem)
    : std::runtime_error(format(file, line, problem)),
      file_(std::move(file)),
      line_(line),
      problem_(std::move(problem)) {}

}  // namespace axo::ident
