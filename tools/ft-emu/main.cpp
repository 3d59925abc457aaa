// ft-emu: one emulated ATI Net CAN OEM F/T board on a CAN bus, with a
// constant or scripted wrench, so any ATI driver (ours or another) can be
// tried against it. It answers every request of the manual's protocol and
// takes a sample at each SYNC (0x080); see drivers/ati/ft_sensor_device.hpp
// and docs/ati-protocol.md.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "drivers/ati/ati_error.hpp"
#include "drivers/ati/ft_sensor_device.hpp"
#include "drivers/can/bus_factory.hpp"
#include "drivers/cell/can_id_layout.hpp"
#include "tools/ft-emu/wrench_script.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

unsigned parse_uint(const std::string& text, const char* what, unsigned max) {
  std::size_t used = 0;
  unsigned long v = 0;
  try {
    v = std::stoul(text, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v > max)
    throw hil::ati::AtiConfigError(std::string(what) + " '" + text + "' is not a number in 0.." +
                                   std::to_string(max) + " (decimal or 0x hex)");
  return static_cast<unsigned>(v);
}

std::vector<std::uint8_t> parse_nodes(const std::string& text) {
  std::vector<std::uint8_t> out;
  if (text.empty() || text == "none") return out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto comma = text.find(',', pos);
    const auto item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    out.push_back(static_cast<std::uint8_t>(parse_uint(item, "CANopen node id", 127)));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

// The bus as the options describe it, for the cell's one layout check.
hil::cell::CanIdLayout bus_layout(std::uint8_t base, const std::vector<std::uint8_t>& nodes, std::uint8_t master) {
  hil::cell::CanIdLayout layout;
  layout.nodes.push_back({master, "master", "", "--master-node"});
  for (const auto n : nodes) layout.nodes.push_back({n, "CANopen", "", "--nodes"});
  layout.ati = hil::cell::AtiUser{base, "--base"};
  return layout;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ft-emu: one emulated ATI Net CAN OEM force/torque board (answers READ_SG and the\n"
               "other requests of ATI manual 9610-05-1030; samples the wrench at each SYNC 0x080)"};
  std::string can_spec, base_text = "0x01", wrench_text = "0,0,0,0,0,0", script_path, serial = "FTEMU001";
  std::string nodes_text = "1,2", master_text = "0x7F", log_level = "info";
  double period_s = 0.004, noise_counts = 0.0;
  std::uint64_t seed = 1;
  bool stream = false, allow_collision = false;
  app.add_option("--can", can_spec, "bus: interface (vcan0, can0) or a bus spec (socketcan:can0,own; loopback:name)")
      ->required();
  app.add_option("--base", base_text, "7-bit ATI base identifier; the board uses IDs (base<<4)|0x0..0xF")
      ->capture_default_str();
  app.add_option("--wrench", wrench_text, "constant wrench fx,fy,fz,tx,ty,tz in N and N·m (sensor frame)")
      ->capture_default_str();
  app.add_option("--script", script_path,
                 "CSV file t_s,fx,fy,fz,tx,ty,tz (N, N·m), linearly interpolated at t = SYNC count x "
                 "period; overrides --wrench");
  app.add_option("--period-s", period_s, "SYNC period in s, maps the SYNC count to script time")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--noise-counts", noise_counts, "standard deviation of the per-gauge noise, gauge counts")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "seed of the noise generator (same seed, same noise)")->capture_default_str();
  app.add_flag("--stream", stream,
               "send the two READ_SG reply frames at every SYNC unasked (our extension, not in the ATI "
               "manual; requests are still answered)");
  app.add_option("--serial", serial, "serial number the board reports (exactly 8 ASCII characters)")
      ->capture_default_str();
  app.add_option("--nodes", nodes_text,
                 "CANopen node ids on the same bus, checked for COB-ID collisions ('none' to skip)")
      ->capture_default_str();
  app.add_option("--master-node", master_text, "CANopen master node id on the bus")->capture_default_str();
  app.add_flag("--allow-collision", allow_collision,
               "run even if the board's IDs collide with CANopen COB-IDs (e.g. factory base 0x20)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  spdlog::set_level(spdlog::level::from_str(log_level));
  try {
    using namespace hil::ati;
    const auto base = static_cast<std::uint8_t>(parse_uint(base_text, "--base", kMaxBase));
    const auto nodes = parse_nodes(nodes_text);
    const auto master = static_cast<std::uint8_t>(parse_uint(master_text, "--master-node", 127));
    if (!nodes.empty()) {
      try {
        hil::cell::require_free_can_id_layout(bus_layout(base, nodes, master));
      } catch (const hil::cell::DeviceListError& e) {
        if (!allow_collision) throw AtiConfigError(std::string(e.what()) + " (or pass --allow-collision)");
        spdlog::warn("{}", e.what());
      }
    }
    const WrenchScript script =
        script_path.empty() ? WrenchScript::constant(parse_wrench(wrench_text)) : WrenchScript::load(script_path);

    auto bus = hil::can::open_bus(can_spec);
    const hil::can::CanFilter filters[] = {
        hil::can::CanFilter::exact(kSyncCobId),
        {std::uint32_t{base} << 4, 0x7F0, false, true, false},
    };
    bus->set_filters(filters);

    FtSensorDeviceConfig cfg;
    cfg.base = base;
    cfg.noise_counts = noise_counts;
    cfg.seed = seed;
    cfg.streaming = stream;
    cfg.serial = serial;
    FtSensorDevice device(*bus, GaugeModel::mini45_like(), cfg);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    spdlog::info("ft-emu: board at base {} (IDs {}..{}) on {}, {}, {}, period {} s, noise {} counts, seed {}",
                 hex(base), hex(make_id(base, std::uint8_t{0}), 3), hex(make_id(base, std::uint8_t{15}), 3),
                 bus->name(), script_path.empty() ? "constant wrench " + wrench_text : "script " + script_path,
                 stream ? "streaming at SYNC" : "polled", period_s, noise_counts, seed);

    std::uint64_t sync_count = 0;
    device.set_sample(script.at(0.0));
    while (!g_stop) {
      auto event = bus->receive(std::chrono::milliseconds(100));
      if (!event) continue;
      if (const auto* err = std::get_if<hil::can::BusErrorEvent>(&*event)) {
        spdlog::warn("ft-emu: bus error: {}", err->description);
        continue;
      }
      const auto& frame = std::get<hil::can::ReceivedFrame>(*event).frame;
      if (frame.id == kSyncCobId && !frame.extended) {
        // The sample of SYNC k is the wrench at t_k = k·T (k from 0).
        device.set_sample(script.at(static_cast<double>(sync_count) * period_s));
        ++sync_count;
      }
      device.handle(frame);
    }
    const auto& c = device.counters();
    spdlog::info("ft-emu: stopped after {} SYNCs, {} requests, {} malformed, {} unknown opcode, "
                 "{} saturated samples, {} send failures",
                 c.syncs, c.requests, c.malformed, c.unknown_opcode, c.saturated_samples, c.sends.failed);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("ft-emu: {}", e.what());
    return 1;
  }
}
