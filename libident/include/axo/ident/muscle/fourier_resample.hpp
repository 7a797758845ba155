// The `thesis` EMG mode's resampling (`docs/reference/model.md#emg-to-muscle-activation`):
// scipy.signal.resample for a real signal, reproduced step by step (real DFT, the spectrum cut or
// zero-padded to the new length with scipy's Nyquist split/join, inverse real DFT, scaled by num /
// N). Like scipy it treats the samples as equally spaced, so on the Myo's irregular stream the time
// base drifts: the flaw this mode exists to reproduce. Offline only (the runtime refuses packs
// calibrated this way).
//
// The transforms are Eigen's FFT module (unsupported/Eigen/FFT, kissfft inside, MPL-2.0 like the
// rest of Eigen; FFTW is GPL, which the deployable side must not pull in), with Bluestein's
// chirp-z for lengths that have a prime factor above 64, so every length is O(N log N).
// `bench/resample_bench` measures it against the direct transform it replaced.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "axo/models/emg_chain.hpp"

namespace axo::ident {

/// scipy.signal.resample(x, num) for real x.
std::vector<double> fourier_resample(const std::vector<double>& x, std::size_t num);

/// The same by the definition, term by term, O(N num): the transform the FFT replaced, kept as the
/// independent path its test and `resample_bench` compare against. Not for real work.
std::vector<double> fourier_resample_direct(const std::vector<double>& x, std::size_t num);

/// The thesis mode's envelope on a uniform 100 Hz stream: resample the raw stream (N samples at
/// effective rate fs) to num = round(N 100 / fs) samples, sample j at t0 + j N / (fs num), then the
/// EMG chain at 100 Hz. Returns (times, psi).
std::pair<std::vector<double>, std::vector<double>> thesis_mode_envelope(
    const std::vector<double>& time_s, const std::vector<double>& raw, double fs_Hz);

}  // namespace axo::ident
