// The one error every reader throws: which file, which line (or field), and what is wrong.
//
// what() reads "<file>:<line>: <problem>" like a compiler diagnostic, or "<file>: <problem>" when
// the problem concerns the whole file (line 0) or a named JSON field.
#pragma once

#include <stdexcept>
#include <string>

namespace axo::ident {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, long line, std::string problem);

  const std::string& file() const { return file_; }
  /// 1-based line of the problem; 0 when it concerns the whole file.
  long line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  long line_;
  std::string problem_;
};

}  // namespace axo::ident
