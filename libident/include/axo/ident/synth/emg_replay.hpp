// A recorded session's EMG streamed as a Myo bridge would (axo-simulate emg-replay, for axo-arm
// --emg -): the logs' rows merged in time order, band-prefixed (arm/emg_source.hpp's rows), each
// written at the pace of its timestamp.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace axo::ident {

/// Streams the Myo EMG logs `files` (the first is band 0, the second band 1) to `out` at `speed`
/// times real time, skipping the first `skip_s` seconds; ends quietly when the reader goes away.
/// Throws InputError for a log its reader refuses.
void replay_emg(const std::vector<std::string>& files, double speed, double skip_s, FILE* out);

}  // namespace axo::ident
