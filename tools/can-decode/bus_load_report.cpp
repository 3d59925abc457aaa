#include "tools/can-decode/bus_load_report.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include "drivers/canopen/common.hpp"
#include "tools/can-decode/cell_bus.hpp"

namespace hil::tools {

namespace {

bool is_sync(const can::CanFrame& f) { return !f.extended && f.id == hil::canopen::cob::kSync; }

std::string line(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// Whole bit counts as before ("765"); FD frames' fractional bit times with one decimal.
std::string bits_text(double bits, int width = 0) {
  char buf[32];
  if (bits == std::floor(bits)) {
    std::snprintf(buf, sizeof buf, "%*.0f", width, bits);
  } else {
    std::snprintf(buf, sizeof buf, "%*.1f", width, bits);
  }
  return buf;
}

}  // namespace

BusLoadReport make_bus_load_report(std::span<const can::CanFrame> frames, const FrameDecoder& names,
                                   double period_s, double bitrate_bps, double max_utilisation) {
  return make_bus_load_report(frames, names, period_s,
                              hil::runner::FdBitRates{bitrate_bps, hil::runner::FdBitRates{}.data_bps},
                              max_utilisation);
}

BusLoadReport make_bus_load_report(std::span<const can::CanFrame> frames, const FrameDecoder& names,
                                   double period_s, const hil::runner::FdBitRates& rates,
                                   double max_utilisation) {
  const double bitrate_bps = rates.nominal_bps;
  if (!std::isfinite(period_s) || period_s <= 0.0)
    throw DecodeConfigError("--period-s: " + std::to_string(period_s) + " s must be finite and > 0 (e.g. 0.004)");
  if (!std::isfinite(bitrate_bps) || bitrate_bps <= 0.0)
    throw DecodeConfigError("--bitrate: " + std::to_string(bitrate_bps) + " bit/s must be > 0 (e.g. 1000000)");
  if (!std::isfinite(rates.data_bps) || rates.data_bps <= 0.0)
    throw DecodeConfigError("--data-bitrate: " + std::to_string(rates.data_bps) +
                            " bit/s must be > 0 (e.g. 5000000)");
  BusLoadReport r;
  r.load = hil::runner::compute_bus_load(frames, period_s, rates, max_utilisation);
  r.period_s = period_s;
  r.bitrate_bps = bitrate_bps;
  r.data_bitrate_bps = rates.data_bps;
  r.max_utilisation = max_utilisation;
  if (r.load.bits_per_cycle_mean > 0) {
    r.max_rate_mean_hz = max_utilisation * bitrate_bps / r.load.bits_per_cycle_mean;
    r.utilisation_mean = r.load.bits_per_cycle_mean / (bitrate_bps * period_s);
  }

  // Cycles as compute_bus_load groups them: from one SYNC to the next; the
  // part after the last SYNC counts only if it is the only cycle.
  struct Cycle {
    std::size_t begin, end;
    double bits;
  };
  std::vector<Cycle> cycles;
  std::optional<std::size_t> start;
  double bits = 0.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (is_sync(frames[i])) {
      if (start) cycles.push_back({*start, i, bits});
      start = i;
      bits = 0.0;
    }
    if (start) bits += hil::runner::worst_case_frame_nominal_bits(frames[i], rates);
  }
  if (cycles.empty() && start) cycles.push_back({*start, frames.size(), bits});

  std::map<double, std::size_t> histogram;  // the same frames sum to the same double
  std::map<std::string, std::size_t> index_of;
  std::vector<std::size_t> counts;
  for (const auto& c : cycles) {
    ++histogram[c.bits];
    for (std::size_t i = c.begin; i < c.end; ++i) {
      const std::string n = names.name(frames[i]);
      auto [it, inserted] = index_of.emplace(n, r.shares.size());
      if (inserted) {
        r.shares.push_back({n, 0.0, 0.0, false});
        counts.push_back(0);
      }
      auto& s = r.shares[it->second];
      s.bits = std::max(s.bits, hil::runner::worst_case_frame_nominal_bits(frames[i], rates));
      s.fd = s.fd || frames[i].fd;
      r.has_fd = r.has_fd || frames[i].fd;
      ++counts[it->second];
    }
  }
  for (std::size_t i = 0; i < r.shares.size(); ++i)
    r.shares[i].per_cycle = static_cast<double>(counts[i]) / static_cast<double>(cycles.size());
  for (const auto& [b, n] : histogram) {
    if (n > r.typical_count) {
      r.typical_count = n;
      r.typical_bits = b;
    }
  }
  if (r.typical_bits > 0)
    r.max_rate_typical_hz = max_utilisation * bitrate_bps / r.typical_bits;
  return r;
}

std::string format_bus_load_report(const BusLoadReport& r) {
  const double pct = 100.0 * r.max_utilisation;
  std::string s = "bus load (worst-case bit stuffing, 3-bit interframe space; a cycle runs from one SYNC\n"
                  "to the next; frames before the first SYNC are not counted)\n";
  if (r.has_fd)
    s += line("  CAN FD frames: arbitration at %.0f bit/s, data phase at %.0f bit/s with BRS; counted in\n"
              "    nominal bit times (time x %.0f bit/s)",
              r.bitrate_bps, r.data_bitrate_bps, r.bitrate_bps) +
         "\n";
  s += "  cycles:                " + std::to_string(r.load.cycles) + "\n";
  if (r.load.cycles == 0) return s + "  no SYNC (0x080) in the input: no control cycle to measure\n";
  s += line("  bits per cycle:        mean %.1f, worst ", r.load.bits_per_cycle_mean) +
       bits_text(r.load.bits_per_cycle_worst) + "\n";
  s += "  most frequent cycle:   " + bits_text(r.typical_bits) + " bits (" +
       std::to_string(r.typical_count) + " of " + std::to_string(r.load.cycles) + " cycles)\n";
  s += line("  highest cycle rate under %.0f %% of %.0f bit/s:", pct, r.bitrate_bps) + "\n";
  s += line("    worst cycle %.1f Hz, mean cycle %.1f Hz, most frequent cycle %.1f Hz", r.load.max_rate_hz,
            r.max_rate_mean_hz, r.max_rate_typical_hz) +
       "\n";
  s += line("  utilisation at period %g s (%.1f Hz):", r.period_s, 1.0 / r.period_s) + "\n";
  s += line("    worst cycle %.2f %%, mean cycle %.2f %%", 100.0 * r.load.utilisation_at_period,
            100.0 * r.utilisation_mean) +
       "\n";
  s += "  frames per cycle (mean count x worst-case bits):\n";
  for (const auto& sh : r.shares) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "    %-28s %7.3f x %s bits%s\n", sh.name.c_str(), sh.per_cycle,
                  bits_text(sh.bits, 3).c_str(), sh.fd ? " (CAN FD)" : "");
    s += buf;
  }
  return s;
}

}  // namespace hil::tools
