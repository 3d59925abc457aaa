#include "hil/runner/faults_plan.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

#include "drivers/canopen/emcy.hpp"
#include "drivers/canopen/nmt.hpp"

namespace hil::runner {
namespace {
using can::FrameFaultAction;

// Longest fault window [SYNCs]: 250 × 4 ms = 1 s, twice the drives' 0.5 s
// heartbeat supervision; durations are log-uniform in [1, this], so short
// glitches the controller may ride through and long outages both occur.
constexpr double kMaxWindowSyncs = 250.0;

struct Target {
  std::uint32_t cob_id;
  std::string what;
};

// The COB-IDs of the cell's cyclic traffic, every one a candidate.
std::vector<Target> cyclic_targets(const hil::cell::DeviceList& devices) {
  std::vector<Target> t{{0x080, "SYNC"}, {0x700u + devices.master_node_id, "the master's heartbeat"}};
  for (std::size_t j = 0; j < devices.drives.size(); ++j) {
    const std::uint32_t n = devices.drives[j].node_id;
    t.push_back({0x180 + n, fmt::format("TPDO1 of drive {}", n)});
    t.push_back({0x200 + n, fmt::format("RPDO1 of drive {}", n)});
    t.push_back({0x700 + n, fmt::format("heartbeat of drive {}", n)});
  }
  if (devices.sensor.kind == hil::cell::ForceSensorKind::kAtiNetCanOem) {
    const std::uint32_t b = static_cast<std::uint32_t>(devices.sensor.base) << 4;
    t.push_back({b, "the F/T sensor's READ_SG request and first reply"});
    t.push_back({b | 1u, "the F/T sensor's second READ_SG reply"});
  } else {
    t.push_back({0x180u + devices.sensor.node_id, "TPDO1 of the analogue module"});
  }
  return t;
}

std::uint64_t draw_duration(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, std::log(kMaxWindowSyncs));
  return static_cast<std::uint64_t>(std::lround(std::exp(u(rng))));
}

void draw_frame_fault(FaultSpec& s, FrameFaultAction action, std::mt19937_64& rng,
                      const hil::cell::DeviceList& devices) {
  const auto targets = cyclic_targets(devices);
  const Target& t = targets[std::uniform_int_distribution<std::size_t>(0, targets.size() - 1)(rng)];
  s.duration_syncs = draw_duration(rng);
  can::FrameFault f;
  f.cob_id = t.cob_id;
  f.action = action;
  f.from_sync = s.at_sync;
  f.to_sync = s.at_sync + s.duration_syncs;
  f.delay_syncs = std::uniform_int_distribution<std::uint64_t>(1, 5)(rng);
  f.corrupt_byte = static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, 7)(rng));
  f.corrupt_mask = static_cast<std::uint8_t>(1u << std::uniform_int_distribution<int>(0, 7)(rng));
  s.frame_faults.push_back(f);
  std::string how = to_string(action);
  if (action == FrameFaultAction::kDelay) how += fmt::format(" by {} SYNCs", f.delay_syncs);
  if (action == FrameFaultAction::kCorrupt) how += fmt::format(" (byte {} ^ 0x{:02X})", f.corrupt_byte, f.corrupt_mask);
  s.detail = fmt::format("{} 0x{:03X} ({}) for {} SYNCs", how, t.cob_id, t.what, s.duration_syncs);
}

