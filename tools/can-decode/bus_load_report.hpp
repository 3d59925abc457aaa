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
  double bits = 0.0;          ///< worst-case nominal bit times of one such frame (largest seen)
  double per_cycle = 0.0;     ///< mean count per cycle
  bool fd = false;            ///< seen as a CAN FD frame
};

struct BusLoadReport {
  hil::runner::BusLoad load;          ///< compute_bus_load's result
  double period_s = 0.0;
  double bitrate_bps = 0.0;           ///< nominal (arbitration) rate
  double data_bitrate_bps = 0.0;      ///< CAN FD data-phase rate (frames with BRS)
  double max_utilisation = 0.7;
  double max_rate_mean_hz = 0.0;      ///< max_utilisation · bitrate / mean bits
  double utilisation_mean = 0.0;      ///< mean bits / (bitrate · period)
  double typical_bits = 0.0;          ///< most frequent nominal bit times per cycle
  std::size_t typical_count = 0;      ///< cycles with exactly typical_bits
  double max_rate_typical_hz = 0.0;
  std::vector<FrameShare> shares;     ///< in order of first appearance
  bool has_fd = false;                ///< the cycles hold CAN FD frames
};

/// Computes the report; CAN FD frames count their worst-case time in
/// nominal bit times (hil::runner::worst_case_frame_nominal_bits), the
/// data phase at `rates.data_bps` with BRS. Throws DecodeConfigError for a
/// period or bit rate that is not finite and > 0. Not for a cycle.
BusLoadReport make_bus_load_report(std::span<const can::CanFrame> frames, const FrameDecoder& names,
                                   double period_s, const hil::runner::FdBitRates& rates,
                                   double max_utilisation = 0.7);
/// The same with `bitrate_bps` nominal and FD data phases at 5 Mbit/s.
BusLoadReport make_bus_load_report(std::span<const can::CanFrame> frames, const FrameDecoder& names,
                                   double period_s, double bitrate_bps, double max_utilisation = 0.7);

/// The report as text for the terminal (several lines, ends with '\n').
std::string format_bus_load_report(const BusLoadReport& report);

}  // namespace hil::tools
