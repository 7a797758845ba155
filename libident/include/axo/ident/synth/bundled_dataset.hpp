// The bundled synthetic dataset (datasets/synthetic/): the identification experiments of thesis
// Tables 6.1 and 7.1 run on a model with known parameters through the simulated lab. The same seed
// gives the same files, byte for byte, on every run; a test regenerates them and compares.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "axo/ident/sim/measurement_model.hpp"
#include "axo/ident/synth/synthetic_lab.hpp"
#include "axo/models/pack/motor_parameters.hpp"

namespace axo::ident {

inline constexpr std::uint64_t kBundledDatasetSeed =
    20170214;  ///< the date of the authors' test plan

/// Where the bundled dataset's truth comes from when no pack is given (its README and its
/// truth pack say so): the model reference's values.
inline constexpr const char* kReferenceValuesSource =
    "reference values (docs/reference/model.md#reference-values)";

/// Role of a test in the fits that use the dataset.
struct DatasetEntry {
  std::string folder;   ///< "elbow", "shoulder" or "both"
  std::string role;     ///< "fit" or "validate"
  BenchTestSpec bench;  ///< used when folder != "both"
  ArmTestSpec arm;      ///< used when folder == "both"
};

/// The experiments of the bundled dataset (thesis Table 6.1 amplitudes and Table 7.1 shapes).
std::vector<DatasetEntry> bundled_dataset_plan(const models::ArmParameters& truth,
                                               std::uint64_t seed);

/// The ground truth: `docs/reference/model.md#reference-values` values, k_f = tau_c / gamma (as the
/// golden vectors).
models::ArmParameters reference_truth();

/// What a simulation runs on and where it came from (the pack's path and SHA-256, or the
/// reference values).
struct SimulationTruth {
  models::ArmParameters params;
  std::string source;
  std::string sha256;
};

/// The reference values (an empty path), an arm pack's parameters, or a joint-motor pack's joint
/// over the reference values of the other; a muscle pack is refused, naming its kind.
SimulationTruth simulation_truth(const std::string& pack_path);

struct DatasetWriteOptions {
  std::uint64_t seed{kBundledDatasetSeed};
  MeasurementModel measurement{};
  std::string created;       ///< ISO time for the truth pack
  std::string command;       ///< the command line, for the pack's provenance
  std::string truth_source;  ///< "reference values (`docs/reference/model.md#reference-values`)" or
                             ///< a pack path
  std::string truth_sha256;  ///< of the source pack when one was given
  std::function<void(const std::string&)> progress;  ///< one line per file written
};

/// Simulates every experiment and writes the logs, `truth.pack.json` and `README.md` into folder.
/// Returns the relative paths written.
std::vector<std::string> write_bundled_dataset(const std::string& folder,
                                               const models::ArmParameters& truth,
                                               const DatasetWriteOptions& options);

}  // namespace axo::ident
