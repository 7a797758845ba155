// Writing output files so that a crash never leaves half a file: the content goes to a temporary
// file in the same folder, is flushed to disk, and is renamed over the target in one step.
#pragma once

#include <string>

namespace axo::ident {

/// Writes `content` to `path` atomically; throws std::runtime_error naming the path on failure.
/// `mode`: the file's permission bits (0600 for a secret key).
void write_file_atomically(const std::string& path, const std::string& content,
                           unsigned mode = 0644);

/// Throws std::runtime_error unless a file can be created in `folder` (checked before long work).
void check_folder_writable(const std::string& folder);

/// Creates `folder` (and its parents) if needed and checks that files can be written in it;
/// throws std::runtime_error naming the folder and the reason in words ("permission denied").
void prepare_output_folder(const std::string& folder);

}  // namespace axo::ident
