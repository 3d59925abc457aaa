#include "drivers/cell/device_list.hpp"

#include <cmath>

#include "drivers/cell/can_id_layout.hpp"

namespace hil::cell {
namespace {

std::string num(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

const char* to_string(Encoder e) noexcept {
  switch (e) {
    case Encoder::kMotor: return "motor";
    case Encoder::kLoad: return "load";
  }
  return "?";
}

const char* to_string(ForceSensorKind k) noexcept {
  switch (k) {
    case ForceSensorKind::kAtiNetCanOem: return "ati_netcanoem";
    case ForceSensorKind::kCia401AnalogInput: return "cia401_analog";
  }
  return "?";
}

ForceSensorKind force_sensor_kind(std::string_view name) {
  if (name == "ati_netcanoem") return ForceSensorKind::kAtiNetCanOem;
  if (name == "cia401_analog") return ForceSensorKind::kCia401AnalogInput;
  throw DeviceListError("devices.sensor_kind: \"" + std::string(name) +
                        "\" is not a known force sensor (known: \"ati_netcanoem\", \"cia401_analog\")");
}

void DriveSpec::validate(const std::string& what) const {
  if (node_id < 1 || node_id > 127)
    throw DeviceListError(what + ".node_id: " + std::to_string(node_id) + " is not a CANopen node ID (1..127)");
  if (!(std::isfinite(rated_torque_nm) && rated_torque_nm > 0.0))
    throw DeviceListError(what + ".rated_torque_nm: must be finite and > 0 (got " + num(rated_torque_nm) + ")");
  if (!(std::isfinite(torque_limit_nm) && torque_limit_nm > 0.0))
    throw DeviceListError(what + ".torque_limit_nm: must be finite and > 0 (got " + num(torque_limit_nm) + ")");
  if (torque_limit_nm / rated_torque_nm * 1000.0 > 32767.0)
    throw DeviceListError(what + ".torque_limit_nm: " + num(torque_limit_nm) + " N·m is more than 32767 ‰ of the rated " +
                          num(rated_torque_nm) + " N·m (0x6072 cannot hold it)");
  if (!(std::isfinite(counts_per_rev) && counts_per_rev >= 1.0 && counts_per_rev <= 4294967295.0 &&
        counts_per_rev == std::round(counts_per_rev)))
    throw DeviceListError(what + ".counts_per_rev: must be a whole number in 1..2^32-1 (got " + num(counts_per_rev) + ")");
  if (!(std::isfinite(gear_ratio) && gear_ratio > 0.0))
    throw DeviceListError(what + ".gear_ratio: must be finite and > 0 (got " + num(gear_ratio) + ")");
  if (encoders.empty() || encoders.front() != Encoder::kMotor)
    throw DeviceListError(what + ".encoders: the first encoder must be \"motor\" (0x6064/0x606C)");
  if (encoders.size() > 2 || (encoders.size() == 2 && encoders[1] != Encoder::kLoad))
    throw DeviceListError(what + ".encoders: expected [\"motor\"] or [\"motor\", \"load\"]");
  if (!(std::isfinite(load_counts_per_rev) && load_counts_per_rev >= 1.0 && load_counts_per_rev <= 4294967295.0 &&
        load_counts_per_rev == std::round(load_counts_per_rev)))
    throw DeviceListError(what + ".load_counts_per_rev: must be a whole number in 1..2^32-1 (got " +
                          num(load_counts_per_rev) + ")");
}

bool DriveSpec::has_load_encoder() const noexcept {
  return encoders.size() == 2 && encoders[1] == Encoder::kLoad;
}

void DeviceList::validate() const {
  if (drives.empty()) throw DeviceListError("devices.drive: a cell needs at least one drive");
  if (drives.size() > kMaxDrives)
    throw DeviceListError("devices.drive: " + std::to_string(drives.size()) + " drives, more than the " +
                          std::to_string(kMaxDrives) + " a cell may have");
  for (std::size_t j = 0; j < drives.size(); ++j) drives[j].validate("devices.drive[" + std::to_string(j + 1) + "]");
  // Node IDs in range and unique, no CAN ID used twice (drives, master,
  // CiA 401 module, ATI board): the one layout check (can_id_layout.hpp).
  require_free_can_id_layout(*this);
}

std::vector<std::uint8_t> DeviceList::drive_node_ids() const {
  std::vector<std::uint8_t> ids;
  for (const auto& d : drives) ids.push_back(d.node_id);
  return ids;
}

}  // namespace hil::cell
