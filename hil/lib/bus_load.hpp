// Worst-case bit time of CAN frames and the bus load of a control cycle.
//
// Worst-case stuffing (Tindell/Davis), including the 3-bit interframe space:
//   standard (11-bit) data frame, n bytes:  8n + 47 + floor((34 + 8n − 1) / 4)
//   extended (29-bit) data frame, n bytes:  8n + 67 + floor((54 + 8n − 1) / 4)
// e.g. SYNC (n = 0) 55 bits, a 4-byte RPDO 95, an 8-byte TPDO 135.
// CAN FD frames (worst_case_frame_time_s) count their arbitration phase at
// the nominal rate and, with BRS, their data phase at the data rate; a
// cycle's load is given in nominal bit times (µs at 1 Mbit/s), so classic
// frames count their bits and an FD frame its time × the nominal rate.
#pragma once

#include <cstddef>
#include <span>

#include "drivers/can/can_frame.hpp"

namespace hil::runner {

/// Worst-case length in bits of one frame on the wire (with stuffing and IFS).
std::size_t worst_case_frame_bits(const hil::can::CanFrame& frame);

/// Bit rates of a CAN FD bus: the nominal (arbitration) rate and the data
/// rate used after BRS.
struct FdBitRates {
  double nominal_bps = 1e6;
  double data_bps = 5e6;
};

/// Worst-case time [s] of one frame on the wire. Classic frames:
/// worst_case_frame_bits / nominal. CAN FD frames with BRS (ISO 11898-1:2015):
///   nominal phase: SOF, 11-bit ID (29: + 20), RRS, IDE, FDF, res, BRS = 17
///     bits (37), worst-case dynamic stuffing floor((17 − 1)/4) = 4 (9), the
///     CRC delimiter, ACK slot and delimiter, EOF 7 and IFS 3 (13 bits);
///   data phase: ESI, DLC 4, 8n data bits with worst-case dynamic stuffing
///     floor((5 + 8n)/4), the stuff count 4, the CRC (17 bits for n <= 16,
///     21 above) with its fixed stuff bits ceil((4 + CRC)/4).
/// An FD frame without BRS counts both phases at the nominal rate.
double worst_case_frame_time_s(const hil::can::CanFrame& frame, const FdBitRates& rates);

/// The same length in nominal bit times: worst_case_frame_bits exactly for
/// a classic frame, worst_case_frame_time_s × rates.nominal_bps for an FD
/// frame (e.g. 16 bytes with BRS at 1/5 Mbit/s: 34 + 193/5 = 72.6).
double worst_case_frame_nominal_bits(const hil::can::CanFrame& frame, const FdBitRates& rates);

struct BusLoad {
  std::size_t cycles = 0;               ///< control cycles (SYNC frames) seen
  double bits_per_cycle_worst = 0.0;    ///< largest sum over one cycle (nominal bit times)
  double bits_per_cycle_mean = 0.0;
  double bits_per_cycle_median = 0.0;   ///< the typical cycle (heartbeats and bring-up aside)
  double max_rate_hz = 0.0;             ///< highest cycle rate under `max_utilisation`
  double utilisation_at_period = 0.0;   ///< worst cycle's bits / (bitrate · period)
};

/// Bus load of a recorded run: frames are grouped into cycles that start at
/// each SYNC (COB-ID 0x080); frames before the first SYNC (bring-up) are not
/// counted; each frame counts worst_case_frame_nominal_bits. `period_s` is
/// the control period, `rates` the nominal and CAN FD data bit rates.
BusLoad compute_bus_load(std::span<const hil::can::CanFrame> frames, double period_s, const FdBitRates& rates,
                         double max_utilisation = 0.7);
/// The same with `bitrate_bps` nominal and FD data phases at 5 Mbit/s.
BusLoad compute_bus_load(std::span<const hil::can::CanFrame> frames, double period_s,
                         double bitrate_bps = 1e6, double max_utilisation = 0.7);

}  // namespace hil::runner
