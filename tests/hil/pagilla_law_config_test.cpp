// The Pagilla law's scenario reader (hil/controller/pagilla_law_config.cpp):
// the defaults that make the runs the paper's experiments, and the keys
// that select what goes beyond them.
#include "hil/controller/pagilla_law_config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "hil/controller/controller_config.hpp"

namespace hil::controller {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_pagilla_" + name);
  std::ofstream(p) << text;
  return p.string();
}

hil::control::ControllerConfig law_of(const std::string& name, const std::string& text) {
  return load_controller_config(write(name, text)).pagilla.controller;
}

std::string error_of(const std::string& text) {
  try {
    load_controller_config(write("bad.toml", text));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// Sec. 6: "A constant coefficient of grinding friction has been used in the
// experiments": the controller's ξ̂ is the scenario's ξ, and it stays.
TEST(PagillaLawConfig, TheGrindingCoefficientIsTheScenariosConstantByDefault) {
  const auto c = law_of("xi_known.toml", "[process]\nmodel = \"grinding\"\nxi = 1.5\n");
  EXPECT_DOUBLE_EQ(c.constrained.xi_hat_0, 1.5);
  EXPECT_FALSE(c.constrained.adapt_xi);
  const auto none = law_of("xi_none.toml", "");
  EXPECT_DOUBLE_EQ(none.constrained.xi_hat_0, 0.0);
  EXPECT_FALSE(none.constrained.adapt_xi);
}

// Our on-line estimation (beyond the paper) is an option that starts where
// controller.xi_hat0 says, whatever the process's ξ.
TEST(PagillaLawConfig, AdaptingXiIsAnOptionFromItsOwnStart) {
  const auto c = law_of("xi_adapt.toml",
                        "[process]\nmodel = \"grinding\"\nxi = -0.8\n[controller]\nadapt_xi = true\nxi_hat0 = 0.0\n");
  EXPECT_DOUBLE_EQ(c.constrained.xi_hat_0, 0.0);
  EXPECT_TRUE(c.constrained.adapt_xi);
}

// Eq. 23 as printed (rate Γ⁻ᵀ) unless the scenario asks for Γ as the rate;
// the task alone unless it asks for free-motion laps before it.
TEST(PagillaLawConfig, PrintedEq23AndNoLapsByDefault) {
  const auto d = law_of("eq23_default.toml", "");
  EXPECT_FALSE(d.free_motion.Gamma_is_rate);
  EXPECT_EQ(d.free_motion_laps, 0);
  const auto c = law_of("eq23_rate.toml", "[controller]\ngamma_is_rate = true\n[trajectory]\nfree_motion_laps = 3\n");
  EXPECT_TRUE(c.free_motion.Gamma_is_rate);
  EXPECT_EQ(c.free_motion_laps, 3);
  const auto e = error_of("[trajectory]\nfree_motion_laps = -1\n");
  EXPECT_NE(e.find("trajectory.free_motion_laps: must be in [0, 100]"), std::string::npos) << e;
}

// The desired-force ramp is the strategy's unless the scenario sets it.
TEST(PagillaLawConfig, DirectSwitchingStepsToTheDesiredForceUnlessARampIsSet) {
  EXPECT_DOUBLE_EQ(law_of("ramp_d.toml", "[controller]\nlaw = \"direct\"\n").f_nd_ramp_s_for_strategy(), 0.0);
  EXPECT_DOUBLE_EQ(law_of("ramp_t.toml", "[controller]\nlaw = \"transition\"\n").f_nd_ramp_s_for_strategy(), 0.3);
  EXPECT_DOUBLE_EQ(
      law_of("ramp_set.toml", "[controller]\nlaw = \"direct\"\nf_nd_ramp_s = 0.2\n").f_nd_ramp_s_for_strategy(), 0.2);
  const auto e = error_of("[controller]\nf_nd_ramp_s = -0.1\n");
  EXPECT_NE(e.find("controller.f_nd_ramp_s: must be >= 0"), std::string::npos) << e;
}

TEST(PagillaLawConfig, AGrindingProcessWithoutItsCoefficientIsRefusedNamingTheKey) {
  const auto e = error_of("[process]\nmodel = \"grinding\"\n");
  EXPECT_NE(e.find("process.xi: give the grinding coefficient"), std::string::npos) << e;
  EXPECT_EQ(error_of("[process]\nmodel = \"grinding\"\n[controller]\nxi_hat0 = -0.8\n"), "");
}

}  // namespace
}  // namespace hil::controller
