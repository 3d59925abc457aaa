#include "hil/lib/bus_load.hpp"

#include <algorithm>
#include <vector>

namespace hil::runner {

std::size_t worst_case_frame_bits(const hil::can::CanFrame& f) {
  const std::size_t n = f.rtr ? 0 : f.length;
  if (f.extended) return 8 * n + 67 + (54 + 8 * n - 1) / 4;
  return 8 * n + 47 + (34 + 8 * n - 1) / 4;
}

namespace {

// The two phases of an FD frame in bits (formula in the header).
struct FdFrameBits {
  std::size_t nominal = 0, data = 0;
};

FdFrameBits fd_frame_bits(const hil::can::CanFrame& f) {
  const std::size_t n = f.length;
  const std::size_t arbitration = f.extended ? 37 : 17;
  const std::size_t crc = n <= 16 ? 17 : 21;
  return {arbitration + (arbitration - 1) / 4 + 13, 1 + 4 + 8 * n + (5 + 8 * n) / 4 + 4 + crc + (4 + crc + 3) / 4};
}

}  // namespace

double worst_case_frame_time_s(const hil::can::CanFrame& f, const FdBitRates& r) {
  if (!f.fd) return static_cast<double>(worst_case_frame_bits(f)) / r.nominal_bps;
  const FdFrameBits b = fd_frame_bits(f);
  const double data_bps = f.bitrate_switch ? r.data_bps : r.nominal_bps;
  return static_cast<double>(b.nominal) / r.nominal_bps + static_cast<double>(b.data) / data_bps;
}

double worst_case_frame_nominal_bits(const hil::can::CanFrame& f, const FdBitRates& r) {
  if (!f.fd) return static_cast<double>(worst_case_frame_bits(f));
  const FdFrameBits b = fd_frame_bits(f);
  const double data_bps = f.bitrate_switch ? r.data_bps : r.nominal_bps;
  return static_cast<double>(b.nominal) + static_cast<double>(b.data) * (r.nominal_bps / data_bps);
}

BusLoad compute_bus_load(std::span<const hil::can::CanFrame> frames, double period_s, double bitrate_bps,
                         double max_utilisation) {
  return compute_bus_load(frames, period_s, FdBitRates{bitrate_bps, FdBitRates{}.data_bps}, max_utilisation);
}

BusLoad compute_bus_load(std::span<const hil::can::CanFrame> frames, double period_s, const FdBitRates& rates,
                         double max_utilisation) {
  const double bitrate_bps = rates.nominal_bps;
  BusLoad load;
  double current = 0.0, total = 0.0;
  std::vector<double> per_cycle;
  bool in_cycle = false;
  auto close_cycle = [&] {
    if (!in_cycle) return;
    ++load.cycles;
    total += current;
    per_cycle.push_back(current);
    load.bits_per_cycle_worst = std::max(load.bits_per_cycle_worst, current);
  };
  for (const auto& f : frames) {
    const bool is_sync = !f.extended && f.id == 0x080;
    if (is_sync) {
      close_cycle();
      in_cycle = true;
      current = 0.0;
    }
    if (in_cycle) current += worst_case_frame_nominal_bits(f, rates);
  }
  // The last cycle may be cut short by the end of the recording: count it
  // only if it is the only one.
  if (load.cycles == 0) close_cycle();
  if (load.cycles > 0) {
    load.bits_per_cycle_mean = total / static_cast<double>(load.cycles);
    std::nth_element(per_cycle.begin(), per_cycle.begin() + per_cycle.size() / 2, per_cycle.end());
    load.bits_per_cycle_median = per_cycle[per_cycle.size() / 2];
  }
  if (load.bits_per_cycle_worst > 0) {
    load.max_rate_hz = max_utilisation * bitrate_bps / load.bits_per_cycle_worst;
    load.utilisation_at_period = load.bits_per_cycle_worst / (bitrate_bps * period_s);
  }
  return load;
}

}  // namespace hil::runner
