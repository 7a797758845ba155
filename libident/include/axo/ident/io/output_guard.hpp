// What a tool writes, checked before any work: an output is never one of the inputs.
//
// Every output path (a pack, a checkpoint, a report's files, a series, a log) is checked when the
// command starts, before anything is read at length or computed: it is refused when it is empty,
// names an existing folder, lies in a folder where no file can be created, or is one of the
// command's inputs. "One of the inputs" is decided by the file itself (device and inode, through
// symbolic links), not by how the path is spelt: `w4/../w4/session.json` and a link to it are the
// manifest too. A refusal names the option, the path and the input it would have replaced, and
// nothing is written.
#pragma once

#include <string>
#include <vector>

namespace axo::ident {

/// One output a command will write: the option that names it ("--out") and its path.
struct OutputPath {
  std::string option;
  std::string path;
};

/// Throws InputError (naming the option and the path) when any output is empty, an existing
/// folder, in a folder that cannot be written, or the same file as one of `inputs` (inputs that
/// do not exist are ignored: the readers report them). Outputs are also checked against each
/// other: two outputs naming one file are refused.
void check_outputs(const std::vector<OutputPath>& outputs, const std::vector<std::string>& inputs);

/// The same for an output folder (axo-validate --out, axo-arm --log): the folder may exist; it
/// must not be a file, and none of `files` (the names the tool writes in it) may be an input.
/// The folder is not created here.
void check_output_folder(const std::string& option, const std::string& folder,
                         const std::vector<std::string>& files,
                         const std::vector<std::string>& inputs);

/// True when `path` is a file this tool wrote as a calibration checkpoint (it begins with the
/// format marker {"format":"axo-calibration-checkpoint"): what --restart may remove. Any other
/// file, a missing one or a folder gives false.
bool is_calibration_checkpoint(const std::string& path);

}  // namespace axo::ident
