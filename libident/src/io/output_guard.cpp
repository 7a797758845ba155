#include "axo/ident/io/output_guard.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/input_error.hpp"

namespace axo::ident {

namespace fs = std::filesystem;

namespace {

/// The file's identity (device, inode), following symbolic links; none when it does not exist.
std::optional<std::pair<dev_t, ino_t>> file_identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return std::pair{st.st_dev, st.st_ino};
}

/// The input `path` is, when it is one (by identity), or "".
std::string same_input(const std::string& path, const std::vector<std::string>& inputs) {
  const auto id = file_identity(path);
  if (!id) return "";
  for (const std::string& in : inputs)
    if (file_identity(in) == id) return in;
  return "";
}

[[noreturn]] void refuse(const std::string& option, const std::string& path,
                         const std::string& why) {
  throw InputError(path.empty() ? "''" : path, 0, option + ": " + why + "; nothing was written");
}

}  // namespace

void check_outputs(const std::vector<OutputPath>& outputs, const std::vector<std::string>& inputs) {
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const OutputPath& o = outputs[k];
    if (o.path.empty()) refuse(o.option, o.path, "an empty path");
    std::error_code ec;
    if (fs::is_directory(o.path, ec))
      refuse(o.option, o.path, "is a folder (give the file to write)");
    if (const std::string in = same_input(o.path, inputs); !in.empty())
      refuse(o.option, o.path,
             in == o.path ? "is one of the inputs (it would be replaced)"
                          : "is the input " + in + " (the same file; it would be replaced)");
    for (std::size_t j = 0; j < k; ++j)
      if (outputs[j].path == o.path ||
          (file_identity(o.path) && file_identity(o.path) == file_identity(outputs[j].path)))
        refuse(o.option, o.path, "is also " + outputs[j].option + " (one file for two outputs)");
    const fs::path parent = fs::path(o.path).parent_path();
    try {
      check_folder_writable(parent.empty() ? "." : parent.string());
    } catch (const std::exception& e) {
      refuse(o.option, o.path, e.what());
    }
  }
}

void check_output_folder(const std::string& option, const std::string& folder,
                         const std::vector<std::string>& files,
                         const std::vector<std::string>& inputs) {
  if (folder.empty()) refuse(option, folder, "an empty path");
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
    refuse(option, folder, "is a file, not a folder");
  if (const std::string in = same_input(folder, inputs); !in.empty())
    refuse(option, folder, "is the input " + in);
  for (const std::string& name : files) {
    const std::string path = (fs::path(folder) / name).string();
    if (const std::string in = same_input(path, inputs); !in.empty())
      refuse(option, folder, "would replace its " + name + ", which is the input " + in);
  }
}

bool is_calibration_checkpoint(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  std::string head(256, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  // The tool writes its checkpoints compact, keys sorted: the format marker comes first.
  return head.rfind("{\"format\":\"axo-calibration-checkpoint\"", 0) == 0;
}

}  // namespace axo::ident
