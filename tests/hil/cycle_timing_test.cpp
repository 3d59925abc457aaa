// The cycle split from controller.csv and plant.log (hil/runner/cycle_timing.hpp).
#include "hil/runner/cycle_timing.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace hil::runner;
namespace fs = std::filesystem;

namespace {

// A controller.csv with the timing columns only: three cycles 1 ms apart.
CsvTable three_cycles() {
  const fs::path p = fs::temp_directory_path() / ("cycle_timing_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(p) << "k,compute_us,cycle_us,overrun,wall_s\n"
                      "0,10,400,0,0.001000\n"
                      "1,20,500,0,0.002000\n"
                      "2,30,600,0,0.003000\n";
  CsvTable t = CsvTable::read(p.string());
  fs::remove(p);
  return t;
}

const std::string kPlantLog =
    "[21:00:00.000] [plant] [info] warmed up: 16 periods\n"
    "[21:00:05.000] [plant] [info] physics per period: mean 0.250 ms, max 1.000 ms (period ending t = 1.000 s), "
    "first 0.500 ms wall for 4.0 ms simulated (16.0x real time)\n";

}  // namespace

TEST(CycleTiming, ReadsThePlantsPhysicsPerPeriod) {
  EXPECT_DOUBLE_EQ(*plant_physics_per_period_s(kPlantLog), 0.25e-3);
  EXPECT_FALSE(plant_physics_per_period_s("no such line\n").has_value());
}

TEST(CycleTiming, SplitsTheCycleIntoLawPhysicsAndTheRest) {
  const CycleTiming t = cycle_timing(three_cycles(), kPlantLog);
  EXPECT_EQ(t.cycles, 3);
  EXPECT_NEAR(t.wall_per_cycle_us, 1000.0, 1e-6);  // (3 ms - 1 ms) / 2 steps
  EXPECT_NEAR(t.law_per_cycle_us, 20.0, 1e-9);
  EXPECT_NEAR(t.sync_to_rpdo_us, 500.0, 1e-9);
  EXPECT_NEAR(t.plant_physics_per_cycle_us, 250.0, 1e-9);
  EXPECT_NEAR(t.communication_per_cycle_us(), 1000.0 - 20.0 - 250.0, 1e-6);
}

TEST(CycleTiming, WithoutThePlantsLineTheCommunicationIsUnknown) {
  const CycleTiming t = cycle_timing(three_cycles(), "");
  EXPECT_TRUE(std::isnan(t.communication_per_cycle_us()));
  EXPECT_NE(cycle_timing_json(t).find("\"communication_per_cycle_us\": null"), std::string::npos);
}

TEST(CycleTiming, IsAddedAsTheSummarysLastMember) {
  const CycleTiming t = cycle_timing(three_cycles(), kPlantLog);
  const std::string json = with_cycle_timing("{\n  \"wall_s\": 2.5,\n  \"sim_s\": 6.1\n}\n", t);
  EXPECT_EQ(json.rfind("{\n  \"wall_s\": 2.5,\n  \"sim_s\": 6.1,\n  \"cycle_timing\": {\"cycles_timed\": 3, ", 0), 0u)
      << json;
  EXPECT_EQ(json.substr(json.size() - 4), "}\n}\n") << json;
  EXPECT_NE(json.find("\"plant_physics_per_cycle_us\": 250"), std::string::npos) << json;
  EXPECT_THROW(with_cycle_timing("not json", t), std::runtime_error);
}