// A railed sample: both READ_SG replies with every gauge at +32767 (the
// board's rail, docs/ati-protocol.md) and status bit 15 in the first.
void draw_sensor_overload(FaultSpec& s, std::mt19937_64& rng, const hil::cell::DeviceList& devices) {
  if (devices.sensor.kind != hil::cell::ForceSensorKind::kAtiNetCanOem)
    throw std::invalid_argument("sensor_overload needs an ATI Net CAN OEM sensor (devices.sensor_kind); this cell "
                                "has a CiA 401 module: leave the kind out with --kinds");
  s.duration_syncs = draw_duration(rng);
  const std::uint32_t b = static_cast<std::uint32_t>(devices.sensor.base) << 4;
  for (std::uint32_t id : {b, b | 1u}) {
    can::FrameFault f;
    f.cob_id = id;
    f.action = FrameFaultAction::kRewrite;
    f.from_sync = s.at_sync;
    f.to_sync = s.at_sync + s.duration_syncs;
    const bool first = id == b;
    f.rewrite = [first](can::CanFrame& frame) {
      if (frame.length != (first ? 8 : 6)) return;  // the host's request shares the first ID: leave it
      std::size_t i = 0;
      if (first) {
        frame.data[0] = 0x80;  // status bit 15 "any error" (big-endian)
        frame.data[1] = 0x00;
        i = 2;
      }
      for (; i + 1 < frame.length; i += 2) {
        frame.data[i] = 0x7F;
        frame.data[i + 1] = 0xFF;
      }
    };
    s.frame_faults.push_back(std::move(f));
  }
  s.detail = fmt::format("F/T sensor railed (gauges +32767, status 0x8000) for {} SYNCs", s.duration_syncs);
}

void draw_drive_emcy(FaultSpec& s, std::mt19937_64& rng, const hil::cell::DeviceList& devices) {
  namespace code = canopen::emcy_code;
  static constexpr std::uint16_t kCodes[] = {code::kOverCurrent, code::kVoltage, code::kTemperature,
                                             code::kPositionSensor, code::kGeneric};
  const auto& d = devices.drives[std::uniform_int_distribution<std::size_t>(0, devices.drives.size() - 1)(rng)];
  const std::uint16_t c = kCodes[std::uniform_int_distribution<std::size_t>(0, std::size(kCodes) - 1)(rng)];
  canopen::EmcyMessage m;
  m.node = d.node_id;
  m.error_code = c;
  m.error_register = canopen::error_register::kGeneric;
  s.injected_frames.push_back({s.at_sync, canopen::make_emcy_frame(m)});
  s.detail = fmt::format("EMCY 0x{:04X} from drive {} (the drive itself does not fault)", c, d.node_id);
}

void draw_second_master(FaultSpec& s, std::mt19937_64& rng) {
  using canopen::NmtCommand;
  const int variant = std::uniform_int_distribution<int>(0, 3)(rng);
  if (variant == 3) {  // a second SYNC producer: one extra SYNC after each of the master's
    s.duration_syncs = draw_duration(rng);
    for (std::uint64_t k = s.at_sync; k < s.at_sync + s.duration_syncs; ++k)
      s.injected_frames.push_back({k, can::CanFrame::classic(0x080, {})});
    s.detail = fmt::format("a second SYNC producer for {} SYNCs", s.duration_syncs);
    return;
  }
  static constexpr NmtCommand kCommands[] = {NmtCommand::kStop, NmtCommand::kEnterPreOperational,
                                             NmtCommand::kResetNode};
  const NmtCommand c = kCommands[variant];
  s.injected_frames.push_back({s.at_sync, can::CanFrame::classic(0x000, {static_cast<std::uint8_t>(c), 0x00})});
  s.detail = fmt::format("a second master sends NMT {} to all nodes", canopen::to_string(c));
}

}  // namespace

const std::vector<FaultKind>& in_process_fault_kinds() {
  static const std::vector<FaultKind> kinds{FaultKind::kDrop,         FaultKind::kDelay,     FaultKind::kCorrupt,
                                            FaultKind::kSensorOverload, FaultKind::kDriveEmcy, FaultKind::kSecondMaster,
                                            FaultKind::kErrorPassive, FaultKind::kBusOff};
  return kinds;
}

const std::vector<FaultKind>& process_fault_kinds() {
  static const std::vector<FaultKind> kinds{FaultKind::kControllerKill, FaultKind::kControllerStop,
                                            FaultKind::kPlantKill};
  return kinds;
}

bool is_process_kind(FaultKind kind) noexcept {
  return kind == FaultKind::kControllerKill || kind == FaultKind::kControllerStop || kind == FaultKind::kPlantKill;
}

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kDrop: return "drop";
    case FaultKind::kDelay: return "delay";
    case FaultKind::kCorrupt: return "corrupt";
    case FaultKind::kSensorOverload: return "sensor_overload";
    case FaultKind::kDriveEmcy: return "drive_emcy";
    case FaultKind::kSecondMaster: return "second_master";
    case FaultKind::kErrorPassive: return "error_passive";
    case FaultKind::kBusOff: return "bus_off";
    case FaultKind::kControllerKill: return "controller_kill";
    case FaultKind::kControllerStop: return "controller_stop";
    case FaultKind::kPlantKill: return "plant_kill";
  }
  return "unknown";
}

