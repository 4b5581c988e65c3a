// Frames (io/frames.hpp, issue 22): a run with frames follows the same trajectory bit for bit as one
// without; the frames hold every grain at the scheduled steps; a recorder resumed from a checkpoint,
// after segments were written past it, writes the same frames as one never interrupted.
#include "io/frames.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "app/make_simulation.hpp"
#include "app/run.hpp"
#include "core/hdf5_file.hpp"
#include "io/checkpoint.hpp"
#include "paper_runs.hpp"
#include "scene/scene.hpp"
#include "setup/initial_packing.hpp"

using namespace vibrochute;
namespace fs = std::filesystem;

namespace {

const std::string kTmp = (fs::temp_directory_path() / ("vibrochute_frames_" + std::to_string(getpid()))).string();

// A small vibrated flow (A = 0.3 d, f = 3 f_g: the base moves), one time unit, frames every 0.05.
std::vector<std::string> small_flow(const std::string& frames_interval, const std::string& frames_start = "0",
                                    const std::string& duration = "1") {
  return {"box.length=5",
          "box.width=5",
          "grains.count=250",
          "base.bed_count=150",
          "vibration.amplitude=0.3",
          "vibration.frequency=3",
          "run.duration=" + duration,
          "steady.mode=off",
          "run.progress=off",
          "frames.interval=" + frames_interval,
          "frames.start=" + frames_start};
}

std::string run_small(const std::string& name, const std::vector<std::string>& sets) {
  fs::create_directories(kTmp);
  std::vector<std::string> all = sets;
  const Scene base = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
  const std::string base_file = kTmp + "/base.h5";
  if (!fs::exists(base_file))
    write_base_file(base_file, vibrochute::testing::paper_base(base), base, Provenance{"test", "base"});
  all.push_back("base.file=" + base_file);
  const std::string out = kTmp + "/" + name + ".h5";
  run_scene(load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", all), RunOptions{out, "test"});
  return out;
}

class Frames : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { fs::remove_all(kTmp); }
};

}  // namespace

TEST_F(Frames, NeverChangeATrajectory) {
  // Eight time units: the loose grains land (t ~ 5) on the vibrating base and flow.
  const auto off = H5File::open(run_small("off", small_flow("0", "0", "8")));
  const auto on = H5File::open(run_small("on", small_flow("0.05", "0", "8")));
  EXPECT_EQ(on.read_int_attr("/frames", "count"), 161);
  EXPECT_GT(on.read_doubles("/timeseries/max_overlap").back(), 0.0) << "the grains touch by the end";
  EXPECT_FALSE(off.exists("/frames")) << "frames off writes no /frames";
  ASSERT_TRUE(on.exists("/frames"));
  for (const char* d : {"/final/position", "/final/velocity", "/final/angular_velocity", "/timeseries/t",
                        "/timeseries/mean_vx", "/timeseries/kinetic_energy", "/timeseries/max_overlap",
                        "/timeseries/work_base", "/timeseries/ledger_residual"})
    EXPECT_TRUE(off.read_doubles(d) == on.read_doubles(d)) << d << " differs with frames on";
  EXPECT_TRUE(off.read_ints("/timeseries/neighbor_builds") == on.read_ints("/timeseries/neighbor_builds"));
}

TEST_F(Frames, HoldEveryGrainAtTheScheduledSteps) {
  const std::string path = run_small("scheduled", small_flow("0.05", "0.25"));
  const auto f = H5File::open(path);
  const FrameReader r(path);
  const double dt = 5e-5;
  // Frames at t = 0.25, 0.30, ..., 1.00: 16, the last at the run's last step.
  ASSERT_EQ(r.count(), 16u);
  for (std::size_t k = 0; k < r.count(); ++k) {
    EXPECT_EQ(r.step[k], std::llround((0.25 + 0.05 * static_cast<double>(k)) / dt)) << k;
    EXPECT_EQ(r.t[k], static_cast<double>(r.step[k]) * dt) << k;
    EXPECT_NEAR(r.base_offset[k], 0.3 * std::sin(2 * M_PI * 3 * r.t[k]), 1e-15) << k;
  }
  EXPECT_EQ(r.step.back(), f.read_int_attr("/final", "step"));
  const auto final_position = f.read_doubles("/final/position");
  const auto final_velocity = f.read_doubles("/final/velocity");
  const auto final_spin = f.read_doubles("/final/angular_velocity");
  ASSERT_EQ(r.n_flowing, 250u);
  ASSERT_EQ(r.flowing_radius, f.read_doubles("/final/radius"));
  ASSERT_EQ(r.flowing_id, f.read_ints("/final/id"));
  const Frame last = r.read(r.count() - 1);
  for (std::size_t i = 0; i < r.n_flowing; ++i) {
    EXPECT_EQ(last.flowing_position[3 * i], r.box.wrap_x(final_position[3 * i])) << i;
    EXPECT_EQ(last.flowing_position[3 * i + 1], r.box.wrap_y(final_position[3 * i + 1])) << i;
    EXPECT_EQ(last.flowing_position[3 * i + 2], final_position[3 * i + 2]) << i;
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(last.flowing_velocity[3 * i + c], final_velocity[3 * i + c]) << i;
      EXPECT_EQ(last.flowing_spin[3 * i + c], final_spin[3 * i + c]) << i;
    }
  }
  // The base, its own set: at rest plus the base offset of the frame, moving at A omega cos(omega t).
  const auto rest = f.read_doubles("/base/position");
  ASSERT_EQ(r.n_base * 3, rest.size());
  for (std::size_t k : {std::size_t{0}, r.count() / 2}) {
    const Frame fr = r.read(k);
    const double w = 2 * M_PI * 3;
    for (std::size_t b = 0; b < r.n_base; ++b) {
      EXPECT_NEAR(fr.base_position[3 * b + 2], rest[3 * b + 2] + fr.base_offset, 1e-12) << b;
      EXPECT_NEAR(fr.base_velocity[3 * b + 2], 0.3 * w * std::cos(w * fr.t), 1e-12) << b;
    }
  }
  // Positions in the periodic cell.
  for (std::size_t k = 0; k < r.count(); ++k) {
    const Frame fr = r.read(k);
    for (std::size_t i = 0; i < r.n_flowing; ++i) {
      EXPECT_GE(fr.flowing_position[3 * i], 0.0);
      EXPECT_LT(fr.flowing_position[3 * i], r.box.length);
      EXPECT_GE(fr.flowing_position[3 * i + 1], 0.0);
      EXPECT_LT(fr.flowing_position[3 * i + 1], r.box.width);
    }
  }
}

