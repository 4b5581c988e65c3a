#pragma once
// Frames (issue 22): the whole state every frames.interval, for ParaView (io/xdmf.hpp), OVITO and
// LAMMPS (io/frame_export.hpp) and movies. A frame holds the time, the step and the base offset,
// every flowing grain's position (wrapped into the periodic cell), velocity and angular velocity,
// and every base grain's position and velocity; radii and ids are stored once (slots are never
// re-sorted, core/grains.hpp). Layout: docs/hdf5-layout.md, `/frames`.
//
// The recorder only reads the grains, so frames never change a trajectory. Frame k is taken at the
// step nearest start + k interval (absolute targets, so a phase-locked interval does not drift).
// Frames stream to segment files OUT.frames/segment-<first frame>.h5 (written .partial, renamed),
// whenever the buffer passes kSegmentBytes and at every checkpoint, so memory stays bounded and a
// checkpoint covers exactly the frames committed before it: a resumed run drops the segments written
// after its checkpoint and takes those frames again, bit for bit. At the end, write() gathers every
// frame into /frames of the run file (chunked one frame a chunk, shuffled and deflated).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/grains.hpp"
#include "core/hdf5_file.hpp"
#include "core/step_clock.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

class FrameRecorder {
 public:
  static constexpr std::size_t kSegmentBytes = 32u << 20;

  // Off when scene.frames.interval is 0. Segments live in `run_file` + ".frames"; a segment is
  // written once the buffer holds `segment_bytes` (tests make it small).
  FrameRecorder(const Scene& scene, const std::string& run_file, std::size_t segment_bytes = kSegmentBytes);
  bool on() const { return interval_ > 0; }
  std::int64_t next_step() const { return next_step_; }  // of the next frame (max when none is due)
  // One comparison on the steps between frames (and on every step when off).
  void after_step(const Simulation& sim) {
    if (sim.steps() >= next_step_) record(sim);
  }
  std::size_t count() const { return committed_ + t_.size(); }
  // The run's time step changed (core/step_clock.hpp): frames keep their times, not their steps.
  void set_clock(const StepClock& clock);

  // A fresh run: segments of an earlier attempt are removed.
  void start();
  // Checkpoints: save commits the buffer to a segment and stores the count; load drops the segments
  // written after that checkpoint.
  void save(H5File& checkpoint, const std::string& group);
  void load(const H5File& checkpoint, const std::string& group);
  // /frames of the run file (`g` gives radii and ids). Nothing when off.
  void write(H5File& run, const Grains& g);
  // After the run file is complete: the segments go.
  void remove_segments() const;

 private:
  void record(const Simulation& sim);
  void commit();
  std::int64_t step_of(std::size_t k) const;
  std::string segment_path(std::size_t first) const;
  std::vector<std::size_t> segment_starts() const;

  double interval_, start_time_;
  StepClock clock_;
  Box box_;
  double amplitude_, frequency_, gravity_angle_;
  std::string dir_;
  std::size_t segment_bytes_;
  std::int64_t next_step_ = std::numeric_limits<std::int64_t>::max();
  std::size_t committed_ = 0;  // frames in segments
  std::size_t n_flowing_ = 0, n_base_ = 0;
  // The buffer: frames [committed_, count()).
  std::vector<double> t_, offset_, flowing_position_, flowing_velocity_, flowing_spin_, base_position_, base_velocity_;
  std::vector<std::int64_t> step_;
};

// /frames of a run file, read one frame at a time (export-frames, movies, tests).
struct Frame {
  double t = 0, base_offset = 0;
  std::int64_t step = 0;
  std::vector<double> flowing_position, flowing_velocity, flowing_spin;  // n_flowing x 3
  std::vector<double> base_position, base_velocity;                      // n_base x 3
};

class FrameReader {
 public:
  // Throws SceneError (file, frames.interval) when the run holds no frames.
  explicit FrameReader(const std::string& run_file);
  std::size_t count() const { return t.size(); }
  Frame read(std::size_t k) const;

  std::string path;
  Box box;
  double interval = 0, start = 0, amplitude = 0, frequency = 0, gravity_angle = 0;
  std::size_t n_flowing = 0, n_base = 0;
  std::vector<double> t, base_offset, flowing_radius, base_radius;
  std::vector<std::int64_t> step, flowing_id, base_id;

 private:
  H5File file_;
};

}  // namespace vibrochute
