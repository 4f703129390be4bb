// The arm description: defaults, validation messages, JSON round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "continuum/common/error.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {
namespace {

std::string errorOf(const ArmParameters& p) {
  try {
    ArmModel model(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmModel, DefaultsAreTheReferenceArm) {
  const ArmModel arm;
  EXPECT_EQ(arm.sectionLength(), 0.278);
  EXPECT_EQ(arm.actuatorOffset(), 0.013);
  EXPECT_EQ(arm.lengthLimit(), 0.02);
  EXPECT_EQ(arm.parameters().section_mass_kg, 0.1);
  EXPECT_NEAR(arm.totalLength(), 0.834, 1e-15);
}

TEST(ArmModel, RejectsInvalidValuesNamingTheField) {
  ArmParameters p;
  p.section_length_m = -1;
  EXPECT_NE(errorOf(p).find("section_length_m"), std::string::npos);
  p = ArmParameters{};
  p.actuator_offset_m = 0;
  EXPECT_NE(errorOf(p).find("actuator_offset_m"), std::string::npos);
  p = ArmParameters{};
  p.length_limit_m = NAN;
  EXPECT_NE(errorOf(p).find("length_limit_m"), std::string::npos);
  p = ArmParameters{};
  p.section_mass_kg = INFINITY;
  EXPECT_NE(errorOf(p).find("section_mass_kg"), std::string::npos);
  p = ArmParameters{};
  p.dynamics.quadrature_nodes = 0;
  EXPECT_NE(errorOf(p).find("quadrature_nodes"), std::string::npos);
  p = ArmParameters{};
  p.actuation.pressure_max_bar = -1;
  EXPECT_NE(errorOf(p).find("pressure_max_bar"), std::string::npos);
  p = ArmParameters{};
  p.actuation.slew_rate_bar_per_s = 0;
  EXPECT_NE(errorOf(p).find("slew_rate_bar_per_s"), std::string::npos);
  EXPECT_EQ(errorOf(ArmParameters{}), "");
}

std::string writeTemp(const std::string& text) {
  char name[] = "/tmp/continuum_arm_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  std::ofstream(name) << text;
  return name;
}

TEST(ArmModel, JsonRoundTripAndPartialFiles) {
  ArmParameters p;
  p.section_length_m = 0.3;
  p.dynamics.damping_Nspm = 6000;
  p.dynamics.gravity_mps2 = Vector3(0, 0, -9.81);
  p.actuation.gain_p_bar_per_m = 70;
  const std::string path = writeTemp(armParametersToJson(p));
  const ArmParameters back = loadArmParameters(path);
  EXPECT_EQ(back.section_length_m, 0.3);
  EXPECT_EQ(back.dynamics.damping_Nspm, 6000);
  EXPECT_EQ(back.dynamics.gravity_mps2.z(), -9.81);
  EXPECT_EQ(back.actuation.gain_p_bar_per_m, 70);
  std::remove(path.c_str());

  const std::string partial = writeTemp(R"({"length_limit_m": 0.015})");
  EXPECT_EQ(loadArmParameters(partial).length_limit_m, 0.015);
  EXPECT_EQ(loadArmParameters(partial).section_length_m, 0.278);
  std::remove(partial.c_str());
}

TEST(ArmModel, JsonCarriesTheDynamicsCalibrationFields) {
  ArmParameters p;
  p.dynamics.barrier_margin_m = 0.001;
  ASSERT_FALSE(p.actuation.holding_feedforward);  // off by default: the PI does the work
  ASSERT_FALSE(p.actuation.damping_feedforward);
  p.actuation.holding_feedforward = true;
  p.actuation.damping_feedforward = true;
  const std::string path = writeTemp(armParametersToJson(p));
  const ArmParameters back = loadArmParameters(path);
  EXPECT_EQ(back.dynamics.barrier_margin_m, 0.001);
  EXPECT_TRUE(back.actuation.holding_feedforward);
  EXPECT_TRUE(back.actuation.damping_feedforward);
  std::remove(path.c_str());
  for (const char* text : {R"({"actuation": {"holding_feedforward": 1}})",
                           R"({"dynamics": {"barrier_margin_m": -0.001}})"}) {
    const std::string bad = writeTemp(text);
    EXPECT_THROW(loadArmParameters(bad), InputError) << text;
    std::remove(bad.c_str());
  }
}

TEST(ArmModel, JsonErrorsAreInputErrors) {
  EXPECT_THROW(loadArmParameters("/nonexistent/arm.json"), InputError);
  for (const char* text :
       {"{", R"({"nonsense": 1})", R"({"section_length_m": "long"})", R"({"section_length_m": -2})",
        R"({"dynamics": {"gravity_mps2": [1]}})", "[1, 2]"}) {
    const std::string path = writeTemp(text);
    EXPECT_THROW(loadArmParameters(path), InputError) << text;
    std::remove(path.c_str());
  }
}

}  // namespace
}  // namespace continuum
