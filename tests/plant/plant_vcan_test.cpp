// End to end over kernel SocketCAN (label vcan; run with tools/vcan-vm):
// build/bin/plant in its own process on $HIL_VCAN (default vcan0), a
// scripted master holding torques and reading back motion (TPDO1) and force
// (ATI READ_SG) through the real protocols; two runs give the same frames.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "drivers/can/bus_factory.hpp"
#include "drivers/process/child_process.hpp"
#include "scripted_master.hpp"

#ifndef PLANT_BIN
#error "PLANT_BIN must name build/bin/plant"
#endif

namespace hil::plant {
namespace {

using namespace hil::plant::testing;
namespace fs = std::filesystem;

std::string iface() {
  const char* e = std::getenv("HIL_VCAN");
  return e ? e : "vcan0";
}

class PlantProcess {
 public:
  PlantProcess(const std::string& config_text, const std::string& tag) {
    dir_ = fs::temp_directory_path() / ("plant_vcan_" + tag + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const std::string cfg = (dir_ / "s.toml").string();
    std::ofstream(cfg) << config_text;
    truth_ = (dir_ / "truth.csv").string();
    hil::process::ChildOptions o;
    o.inherit_output = true;  // the plant's log in the test's output
    child_ = std::make_unique<hil::process::ChildProcess>(
        "plant",
        std::vector<std::string>{PLANT_BIN, "--can", iface(), "--config", cfg, "--truth", truth_,
                                 "--log-level", "warn"},
        o);
  }
  /// SIGTERM (SIGKILL after 30 s); the exit status, or 128 + signal.
  int stop() { return child_->stop(SIGTERM, std::chrono::seconds(30)); }
  ~PlantProcess() {
    stop();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const std::string& truth() const { return truth_; }

 private:
  fs::path dir_;
  std::string truth_;
  std::unique_ptr<hil::process::ChildProcess> child_;
};

// Waits for both drives' boot-up messages (0x701, 0x702), up to 60 s (VM).
bool wait_boot(can::CanBus& bus) {
  bool b1 = false, b2 = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!(b1 && b2) && std::chrono::steady_clock::now() < deadline) {
    auto rf = bus.receive_frame(std::chrono::milliseconds(50));
    if (!rf) continue;
    b1 = b1 || rf->frame.id == 0x701;
    b2 = b2 || rf->frame.id == 0x702;
  }
  return b1 && b2;
}

constexpr const char* kQuiet = R"(
[robot]
viscous_friction_nm_s_per_rad = [0.0, 0.0]
coulomb_friction_nm = [0.0, 0.0]
[devices]
sensor_noise_n = 0.0
sensor_noise_nm = 0.0
)";

// The frames of a ScriptedMaster log ("id#b0.b1.\n" lines), grouped by
// COB-ID (hex text), each group in bus order.
std::map<std::string, std::vector<std::string>> frames_by_id(const std::string& log) {
  std::map<std::string, std::vector<std::string>> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    const auto hash = line.find('#');
    if (hash == std::string::npos) continue;
    out[line.substr(0, hash)].push_back(line.substr(hash + 1));
  }
  return out;
}

std::string hold_elbow_torque(int cycles, MasterReading* first, MasterReading* last) {
  auto bus = can::open_bus(iface());
  PlantProcess plant(kQuiet, "hold");
  EXPECT_TRUE(wait_boot(*bus)) << "no boot-up from the plant on " << iface();
  ScriptedMaster m(*bus, nullptr, std::chrono::milliseconds(5000));
  EXPECT_TRUE(m.set_sync_timeout_factor(0));
  m.enable();
  *first = m.cycle(0x0F, 0, 50);
  for (int k = 0; k < cycles; ++k) *last = m.cycle(0x0F, 0, 50);
  m.nmt_stop_all();
  EXPECT_EQ(plant.stop(), 0);
  return m.log();
}

TEST(PlantOverVcan, HeldTorqueMovesTheArmAndTwoRunsGiveTheSameFrames) {
  MasterReading r0, r, s0, s;
  const std::string a = hold_elbow_torque(25, &r0, &r);
  ASSERT_TRUE(r.have_tpdo[1]);
  EXPECT_EQ(r.statusword[1] & 0x6F, 0x27) << "drive 2 in Operation enabled";
  const double q2 = ik(0.20, 0.35)(1), c2 = std::cos(q2);
  Eigen::Matrix2d M;
  M << 3.25 + 0.4 * c2, 0.12 + 0.2 * c2, 0.12 + 0.2 * c2, 0.12;
  const double qdd2 = (M.inverse() * Eigen::Vector2d(0.0, 2.0))(1);
  const double t = 25 * 0.004 - 0.001;
  EXPECT_NEAR(counts_to_rad(r.position_counts[1] - r0.position_counts[1]), 0.5 * qdd2 * t * t,
              0.1 * 0.5 * qdd2 * t * t);
  const std::string b = hold_elbow_torque(25, &s0, &s);
  // Each COB-ID's frames, in order, must be the same. The interleaving of
  // different IDs is not compared: the statusword TPDO2 is event-driven with
  // an inhibit time (wall clock), so it may go out before or after the other
  // drive's TPDO1 of the same SYNC (seen in CI: 181 281 182 282 vs 181 182
  // 281 282).
  const auto a_by_id = frames_by_id(a), b_by_id = frames_by_id(b);
  EXPECT_EQ(a_by_id.size(), b_by_id.size());
  for (const auto& [id, frames] : a_by_id) {
    const auto it = b_by_id.find(id);
    ASSERT_NE(it, b_by_id.end()) << "COB-ID " << id << " only in the first run";
    EXPECT_EQ(frames, it->second) << "COB-ID " << id << ": payloads (no timestamps) differ between the runs";
  }
  EXPECT_GE(a_by_id.count("181") + a_by_id.count("182") + a_by_id.count("10"), 3u) << a;
}

TEST(PlantOverVcan, PressingTorqueReadsBackAsTheContactForce) {
  const Eigen::Vector2d q0 = ik(0.0, 0.545);  // touching the surface (r = 5 mm)
  const std::string text = "[robot]\nviscous_friction_nm_s_per_rad = [0.0, 0.0]\ncoulomb_friction_nm = [0.0, 0.0]\n"
                           "q0_rad = [" + std::to_string(q0(0)) + ", " + std::to_string(q0(1)) + "]\n"
                           "[devices]\nsensor_noise_n = 0.0\nsensor_noise_nm = 0.0\n[workpiece]\nfriction_mu = 0.0\n";
  auto bus = can::open_bus(iface());
  PlantProcess plant(text, "press");
  ASSERT_TRUE(wait_boot(*bus));
  ScriptedMaster m(*bus, nullptr, std::chrono::milliseconds(5000));
  EXPECT_TRUE(m.set_sync_timeout_factor(0));
  m.enable();
  const Eigen::Matrix2d J = jacobian(q0(0), q0(1));
  const Eigen::Vector2d tau = J.transpose() * Eigen::Vector2d(0.0, 20.0);
  const auto p1 = static_cast<std::int16_t>(std::lround(tau(0) / 245.0 * 1000.0));
  const auto p2 = static_cast<std::int16_t>(std::lround(tau(1) / 40.0 * 1000.0));
  MasterReading r;
  for (int k = 0; k < 150; ++k) r = m.cycle(0x0F, p1, p2);
  ASSERT_TRUE(r.have_sg);
  EXPECT_EQ(r.statusword[0] & 0x6F, 0x27) << "drive 1 in Operation enabled";
  const Eigen::Vector2d f_expected = -(J.transpose().inverse() * Eigen::Vector2d(p1 * 0.245, p2 * 0.040));
  const double a = counts_to_rad(r.position_counts[0]) + counts_to_rad(r.position_counts[1]);
  const auto w = wrench_from_gauges(r.gauges);
  EXPECT_NEAR(std::sin(a) * w(0) + std::cos(a) * w(1), f_expected.y(), 0.5);
  EXPECT_EQ(plant.stop(), 0);
  std::ifstream truth(plant.truth());
  std::string header;
  std::getline(truth, header);
  EXPECT_NE(header.find("contact_normal_force_n"), std::string::npos);
}

}  // namespace
}  // namespace hil::plant
