// The --bus-load summary of can-decode: hil::runner::compute_bus_load (the
// one implementation of worst-case frame bits and cycle grouping) plus a
// per-frame breakdown of the cycles and the most frequent cycle length.
#pragma once

#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "drivers/can/can_frame.hpp"
#include "hil/lib/bus_load.hpp"
#include "tools/can-decode/frame_decoder.hpp"

namespace hil::tools {

struct FrameShare {
  std::string name;           ///< FrameDecoder::name of the frame
  std::size_t bits = 0;       ///< worst-case bits of one such frame (largest seen)
  double per_cycle = 0.0;     ///< mean count per cycle
};

struct BusLoadReport {
  hil::runner::BusLoad load;          ///< compute_bus_load's result
  double period_s = 0.0;
  double bitrate_bps = 0.0;
  double max_utilisation = 0.7;
  double max_rate_mean_hz = 0.0;      ///< max_utilisation · bitrate / mean bits
  double utilisation_mean = 0.0;      ///< mean bits / (bitrate · period)
  std::size_t typical_bits = 0;       ///< most frequent bits per cycle
  std::size_t typical_count = 0;      ///< cycles with exactly typical_bits
  double max_rate_typical_hz = 0.0;
  std::vector<FrameShare> shares;     ///< in order of first appearance
};

/// Computes the report. Throws DecodeConfigError for a period or bit rate
/// that is not finite and > 0. Not for a cycle.
BusLoadReport make_bus_load_report(std::span<const can::CanFrame> frames, const FrameDecoder& names,
                                   double period_s, double bitrate_bps, double max_utilisation = 0.7);

/// The report as text for the terminal (several lines, ends with '\n').
std::string format_bus_load_report(const BusLoadReport& report);

}  // namespace hil::tools
