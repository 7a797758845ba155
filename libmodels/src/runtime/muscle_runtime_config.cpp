#include "axo/runtime/muscle_runtime_config.hpp"

#include "axo/models/emg_chain.hpp"
#include "axo/models/pack/pack_envelope.hpp"

namespace axo::runtime {

MuscleConfigPtr load_muscle_pack(const nlohmann::json& pack, const std::string& source,
                                 const PackTrust& trust) {
  auto cfg = std::make_shared<MuscleRuntimeConfig>();
  cfg->source = source;
  cfg->checksum = reading_pack(
      source, [&] { return models::read_envelope(pack, models::PackKind::muscle).checksum; });
  check_pack_trust(pack, source, trust);
  reading_pack(source, [&] {
    using models::FieldError;
    const nlohmann::json& p = models::pack_parameters(pack);
    // What only the runtime requires, before the codec's checks of the muscles.
    const std::string mode = models::string_field(p, "emg_mode");
    if (mode != "causal")
      throw FieldError("parameters.emg_mode",
                       "'" + mode + "': the runtime runs only 'causal' calibrations");
    static_cast<models::MuscleSetParameters&>(*cfg) = models::muscle_set_from_json(p);
    if (!(cfg->emg_rate_Hz > 2 * models::kEmgHighPassHz) || cfg->emg_rate_Hz > 1000)
      throw FieldError("parameters.emg_rate_hz",
                       "must lie in (60, 1000] Hz for the 30 Hz high-pass");
    if (cfg->torque_rate_Hz != 100.0)
      throw FieldError("parameters.torque_rate_hz", "the runtime's grid is 100 Hz");
  });
  return cfg;
}

}  // namespace axo::runtime