std::optional<FaultKind> fault_kind(std::string_view name) {
  std::string n(name);
  std::replace(n.begin(), n.end(), '-', '_');
  for (const auto* kinds : {&in_process_fault_kinds(), &process_fault_kinds()})
    for (FaultKind k : *kinds)
      if (n == to_string(k)) return k;
  return std::nullopt;
}

std::shared_ptr<can::FaultPlan> FaultSpec::make_plan() const {
  auto plan = std::make_shared<can::FaultPlan>();
  plan->frame_faults = frame_faults;
  plan->injected_frames = injected_frames;
  plan->injected_errors = injected_errors;
  return plan;
}

std::uint64_t trial_seed(std::uint64_t campaign_seed, FaultKind kind, int trial) noexcept {
  std::uint64_t z = campaign_seed + 0x9E3779B97F4A7C15ULL * (1 + static_cast<std::uint64_t>(kind) * 100003ULL +
                                                              static_cast<std::uint64_t>(trial));
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;  // splitmix64
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return z == 0 ? 1 : z;
}

FaultSpec draw_fault(FaultKind kind, std::uint64_t seed, const TaskSyncs& task, const hil::cell::DeviceList& devices) {
  std::mt19937_64 rng(seed);
  FaultSpec s;
  s.kind = kind;
  s.seed = seed;
  s.at_sync = std::uniform_int_distribution<std::uint64_t>(task.first_sync, task.last_sync)(rng);
  switch (kind) {
    case FaultKind::kDrop: draw_frame_fault(s, FrameFaultAction::kDrop, rng, devices); break;
    case FaultKind::kDelay: draw_frame_fault(s, FrameFaultAction::kDelay, rng, devices); break;
    case FaultKind::kCorrupt: draw_frame_fault(s, FrameFaultAction::kCorrupt, rng, devices); break;
    case FaultKind::kSensorOverload: draw_sensor_overload(s, rng, devices); break;
    case FaultKind::kDriveEmcy: draw_drive_emcy(s, rng, devices); break;
    case FaultKind::kSecondMaster: draw_second_master(s, rng); break;
    case FaultKind::kErrorPassive:
      s.injected_errors.push_back({s.at_sync, can::BusErrorKind::kErrorPassive, std::chrono::microseconds(0)});
      s.detail = "the controller's CAN controller reports error-passive (CAN_ERR_CRTL_TX/RX_PASSIVE)";
      break;
    case FaultKind::kControllerKill:
      s.detail = "SIGKILL to the controller (no stop sequence)";
      break;
    case FaultKind::kControllerStop: {
      std::uniform_real_distribution<double> u(std::log(kMinFreezeS), std::log(kMaxFreezeS));
      s.freeze_s = std::exp(u(rng));
      s.detail = fmt::format("SIGSTOP to the controller for {:.0f} ms, then SIGCONT", s.freeze_s * 1e3);
      break;
    }
    case FaultKind::kPlantKill:
      s.detail = "SIGKILL to the plant (the drives and the sensor vanish from the bus)";
      break;
    case FaultKind::kBusOff: {
      // How long until the controller restarts (the kernel's restart-ms,
      // commonly 100 ms): up to 1 s, past the drives' 0.5 s heartbeat
      // supervision, so both the controller's and the drives' stop occur.
      const auto off_ms = std::uniform_int_distribution<int>(0, 1000)(rng);
      s.injected_errors.push_back({s.at_sync, can::BusErrorKind::kBusOff, std::chrono::milliseconds(off_ms)});
      s.detail = fmt::format("bus-off (CAN_ERR_BUSOFF): the controller sends nothing for {} ms, then "
                             "CAN_ERR_RESTARTED", off_ms);
      break;
    }
  }
  return s;
}

}  // namespace hil::runner
