#include "scene/scene.hpp"

#include <gtest/gtest.h>

#include "scene/time_step.hpp"

using namespace vibrochute;

TEST(Scene, PaperSceneLoadsWithPaperValues) {
  const Scene s = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml");
  EXPECT_EQ(s.grains.count, 1000);
  EXPECT_DOUBLE_EQ(s.contact.kn, 2e5);
  EXPECT_DOUBLE_EQ(s.contact.kn * s.contact.kt_over_kn, 2e5 * 2.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.run.dt, 5e-5);
  EXPECT_DOUBLE_EQ(s.gravity.angle, 26.0);
}

TEST(Scene, OverridesApplyInOrderAndRoundTrip) {
  const Scene s = parse_scene("", "t.toml",
                              {"gravity.angle=23", "vibration.amplitude=0.3", "vibration.frequency=3", "run.duration=5",
                               "grains.initial_packing=dense", "seed=7"});
  EXPECT_DOUBLE_EQ(s.gravity.angle, 23.0);
  EXPECT_DOUBLE_EQ(s.vibration.amplitude, 0.3);
  EXPECT_EQ(s.grains.initial_packing, "dense");
  EXPECT_EQ(s.seed, 7);
  // The resolved TOML reproduces the same scene exactly (it is the run's identity).
  const Scene again = parse_scene(to_toml(s), "resolved.toml");
  EXPECT_EQ(to_toml(again), to_toml(s));
  EXPECT_DOUBLE_EQ(again.contact.kt_over_kn, s.contact.kt_over_kn);
}

namespace {
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_scene(text, "bad.toml", sets);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scene, UnknownKeyIsNamed) {
  const auto e = error_of("[gravity]\nangel = 3\n");
  EXPECT_NE(e.find("bad.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("gravity.angel"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(Scene, WrongTypeIsNamed) {
  const auto e = error_of("[grains]\ncount = \"many\"\n");
  EXPECT_NE(e.find("grains.count"), std::string::npos) << e;
  EXPECT_NE(e.find("expected an integer"), std::string::npos) << e;
  const auto f = error_of("[run]\ndt = true\n");
  EXPECT_NE(f.find("run.dt"), std::string::npos) << f;
}

TEST(Scene, NegativeAndUnstableTimeStepsAreRefused) {
  const auto neg = error_of("[run]\ndt = -1e-5\n");
  EXPECT_NE(neg.find("run.dt"), std::string::npos) << neg;
  EXPECT_NE(neg.find("> 0"), std::string::npos) << neg;
  const auto big = error_of("[run]\ndt = 1e-3\n");
  EXPECT_NE(big.find("run.dt"), std::string::npos) << big;
  EXPECT_NE(big.find("stability bound"), std::string::npos) << big;
}

TEST(Scene, ImpossibleValuesAreRefused) {
  EXPECT_NE(error_of("[grains]\ncount = 0\n").find("grains.count"), std::string::npos);
  EXPECT_NE(error_of("[grains]\ninitial_packing = \"medium\"\n").find("grains.initial_packing"), std::string::npos);
  EXPECT_NE(error_of("[box]\nlength = 2.0\n").find("box.length"), std::string::npos);
  EXPECT_NE(error_of("[gravity]\nangle = 95.0\n").find("gravity.angle"), std::string::npos);
  EXPECT_NE(error_of("[grains]\nloose_fraction = 0.5\n").find("grains.loose_fraction"), std::string::npos);
}

TEST(Scene, HalfSpecifiedVibrationIsRefusedNamingBothKeys) {
  const auto a = error_of("[vibration]\namplitude = 0.5\n");
  EXPECT_NE(a.find("key 'vibration.amplitude'"), std::string::npos) << a;
  EXPECT_NE(a.find("vibration.frequency"), std::string::npos) << a;
  const auto f = error_of("", {"vibration.frequency=3"});
  EXPECT_NE(f.find("key 'vibration.frequency'"), std::string::npos) << f;
  EXPECT_NE(f.find("vibration.amplitude"), std::string::npos) << f;
  EXPECT_EQ(error_of("", {"vibration.amplitude=0.5", "vibration.frequency=3"}), "");
  EXPECT_EQ(error_of("", {"vibration.amplitude=0", "vibration.frequency=0"}), "");
}

TEST(Scene, MalformedTomlGivesLine) {
  const auto e = error_of("[run\ndt = 1\n");
  EXPECT_NE(e.find("malformed TOML at line 1"), std::string::npos) << e;
}

TEST(Scene, BadOverrideIsNamed) {
  EXPECT_NE(error_of("", {"gravity.tilt=3"}).find("--set: key 'gravity.tilt'"), std::string::npos);
  EXPECT_NE(error_of("", {"noequals"}).find("key.path=value"), std::string::npos);
  EXPECT_NE(error_of("", {"run.dt=fast"}).find("expected a number"), std::string::npos);
}

TEST(Scene, MissingFileIsNamed) {
  try {
    load_scene("/nonexistent/scene.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml: no such file"), std::string::npos) << e.what();
  }
}

TEST(TimeStep, PaperCollisionTimeAndRestitution) {
  Scene s;
  s.grains.polydispersity = 0;  // two grains of diameter d, unit mass: m_eff = 1/2
  const auto a = advise_time_step(s);
  const double w = std::sqrt(2e5 / 0.5 - 50.0 * 50.0 / 4);
  EXPECT_NEAR(a.collision_time, M_PI / w, 1e-15);
  EXPECT_NEAR(a.restitution, 0.883, 0.001);  // the paper's e = 0.88
  EXPECT_LT(s.run.dt, a.accuracy_limit);     // the paper's dt resolves a collision with ~100 steps
}
