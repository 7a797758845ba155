// Finding a Kin-Com record's start on the Myo clock
// (`docs/reference/formats.md#kin-com-exports`).
//
// The forearm band's accelerometer reads gravity in the forearm's frame, so it follows the elbow
// angle the Kin-Com logs. The band's roll about the forearm is unknown, so only roll-free features
// are used: the component along the forearm (Myo x axis), g cos(theta + c), and the magnitude
// across it, g |sin(theta + c)|; the Kin-Com side gives the same from its angle. Both are put on a
// 100 Hz grid from band 0's first EMG sample; the offset is the lag that maximises the summed
// Pearson correlation (the along-axis sign left free, as the band may be worn either way),
// refined to a fraction of a sample by a parabola through the peak.
//
// Reported: the offset, the peak correlation, and its margin over the best other peak at least
// half a second away. An isokinetic exercise repeats itself, so a shifted match can come close;
// below `min_margin` (or a peak below `min_peak`) the match is ambiguous and refused, naming the
// exercise and suggesting `offset_s` in the manifest.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/myo_log.hpp"

namespace axo::ident {

struct AlignmentOptions {
  double min_peak{0.8};
  double min_margin{0.01};
  double exclusion_s{0.5};  ///< how far another peak must be to count as "the next"
};

struct Alignment {
  double offset_s{};  ///< Kin-Com start after `reference_s`
  double peak{};      ///< summed correlation / 2, in [-1, 1]
  double margin{};    ///< peak minus the next peak
  double next_offset_s{};
};

class AlignmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// reference_s: band 0's first EMG sample (`docs/reference/formats.md#session-manifests`). Throws
/// AlignmentError when the match is ambiguous or the IMU record cannot contain the Kin-Com record.
Alignment align_kincom_to_imu(const KinComExport& kincom, const MyoImuLog& forearm_imu,
                              double reference_s, const std::string& exercise,
                              const AlignmentOptions& options = {});

}  // namespace axo::ident