// The recorder across a checkpoint, in-process so that the segment boundaries are chosen: run B
// checkpoints at frame 7, goes on writing segments (one frame each) to frame 12 and dies; run C
// resumes from the checkpoint, checkpoints again at other frames (so its segments start elsewhere
// than B's stale ones), and must write exactly the frames of run A, never interrupted.
TEST_F(Frames, ResumedRecorderWritesTheSameFrames) {
  fs::create_directories(kTmp);
  auto sets = small_flow("0.02");
  const Scene probe = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
  const BumpyBase base = vibrochute::testing::paper_base(probe);
  const Scene scene = probe;
  const std::int64_t total = std::llround(scene.run.duration / scene.run.dt);
  auto fresh = [&] {
    auto sim = std::make_unique<Simulation>(make_simulation(scene, base));
    return sim;
  };
  const std::size_t one_frame = 8 * (3 * 3 * 250 + 2 * 3 * base.size());
  auto finish = [&](FrameRecorder& rec, Simulation& sim, const std::string& out) {
    auto f = H5File::create(out);
    rec.write(f, sim.grains());
  };
  // A: straight through.
  {
    auto sim = fresh();
    FrameRecorder rec(scene, kTmp + "/a.h5", one_frame);
    rec.start();
    sim->setup();
    rec.after_step(*sim);
    while (sim->steps() < total) {
      sim->step();
      rec.after_step(*sim);
    }
    finish(rec, *sim, kTmp + "/a.h5");
  }
  const std::string out = kTmp + "/c.h5", checkpoint = kTmp + "/c.checkpoint";
  // B: checkpoint once 7 frames are taken, then die after frame 12.
  {
    auto sim = fresh();
    FrameRecorder rec(scene, out, one_frame);
    rec.start();
    sim->setup();
    rec.after_step(*sim);
    bool saved = false;
    while (rec.count() < 13) {
      sim->step();
      rec.after_step(*sim);
      if (!saved && rec.count() == 7) {
        auto f = H5File::create(checkpoint);
        write_simulation_state(f, "/state", *sim);
        rec.save(f, "/frames");
        saved = true;
      }
    }
    ASSERT_TRUE(fs::exists(out + ".frames/segment-0000000011.h5")) << "B wrote segments past its checkpoint";
  }
  // C: resume, checkpoint at frames 9 and 20 (committing 7-8 and 9-19 in two segments).
  {
    auto sim = fresh();
    FrameRecorder rec(scene, out, 1u << 30);
    {
      const auto f = H5File::open(checkpoint);
      read_simulation_state(f, "/state", *sim);
      rec.load(f, "/frames");
    }
    EXPECT_EQ(rec.count(), 7u);
    std::size_t next_save = 9;
    while (sim->steps() < total) {
      sim->step();
      rec.after_step(*sim);
      if (rec.count() == next_save) {
        auto f = H5File::create(checkpoint);
        write_simulation_state(f, "/state", *sim);
        rec.save(f, "/frames");
        next_save = next_save == 9 ? 20 : 0;
      }
    }
    finish(rec, *sim, out);
    rec.remove_segments();
    EXPECT_FALSE(fs::exists(out + ".frames"));
  }
  const auto a = H5File::open(kTmp + "/a.h5"), c = H5File::open(out);
  EXPECT_EQ(a.read_int_attr("/frames", "count"), 51);
  EXPECT_EQ(a.read_int_attr("/frames", "count"), c.read_int_attr("/frames", "count"));
  for (const char* d : {"/frames/t", "/frames/base_offset", "/frames/flowing/position", "/frames/flowing/velocity",
                        "/frames/flowing/angular_velocity", "/frames/base/position", "/frames/base/velocity"})
    EXPECT_TRUE(a.read_doubles(d) == c.read_doubles(d)) << d << " differs after the resume";
  EXPECT_TRUE(a.read_ints("/frames/step") == c.read_ints("/frames/step"));
}

TEST_F(Frames, AMissingSegmentIsAClearError) {
  fs::create_directories(kTmp);
  const Scene scene = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", small_flow("0.05"));
  const std::string out = kTmp + "/missing.h5";
  FrameRecorder rec(scene, out);
  {
    auto f = H5File::create(out + ".checkpoint");
    f.group("/frames");
    f.attr("/frames", "committed", std::int64_t{5});
    f.attr("/frames", "n_flowing", std::int64_t{250});
    f.attr("/frames", "n_base", std::int64_t{30});
  }
  try {
    rec.load(H5File::open(out + ".checkpoint"), "/frames");
    FAIL() << "a checkpoint counting frames no segment holds was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cover 0 of the 5 frames"), std::string::npos) << e.what();
  }
}
