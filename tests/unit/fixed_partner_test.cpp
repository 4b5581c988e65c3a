// The fixed-base partner of a vibrated case (scene/fixed_partner.hpp): the same physics and
// preparation with the base at rest, however each run was driven and observed.
#include "scene/fixed_partner.hpp"

#include <gtest/gtest.h>

using namespace vibrochute;

namespace {
const std::string kPaper = VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml";

Scene paper(std::vector<std::string> sets) { return load_scene(kPaper, sets); }
}  // namespace

TEST(FixedPartner, AVibratedCasePairsWithItsSceneAtRestHoweverEachIsDrivenAndObserved) {
  const Scene fixed = paper({"approach.dt=0", "sampling.interval_steps=500"});
  const Scene vibrated =
      paper({"vibration.amplitude=0.5", "vibration.frequency=5", "approach.dt=2e-4", "sampling.z_top=80",
             "run.duration=3000", "steady.window=40", "seed=2", "run.skin=0.4", "frames.interval=1"});
  EXPECT_EQ(fixed_partner_identity(vibrated), fixed_partner_identity(fixed));
}

TEST(FixedPartner, AnyKeyOfThePhysicsOrThePreparationParts) {
  const Scene vibrated = paper({"vibration.amplitude=0.1", "vibration.frequency=3"});
  const std::string id = fixed_partner_identity(vibrated);
  // The keys the hand-listed partner once left out, and the ones it had.
  for (const char* key : {"run.dt=4e-5", "contact.kt_over_kn=0.3", "contact.gamma_t=1", "contact.base_mass=pair",
                          "base.seed=2", "base.slab_thickness=2.5", "gravity.angle=23", "grains.count=900",
                          "contact.friction=0.4", "grains.initial_packing=dense"}) {
    Scene other = vibrated;
    other = with_override(other, key);
    EXPECT_NE(fixed_partner_identity(other), id) << key;
  }
}
