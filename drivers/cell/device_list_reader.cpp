#include "drivers/cell/device_list_reader.hpp"

#include "drivers/config/toml_section.hpp"

namespace hil::cell {
namespace {

using Section = config::TomlSection<DeviceListError>;

std::vector<Encoder> read_encoders(const Section& s) {
  const toml::node* n = s.get("encoders");
  if (!n) return {Encoder::kMotor};
  const toml::array* a = n->as_array();
  if (!a || a->empty()) s.fail("encoders", "expected a non-empty list of names, e.g. [\"motor\"]");
  std::vector<Encoder> out;
  for (const auto& e : *a) {
    const auto name = e.value<std::string>();
    if (name == "motor") out.push_back(Encoder::kMotor);
    else if (name == "load") out.push_back(Encoder::kLoad);
    else s.fail("encoders", "\"" + name.value_or("?") + "\" is not an encoder kind (known: \"motor\", \"load\")");
  }
  return out;
}

DriveSpec read_drive(const toml::table& entry, std::size_t j, const std::string& source, const DriveSpec& def) {
  const std::string what = "devices.drive[" + std::to_string(j + 1) + "]";
  toml::table holder;
  holder.insert(what, entry);
  const Section s(holder, what, source,
                  {"node_id", "name", "product", "holding_brake", "rated_torque_nm", "torque_limit_nm", "counts_per_rev", "encoders",
                   "gear_ratio", "load_counts_per_rev"});
  DriveSpec d = def;
  d.node_id = static_cast<std::uint8_t>(s.integer("node_id", def.node_id, 1, 127));
  d.name = s.text("name", def.name, {});
  d.product = s.text("product", def.product, {});
  d.holding_brake = s.boolean("holding_brake", def.holding_brake);
  d.rated_torque_nm = s.positive("rated_torque_nm", def.rated_torque_nm);
  d.torque_limit_nm = s.positive("torque_limit_nm", def.torque_limit_nm);
  d.counts_per_rev = s.positive("counts_per_rev", def.counts_per_rev);
  d.gear_ratio = s.positive("gear_ratio", def.gear_ratio);
  d.load_counts_per_rev = s.positive("load_counts_per_rev", def.load_counts_per_rev);
  d.encoders = read_encoders(s);
  try {
    d.validate(what);
  } catch (const DeviceListError& e) {
    throw DeviceListError(source + ": " + e.what());
  }
  return d;
}

std::vector<DriveSpec> read_drives(const Section& dev, const std::string& source, const std::vector<DriveSpec>& defaults) {
  const toml::node* n = dev.get("drive");
  if (!n) return defaults;
  const toml::array* a = n->as_array();
  if (!a || a->empty() || !a->is_array_of_tables())
    dev.fail("drive", "expected one [[devices.drive]] table per joint");
  std::vector<DriveSpec> out;
  for (std::size_t j = 0; j < a->size(); ++j) {
    // An entry starts from the robot's default for its joint (name, limits).
    const DriveSpec def = j < defaults.size() ? defaults[j] : DriveSpec{};
    out.push_back(read_drive(*a->get(j)->as_table(), j, source, def));
  }
  return out;
}

}  // namespace

const std::set<std::string>& device_list_keys() {
  static const std::set<std::string> keys{"drive",           "master_node_id",  "can_fd",         "sensor_kind",
                                          "sensor_base",     "sensor_streaming", "sensor_node_id",  "drive1_node_id",
                                          "drive2_node_id",  "rated_torque_nm", "torque_limit_nm",
                                          "counts_per_rev"};  // the last five only to refuse them by name
  return keys;
}

namespace {

// The keys of the two-drive layout before the device list; refused with
// the way to say it now, so an old file cannot silently talk to the wrong
// nodes.
void refuse_old_layout(const Section& dev) {
  for (const char* key : {"drive1_node_id", "drive2_node_id", "rated_torque_nm", "torque_limit_nm", "counts_per_rev"})
    if (dev.has(key))
      dev.fail(key, "the drives are a list now: give one [[devices.drive]] table per joint with node_id, "
                    "rated_torque_nm, torque_limit_nm, counts_per_rev (docs/architecture.md)");
}

// A key of the other sensor kind would be silently ignored (a base the
// CiA 401 module does not have, a node ID the ATI board does not have):
// refused by name.
void refuse_other_sensor_keys(const Section& dev, ForceSensorKind kind) {
  if (kind == ForceSensorKind::kCia401AnalogInput) {
    for (const char* key : {"sensor_base", "sensor_streaming"})
      if (dev.has(key))
        dev.fail(key, "is for sensor_kind = \"ati_netcanoem\"; this cell's sensor is a CiA 401 analog module, "
                      "a CANopen node at devices.sensor_node_id: drop the key");
  } else if (dev.has("sensor_node_id")) {
    dev.fail("sensor_node_id", "is for sensor_kind = \"cia401_analog\"; the ATI board is no CANopen node, its 16 "
                               "IDs come from devices.sensor_base: drop the key");
  }
}

}  // namespace

DeviceList read_device_list(const toml::table& root, const std::string& source, std::string_view robot_model) {
  DeviceList d = robot_devices(robot_model);
  const Section dev(root, "devices", source, false);
  refuse_old_layout(dev);
  d.drives = read_drives(dev, source, d.drives);
  d.master_node_id = static_cast<std::uint8_t>(dev.integer("master_node_id", d.master_node_id, 1, 127));
  d.can_fd = dev.boolean("can_fd", d.can_fd);
  try {
    d.sensor.kind = force_sensor_kind(dev.text("sensor_kind", to_string(d.sensor.kind), {}));
  } catch (const DeviceListError& e) {
    dev.fail("sensor_kind", e.what());
  }
  refuse_other_sensor_keys(dev, d.sensor.kind);
  d.sensor.base = static_cast<std::uint8_t>(dev.integer("sensor_base", d.sensor.base, 0, 0x7F));
  d.sensor.streaming = dev.boolean("sensor_streaming", d.sensor.streaming);
  d.sensor.node_id = static_cast<std::uint8_t>(dev.integer("sensor_node_id", d.sensor.node_id, 1, 127));
  try {
    d.validate();
  } catch (const DeviceListError& e) {
    throw DeviceListError(source + ": " + e.what());
  }
  return d;
}

}  // namespace hil::cell
