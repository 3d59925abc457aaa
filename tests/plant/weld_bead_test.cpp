// The weld bead of Table 2 / Fig. 4b as the cell's stock profile
// (process.bead = "barasuol", plant/weld_bead.hpp), and the cutting model
// (Eq. 18–21, 41–42) working it against the remaining height.
#include "plant/weld_bead.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "plant/material_profile.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_error.hpp"
#include "plant/process_model.hpp"

namespace hil::plant {
namespace {

const char* kBead = "[process]\nmodel = \"cutting\"\nbead = \"barasuol\"\n";

std::string error_of(const std::string& toml) {
  try {
    parse_plant_config(toml, "b.toml");
  } catch (const PlantConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(WeldBead, Table2BeadHasItsHeightLengthRippleWavelengthAndAmplitude) {
  const PlantConfig c = parse_plant_config(kBead, "b.toml");
  ASSERT_TRUE(c.process.bead.has_value());
  const auto& h = c.process.profile_m;
  const double ds = c.process.resolution_m;  // 0.5 mm
  ASSERT_EQ(h.size(), 500u);                   // 0.25 m
  EXPECT_DOUBLE_EQ(c.process.profile_x0_m, 0.15);
  auto x = [&](std::size_t i) { return 0.15 + (static_cast<double>(i) + 0.5) * ds; };
  // Height: the crests at 10 mm (the nearest cell centre is 0.25 mm off a crest).
  EXPECT_NEAR(*std::max_element(h.begin(), h.end()), 0.010, 0.05e-3);
  // Length: stock from x_E0 = 0.15 m to 0.40 m, none outside.
  const auto first = std::find_if(h.begin(), h.end(), [](double v) { return v > 0.0; }) - h.begin();
  const auto last = h.rend() - std::find_if(h.rbegin(), h.rend(), [](double v) { return v > 0.0; }) - 1;
  EXPECT_NEAR(x(static_cast<std::size_t>(first)), 0.15, ds);
  EXPECT_NEAR(x(static_cast<std::size_t>(last)), 0.40, ds);
  const MaterialProfile profile(c.process.profile_x0_m, ds, h);
  EXPECT_EQ(profile.height_at(0.149), 0.0);
  EXPECT_EQ(profile.height_at(0.401), 0.0);
  // Flank: the 10 mm trapezoid flank rises at H / F = 1 (2 mm at 2 mm in).
  EXPECT_NEAR(c.process.bead->height_at(0.152), 0.002, 1e-12);
  // Ripples on the plateau [0.16, 0.39]: crests 10 mm apart, 3 mm amplitude.
  std::vector<double> crests;
  double lo = 1.0, hi = 0.0;
  for (std::size_t i = 1; i + 1 < h.size(); ++i) {
    if (x(i) < 0.16 || x(i) > 0.39) continue;
    lo = std::min(lo, h[i]);
    hi = std::max(hi, h[i]);
    if (h[i] > h[i - 1] && h[i] >= h[i + 1]) crests.push_back(x(i));
  }
  ASSERT_GE(crests.size(), 20u);
  const double wavelength = (crests.back() - crests.front()) / static_cast<double>(crests.size() - 1);
  EXPECT_NEAR(wavelength, 0.010, 0.05e-3);
  EXPECT_NEAR((hi - lo) / 2.0, 0.003, 0.05e-3);
  EXPECT_NEAR(lo, 0.004, 0.05e-3) << "troughs at H − 2A";
  RecordProperty("wavelength_m", std::to_string(wavelength));
  RecordProperty("amplitude_m", std::to_string((hi - lo) / 2.0));
}

TEST(WeldBead, TheKeysOverrideTable2) {
  const PlantConfig c = parse_plant_config(std::string(kBead) +
                                               "bead_x0_m = -0.40\nbead_length_m = 0.1\nbead_height_m = 0.013\n"
                                               "bead_flank_m = 0.0\nripple_wavelength_m = 0.02\nripple_amplitude_m = 0.0\n"
                                               "resolution_m = 0.001\n",
                                           "b.toml");
  ASSERT_EQ(c.process.profile_m.size(), 100u);
  EXPECT_DOUBLE_EQ(c.process.profile_x0_m, -0.40);
  for (double v : c.process.profile_m) EXPECT_DOUBLE_EQ(v, 0.013);  // a flat rectangle
}

TEST(WeldBead, BadValuesAreRefusedNamingTheKey) {
  const std::string b = kBead;
  EXPECT_NE(error_of(b + "bead_length_m = 0.0\n").find("process.bead_length_m"), std::string::npos);
  EXPECT_NE(error_of(b + "bead_height_m = -0.01\n").find("process.bead_height_m"), std::string::npos);
  EXPECT_NE(error_of(b + "bead_height_m = 10.0\n").find("process.bead_height_m"), std::string::npos);
  EXPECT_NE(error_of(b + "bead_flank_m = 0.2\n").find("process.bead_flank_m"), std::string::npos);
  EXPECT_NE(error_of(b + "ripple_wavelength_m = 0.0\n").find("process.ripple_wavelength_m"), std::string::npos);
  EXPECT_NE(error_of(b + "ripple_amplitude_m = 0.006\n").find("process.ripple_amplitude_m"), std::string::npos);
  EXPECT_NE(error_of(b + "profile_m = [0.001, 0.002]\n").find("process.profile_m"), std::string::npos);
  EXPECT_NE(error_of(b + "allowance_m = 0.001\n").find("process.allowance_m"), std::string::npos);
  EXPECT_NE(error_of("[process]\nbead_height_m = 0.01\n").find("process.bead_height_m"), std::string::npos)
      << "a bead key without the bead";
  EXPECT_NE(error_of("[process]\nbead = \"round\"\n").find("process.bead"), std::string::npos);
  EXPECT_NE(error_of("[process]\nbead = \"barasuol\"\nmodel = \"grinding\"\nremoval = \"grinding_energy\"\n")
                .find("process.bead"),
            std::string::npos);
  WeldBead bad;
  bad.ripple_amplitude_m = -1.0;
  EXPECT_THROW(bad.validate(), PlantConfigError);
}

// Eq. 40–42: the tool's lowest point 1 mm above the plane (the remaining
// height ỹ of Table 3) cuts δ = 10 − 1 = 9 mm at a crest, and at 20 mm/s
// the cutting force is F_d = c_A δ v = 40 N, F_t = 34.6 N, F_n = 20 N. The
// pass leaves at most 1 mm anywhere.
TEST(WeldBead, TheCuttingModelCutsTheBeadDownToTheRemainingHeight) {
  const PlantConfig c = parse_plant_config(kBead, "b.toml");
  MaterialProfile profile(c.process.profile_x0_m, c.process.resolution_m, c.process.profile_m);
  const double r = 0.005, x = -0.001;  // penetration of the base plane: 1 mm above it
  const double crest = 0.15 + 0.10;     // x0 + 10 λ
  const double delta = profile.depth_of_cut(crest - r, x, r, 0.02);  // leading edge s + r on the crest
  EXPECT_NEAR(delta, 0.009, 0.05e-3);
  const ProcessForce f = process_force(c.process.params, 0.009, 0.02, 0.0);
  EXPECT_NEAR(std::hypot(f.tangential_n, f.normal_n), 40.0, 0.01);
  EXPECT_NEAR(f.tangential_n, 34.64, 0.01);
  EXPECT_NEAR(f.normal_n, 20.0, 0.01);
  // A trough: δ = 4 − 1 = 3 mm.
  EXPECT_NEAR(profile.depth_of_cut(crest + 0.005 - r, x, r, 0.02), 0.003, 0.05e-3);
  // One pass in 0.1 mm steps.
  for (double s = 0.14; s <= 0.41; s += 1e-4) profile.cut(s, x, r, true);
  const auto& left = profile.heights_m();
  EXPECT_LE(*std::max_element(left.begin(), left.end()), 0.001 + 1e-6);
  EXPECT_GE(*std::min_element(left.begin() + 10, left.end() - 10), 0.001 - 1e-6) << "the troughs are above 1 mm";
  EXPECT_LT(profile.depth_of_cut(crest - r, x, r, 0.02), 1e-6) << "nothing left to cut at the same height";
}

}  // namespace
}  // namespace hil::plant
