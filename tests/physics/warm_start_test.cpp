// A warm start (io/warm_start.hpp, `vibrochute run --from`) continues its predecessor: on a fixed
// base a run of T followed by a warm start of T ends bit for bit where one run of 2T ends, because
// the springs, forces and neighbour list go over with the grains; from a vibrated predecessor the
// grains start as they ended (shifted onto the base at rest), springs included.
#include "io/warm_start.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "app/run.hpp"
#include "core/hdf5_file.hpp"

using namespace vibrochute;
namespace fs = std::filesystem;

namespace {

const std::string kDir = (fs::temp_directory_path() / ("vibrochute_warm_" + std::to_string(getpid()))).string();

Scene scene(std::vector<std::string> sets) {
  sets.insert(sets.begin(),
              {"grains.count=300", "base.file=" + kDir + "/base.h5", "steady.mode=off", "run.progress=off"});
  return load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
}

std::string run(const std::string& name, const std::vector<std::string>& sets) {
  const std::string out = kDir + "/" + name + ".h5";
  if (fs::exists(out)) return out;
  RunOptions o;
  o.out = out;
  o.command_line = "test";
  o.checkpoint_seconds = 0;
  run_scene(scene(sets), o);
  return out;
}

class WarmStartRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::create_directories(kDir);
    build_base_file(
        load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", {"base.bed_count=250", "run.progress=off"}),
        kDir + "/base.h5", "test");
  }
  static void TearDownTestSuite() { fs::remove_all(kDir); }
};

std::vector<double> tail_from(const std::vector<double>& v, std::size_t first) {
  return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first), v.end());
}

}  // namespace

// T = 1.5 (30 000 steps) from the dense start: a layer of ~300 contacts, sliding ones among them; a
// thin skin makes the neighbour list rebuild every ~50 steps on both sides of T.
namespace {
std::vector<std::string> dense(std::vector<std::string> sets) {
  sets.insert(sets.begin(), {"grains.initial_packing=dense", "run.skin=0.05"});
  return sets;
}
}  // namespace

TEST_F(WarmStartRun, FixedBaseContinuationIsBitIdenticalToOneUninterruptedRun) {
  const std::string straight = run("straight", dense({"run.duration=3.0"}));
  const std::string first = run("first", dense({"run.duration=1.5"}));
  const std::string warm = run("warm", dense({"run.duration=1.5", "run.from=" + first}));
  const auto a = H5File::open(straight), w = H5File::open(warm), p = H5File::open(first);
  EXPECT_EQ(w.read_string_attr("/", "from_start"), "exact");
  EXPECT_GT(p.read_ints("/final/contacts/ids").size(), 200u) << "the test needs open contacts";
  for (const char* d : {"/final/position", "/final/velocity", "/final/angular_velocity", "/final/force",
                        "/final/torque", "/final/contacts/spring", "/final/neighbor/x0", "/final/neighbor/z0"})
    EXPECT_TRUE(a.read_doubles(d) == w.read_doubles(d)) << d << " differs";
  EXPECT_TRUE(a.read_ints("/final/contacts/ids") == w.read_ints("/final/contacts/ids"));
  EXPECT_EQ(a.read_string_attr("/final", "digest"), w.read_string_attr("/final", "digest"));
  // Every row of the warm run's time series is the uninterrupted run's row T later.
  const auto ta = a.read_doubles("/timeseries/t");
  const std::size_t half = ta.size() / 2;
  ASSERT_EQ(w.read_doubles("/timeseries/t").size(), ta.size() - half);
  for (const char* d : {"/timeseries/mean_vx", "/timeseries/kinetic_energy", "/timeseries/rotational_energy",
                        "/timeseries/max_overlap", "/timeseries/elastic_energy"})
    EXPECT_TRUE(tail_from(a.read_doubles(d), half) == w.read_doubles(d)) << d << " differs";
  const auto builds_a = a.read_ints("/timeseries/neighbor_builds");
  const auto builds_w = w.read_ints("/timeseries/neighbor_builds");
  EXPECT_GT(builds_w.back(), 10) << "the continuation should rebuild its list";
  // The start's list (rebuilt from the stored reference) counts as the warm run's first build.
  EXPECT_EQ(builds_w.back() - builds_w.front(), builds_a.back() - builds_a[half]) << "rebuilt on another schedule";
  // Provenance names the predecessor; the identity holds the predecessor's.
  EXPECT_EQ(w.read_string_attr("/", "from"), first);
  EXPECT_EQ(w.read_string_attr("/", "from_identity"), p.read_string_attr("/", "identity"));
  EXPECT_EQ(w.read_string_attr("/", "from_digest"), p.read_string_attr("/final", "digest"));
  EXPECT_DOUBLE_EQ(w.read_double_attr("/", "from_time"), 1.5);
  EXPECT_EQ(w.read_string_attr("/", "identity"),
            run_identity(scene(dense({"run.duration=1.5", "run.from=" + first})), p.read_string_attr("/", "identity")));
}

