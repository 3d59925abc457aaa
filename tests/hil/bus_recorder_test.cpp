// The bus recorder on an in-process bus (hil/lib/bus_recorder.hpp): every
// frame in the log and in the frames, in order, drained by stop().
#include "hil/lib/bus_recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "drivers/can/loopback_bus.hpp"

using namespace hil::runner;
namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path log_path(const char* name) {
  return fs::temp_directory_path() / (std::string(name) + "_" + std::to_string(::getpid()) + ".log");
}

}  // namespace

TEST(BusRecorder, RecordsEveryFrameInOrderAndCountsSyncsAndBootUps) {
  auto net = hil::can::LoopbackNetwork::create("rec");
  auto sender = net->endpoint();
  const fs::path log = log_path("bus_recorder_order");
  BusRecorder recorder(net->endpoint(), "rec", log.string());
  sender->send(hil::can::CanFrame::classic(0x701, {0x00}));  // boot-up of node 1
  sender->send(hil::can::CanFrame::classic(0x702, {0x00}));  // and node 2
  for (int k = 0; k < 500; ++k) {
    sender->send(hil::can::CanFrame::classic(0x080, {}));
    sender->send(hil::can::CanFrame::classic(0x181, {static_cast<std::uint8_t>(k), 0, 0, 0, 0, 0, 0, 0}));
  }
  recorder.stop();  // drains what was sent before it
  EXPECT_EQ(recorder.frame_count(), 1002u);
  EXPECT_EQ(recorder.sync_count(), 500u);
  EXPECT_EQ(recorder.boot_ups(), 2u);
  EXPECT_EQ(recorder.dropped_frames(), 0u);
  const auto frames = recorder.take_frames();
  ASSERT_EQ(frames.size(), 1002u);
  EXPECT_EQ(frames[0].id, 0x701u);
  EXPECT_EQ(frames[1001].id, 0x181u);
  EXPECT_EQ(frames[1001].data[0], 499 % 256);
  EXPECT_TRUE(recorder.take_frames().empty()) << "take_frames() moves them out";
  const std::string text = read_file(log);
  EXPECT_NE(text.find(") rec 701#00\n"), std::string::npos) << text.substr(0, 200);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1002);
  fs::remove(log);
}

TEST(BusRecorder, AnUnwritableLogIsRefusedNamingThePath) {
  auto net = hil::can::LoopbackNetwork::create("rec");
  try {
    BusRecorder recorder(net->endpoint(), "rec", "/nonexistent-dir/bus.log");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/bus.log"), std::string::npos) << e.what();
  }
}
