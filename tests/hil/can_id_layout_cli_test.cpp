// A colliding CAN ID layout through the programs a user runs: `hil run`,
// `controller`, `plant`, `ft-emu` and `drive-emu` each exit non-zero naming
// the identifier, both of its users and the fix, before anything is sent
// (no bus log, no truth, no cycle log). No kernel CAN: the in-process bus.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "drivers/process/child_process.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kShort = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

fs::path temp_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("can_id_layout_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

hil::process::RunResult run(const std::string& program, std::vector<std::string> args) {
  args.insert(args.begin(), std::string(HIL_BIN_DIR) + "/" + program);
  return hil::process::run(args, std::chrono::seconds(20));
}

// short_following.toml with the ATI board at its factory base 0x20.
std::string factory_base_scenario(const fs::path& dir) {
  fs::create_directories(dir);
  const std::string text = hil::process::read_text(kShort);
  EXPECT_EQ(text.find("[devices]"), std::string::npos) << "the scenario grew a [devices] section: edit this test";
  const std::string path = (dir / "factory_base.toml").string();
  std::ofstream(path) << text << "\n[devices]\nsensor_base = 0x20\n";
  return path;
}

// The message of the ATI board at 0x20 in the Pagilla cell (drives 1, 2).
void expect_factory_base_refusal(const std::string& output) {
  EXPECT_NE(output.find("devices.sensor_base: CAN ID 0x201: READ_SG reply 2 of the ATI sensor (base 0x20, "
                        "devices.sensor_base) and RPDO1 of drive node 1 (joint 1 \"base\", devices.drive[1].node_id)"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("choose devices.sensor_base = 0x01"), std::string::npos) << output;
}

TEST(CanIdLayoutCli, HilRunRefusesTheAtiFactoryBaseBeforeThePlantStarts) {
  const auto out = temp_dir("hil_run");
  const auto r = run("hil", {"run", kShort, "--bus", "loopback", "--set", "devices.sensor_base=0x20", "--out",
                             out.string(), "--no-report"});
  EXPECT_EQ(r.status, 2) << r.output;
  expect_factory_base_refusal(r.output);
  for (const char* f : {"bus.log", "plant.log", "truth.csv", "controller.csv"})
    EXPECT_FALSE(fs::exists(out / f)) << f << " written: the run started";
}

TEST(CanIdLayoutCli, HilRunRefusesTheFivebarsAnalogModuleOnADrivesNode) {
  const std::string fivebar = std::string(HIL_SOURCE_DIR) + "/hil/scenarios/fivebar_simulation.toml";
  const auto out = temp_dir("fivebar");
  auto r = run("hil", {"run", fivebar, "--bus", "loopback", "--set", "devices.sensor_node_id=1", "--out",
                       out.string(), "--no-report"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("devices.sensor_node_id: node 1 is already used by devices.drive[1].node_id: the CiA 401 "
                          "analog module (the force sensor) and the drive (joint 1 \"motor1\")"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "bus.log"));
  // An ATI key on the CiA 401 cell is refused, not ignored.
  r = run("hil", {"run", fivebar, "--bus", "loopback", "--set", "devices.sensor_base=0x20", "--out", out.string(),
                  "--no-report"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("devices.sensor_base: is for sensor_kind = \"ati_netcanoem\""), std::string::npos)
      << r.output;
}

TEST(CanIdLayoutCli, TheControllerProgramRefusesACollidingConfigBeforeTheBus) {
  const auto dir = temp_dir("controller");
  const std::string config = factory_base_scenario(dir);
  for (const bool check : {true, false}) {
    std::vector<std::string> args = {"--can", "loopback:can_id_layout_cli", "--config", config, "--log",
                                     (dir / "controller.csv").string()};
    if (check) args.push_back("--check");
    const auto r = run("controller", args);
    EXPECT_EQ(r.status, 2) << r.output;
    expect_factory_base_refusal(r.output);
    EXPECT_FALSE(fs::exists(dir / "controller.csv"));
  }
}

#ifdef HIL_HAVE_PLANT
TEST(CanIdLayoutCli, ThePlantProgramRefusesACollidingConfigBeforeTheBus) {
  const auto dir = temp_dir("plant");
  const std::string config = factory_base_scenario(dir);
  for (const bool check : {true, false}) {
    std::vector<std::string> args = {"--can", "loopback:can_id_layout_cli", "--config", config, "--truth",
                                     (dir / "truth.csv").string()};
    if (check) args.push_back("--check");
    const auto r = run("plant", args);
    EXPECT_EQ(r.status, 2) << r.output;
    expect_factory_base_refusal(r.output);
    EXPECT_FALSE(fs::exists(dir / "truth.csv"));
  }
}
#endif

TEST(CanIdLayoutCli, FtEmuRefusesTheFactoryBaseNamingItsOptions) {
  const auto r = run("ft-emu", {"--can", "loopback:can_id_layout_cli", "--base", "0x20"});
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_FALSE(r.timed_out) << "ft-emu ran on the colliding base";
  EXPECT_NE(r.output.find("--base: CAN ID 0x201: READ_SG reply 2 of the ATI sensor (base 0x20, --base) and RPDO1 of "
                          "CANopen node 1 (--nodes)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("choose --base 0x01"), std::string::npos) << r.output;
}

TEST(CanIdLayoutCli, DriveEmuRefusesTheMastersNodeId) {
  const auto r = run("drive-emu", {"--can", "loopback:can_id_layout_cli", "--node-id", "127"});
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_FALSE(r.timed_out) << "drive-emu ran on the master's node ID";
  EXPECT_NE(r.output.find("--node-id: node 127 is already used by --master-node: the drive (this drive) and the "
                          "master would share every COB-ID of node 127"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("choose --node-id 1 (or --master-node 1)"), std::string::npos) << r.output;
}

}  // namespace
