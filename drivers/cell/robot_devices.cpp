// Each robot's default devices: the one place that knows how many drives a
// robot has and what they are. A new robot adds one function here.
#include "drivers/cell/device_list.hpp"

namespace hil::cell {
namespace {

// Pagilla & Yu (2001), Sec. 5: two NSK Megatorque direct drives, base
// 245 N·m and elbow 40 N·m, 156 400 counts/rev (docs/cells/pagilla.md);
// the ATI board at base 0x01 (IDs 0x010-0x01F, clear of every drive's
// COB-IDs; the factory base 0x20 collides with RPDO1 of nodes 1-15).
DeviceList pagilla_devices() {
  DeviceList d;
  d.drives = {DriveSpec{1, "base", "NSK Megatorque", 245.0, 245.0, 156400.0, {Encoder::kMotor}},
              DriveSpec{2, "elbow", "NSK Megatorque", 40.0, 40.0, 156400.0, {Encoder::kMotor}}};
  d.sensor = ForceSensorSpec{ForceSensorKind::kAtiNetCanOem, 0x01, false};
  return d;
}

// Uddin & Nasu five-bar (Table 2): two motors, rated 2.0 and 3.9 N·m,
// 102 400 counts/rev, nodes 1 and 2; the 3-axis force sensor (rated
// 19.62 N) read through a CiA 401 analogue input module at node 3, as in
// the paper's lab (its scaling is the controller's configuration).
DeviceList fivebar_devices() {
  DeviceList d;
  // Holding brakes: the arm hangs on its balancer in the vertical plane; a
  // drive walked to Operation enabled applies no torque before it (~14
  // SYNCs), so without a brake the balancer's excess lift or gravity moves
  // the arm away before the controller holds it (docs/fivebar_control.md).
  d.drives = {DriveSpec{1, "motor1", "CiA 402 drive", 2.0, 2.0, 102400.0, {Encoder::kMotor}, true},
              DriveSpec{2, "motor2", "CiA 402 drive", 3.9, 3.9, 102400.0, {Encoder::kMotor}, true}};
  d.sensor.kind = ForceSensorKind::kCia401AnalogInput;
  d.sensor.node_id = 3;
  return d;
}

// Barasuol et al.'s elastic-joint two-link arm (docs/elastic.md, "Plant"):
// two servo motors behind 100:1 harmonic drives (Table 1: "Reduction 100"),
// nodes 1 and 2. The paper prints no motor data; Table 1's rotor inertia
// (4.5e-4 kg·m²) is that of a ~1 kW servo motor. Rated 1.3 N·m and a 3×
// peak of 3.9 N·m (motor side; 130 / 390 N·m at the link): the arm's
// gravity load at full horizontal reach is 0.92 N·m at motor 1, the
// 40 N cutting force at 0.5 m 0.2 N·m. A 17-bit motor encoder (2^17
// counts per motor rev, 1.3e7 per link rev through the reduction), and a
// 20-bit load-side encoder on each link (TPDO3, 0x60E4 / 0x60E5).
// Holding brakes: the arm works in the vertical plane (gravity along −y)
// and would fall while a drive is walked to Operation enabled. The ATI
// board at base 0x01 as in the Pagilla cell (the paper's sensor is a
// wrist force sensor, unnamed).
DeviceList elastic2link_devices() {
  DeviceList d;
  constexpr double kRated_nm = 1.3, kPeak_nm = 3.9, kCounts = 131072.0, kReduction = 100.0;
  // Each joint also has a load-side encoder (20 bits per link revolution):
  // the controller measures q1 and q2 and so z = q2 − q1 (Hypothesis 2.2).
  const std::vector<Encoder> both{Encoder::kMotor, Encoder::kLoad};
  d.drives = {DriveSpec{1, "joint1", "CiA 402 servo drive", kRated_nm, kPeak_nm, kCounts, both, true, kReduction},
              DriveSpec{2, "joint2", "CiA 402 servo drive", kRated_nm, kPeak_nm, kCounts, both, true, kReduction}};
  d.sensor = ForceSensorSpec{ForceSensorKind::kAtiNetCanOem, 0x01, false};
  return d;
}

struct RobotEntry {
  const char* model;
  DeviceList (*devices)();
};

constexpr RobotEntry kRobots[] = {
    {"pagilla", &pagilla_devices},
    {"fivebar", &fivebar_devices},
    {"elastic2link", &elastic2link_devices},
};

}  // namespace

DeviceList robot_devices(std::string_view robot_model) {
  for (const auto& r : kRobots)
    if (robot_model == r.model) return r.devices();
  std::string known;
  for (const auto& m : known_robot_models()) known += (known.empty() ? "\"" : ", \"") + m + "\"";
  throw DeviceListError("robot.model: \"" + std::string(robot_model) + "\" is not a known robot (known: " + known + ")");
}

std::vector<std::string> known_robot_models() {
  std::vector<std::string> out;
  for (const auto& r : kRobots) out.emplace_back(r.model);
  return out;
}

}  // namespace hil::cell
