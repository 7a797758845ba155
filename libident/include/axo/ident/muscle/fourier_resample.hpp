// The `thesis` EMG mode's resampling (`docs/reference/model.md#emg-to-muscle-activation`):
// scipy.signal.resample for a real signal, reproduced step by step (real DFT, the spectrum cut or
// zero-padded to the new length with scipy's Nyquist split/join, inverse real DFT, scaled by num /
// N). Like scipy it treats the samples as equally spaced, so on the Myo's irregular stream the time
// base drifts: the flaw this mode exists to reproduce. Offline only (the runtime refuses packs
// calibrated this way).
//
// A direct O(N num) transform: the records are a few thousand samples, and no FFT library is
// needed for that (FFTW would be the choice for longer ones).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "axo/models/emg_chain.hpp"

namespace axo::ident {

/// scipy.signal.resample(x, num) for real x.
std::vector<double> fourier_resample(const std::vector<double>& x, std::size_t num);

/// The thesis mode's envelope on a uniform 100 Hz stream: resample the raw stream (N samples at
/// effective rate fs) to num = round(N 100 / fs) samples, sample j at t0 + j N / (fs num), then the
/// EMG chain at 100 Hz. Returns (times, psi).
std::pair<std::vector<double>, std::vector<double>> thesis_mode_envelope(
    const std::vector<double>& time_s, const std::vector<double>& raw, double fs_Hz);

}  // namespace axo::ident