// The comparison above can fail: the same warm start with the springs zeroed in the predecessor's
// file, or with its forces dropped (evaluated afresh), does not continue the trajectory bit for bit.
TEST_F(WarmStartRun, ContinuationWithoutSpringsOrStoredForcesDiffers) {
  const std::string straight = run("straight", dense({"run.duration=3.0"}));
  const std::string first = run("first", dense({"run.duration=1.5"}));
  const auto reference = H5File::open(straight).read_doubles("/final/position");
  const auto edited = [&](const std::string& name, const char* dataset, double factor) {
    const std::string copy = kDir + "/" + name + "_from.h5";
    fs::copy_file(first, copy, fs::copy_options::overwrite_existing);
    {
      auto f = H5File::open_rw(copy);
      std::vector<std::size_t> dims;
      auto v = f.read_doubles(dataset, &dims);
      for (double& x : v) x *= factor;
      f.remove(dataset);
      f.write(dataset, v, dims);
    }
    return run(name, dense({"run.duration=1.5", "run.from=" + copy}));
  };
  EXPECT_FALSE(H5File::open(edited("no_springs", "/final/contacts/spring", 0.0)).read_doubles("/final/position") ==
               reference);
  // Forces off by a rounding error (one part in 1e15) are enough to change the bits.
  EXPECT_FALSE(H5File::open(edited("rounded_forces", "/final/force", 1.0 + 1e-15)).read_doubles("/final/position") ==
               reference);
}

// From a vibrated predecessor onto a fixed base: the flowing grains start with its final velocities
// and spins, shifted down by its last base offset, with its springs: the elastic energy at t = 0 is
// the predecessor's last (a start without springs would lose their share); time starts at 0.
TEST_F(WarmStartRun, FromAVibratedRunTheGrainsStartAsTheyEnded) {
  const std::string vibrated =
      run("vibrated", {"run.duration=1.6", "vibration.amplitude=0.2", "vibration.frequency=2"});
  const std::string warm = run("warm_fixed", {"run.duration=0.5", "run.from=" + vibrated});
  const auto v = H5File::open(vibrated), w = H5File::open(warm);
  const double offset = v.read_double_attr("/final", "base_offset");
  EXPECT_GT(std::abs(offset), 0.05) << "the test needs a base away from its rest position";
  EXPECT_DOUBLE_EQ(w.read_double_attr("/", "from_base_offset"), offset);
  EXPECT_EQ(w.read_string_attr("/", "from_start").rfind("evaluated: ", 0), 0u);
  EXPECT_EQ(w.read_doubles("/timeseries/t").front(), 0.0);
  EXPECT_EQ(w.read_doubles("/timeseries/base_offset").front(), 0.0);
  EXPECT_EQ(w.read_doubles("/timeseries/mean_vx").front(), v.read_doubles("/timeseries/mean_vx").back());
  EXPECT_EQ(w.read_doubles("/timeseries/kinetic_energy").front(), v.read_doubles("/timeseries/kinetic_energy").back());
  EXPECT_EQ(w.read_doubles("/timeseries/rotational_energy").front(),
            v.read_doubles("/timeseries/rotational_energy").back());
  const double u_before = v.read_doubles("/timeseries/elastic_energy").back();
  const double u_after = w.read_doubles("/timeseries/elastic_energy").front();
  EXPECT_GT(u_before, 0.0);
  EXPECT_NEAR(u_after, u_before, 1e-9 * u_before);
  // Without the springs the start would hold only the normal part: the tolerance above is far tighter.
  const std::string copy = kDir + "/vibrated_no_springs.h5";
  fs::copy_file(vibrated, copy, fs::copy_options::overwrite_existing);
  {
    auto f = H5File::open_rw(copy);
    std::vector<std::size_t> dims;
    auto s = f.read_doubles("/final/contacts/spring", &dims);
    std::fill(s.begin(), s.end(), 0.0);
    f.remove("/final/contacts/spring");
    f.write("/final/contacts/spring", s, dims);
  }
  const double u_without = H5File::open(run("warm_no_springs", {"run.duration=0.5", "run.from=" + copy}))
                               .read_doubles("/timeseries/elastic_energy")
                               .front();
  EXPECT_LT(u_without, u_before - 1e-6 * u_before);
  // The vibrated successor of a vibrated run starts its own motion at phase 0.
  const auto next = H5File::open(run("warm_vibrated", {"run.duration=0.5", "vibration.amplitude=0.3",
                                                       "vibration.frequency=2", "run.from=" + vibrated}));
  EXPECT_EQ(next.read_doubles("/timeseries/base_offset").front(), 0.0);
  EXPECT_EQ(next.read_doubles("/timeseries/mean_vx").front(), v.read_doubles("/timeseries/mean_vx").back());
}
