// The one error of the pack layer: a pack (or a part of one) that is not what its format says,
// naming the field by its path ("parameters.joints.elbow.k_t", "checksum") and the problem.
// Each side that reads packs turns it into its own error once: the runtime into PackError
// (runtime/pack_error.hpp), the offline tools into InputError (libident io/pack_file.hpp).
#pragma once

#include <stdexcept>
#include <string>

namespace axo::models {

class FieldError : public std::invalid_argument {
 public:
  /// An empty `field` means the document as a whole ("not a JSON object").
  FieldError(std::string field, std::string problem)
      : std::invalid_argument(field.empty() ? problem : field + ": " + problem),
        field_(std::move(field)),
        problem_(std::move(problem)) {}
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }
  /// "field 'F': PROBLEM", or PROBLEM for the document as a whole: what the loaders print after
  /// the file's name.
  std::string message() const {
    return field_.empty() ? problem_ : "field '" + field_ + "': " + problem_;
  }

 private:
  std::string field_, problem_;
};

}  // namespace axo::models
