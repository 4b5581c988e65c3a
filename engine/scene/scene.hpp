#pragma once
// The scene: every physical and numerical parameter of a run, in the paper's units
// (lengths in d, time in sqrt(d/g), frequency in f_g = sqrt(g/d), mass in m_d, the mass of a grain
// of diameter d, which is Silbert et al.'s (2001) unit and the one that gives e = 0.88).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/box.hpp"

namespace vibrochute {

// An error in the scene: names the file (or "--set"), the key and the reason.
class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, const std::string& key, const std::string& reason);
  std::string file, key, reason;
};

struct Scene {
  std::int64_t seed = 1;
  Box box;
  struct Gravity {
    double angle = 26.0;     // theta, degrees from the -z axis towards +x ("fix gravity ... chute")
    double magnitude = 1.0;  // g
  } gravity;
  struct GrainSpec {
    std::int64_t count = 1000;
    double diameter = 1.0;                  // mean diameter d
    double polydispersity = 0.1;            // diameters uniform in d(1 +- p)
    double density = 1.909859317102744;     // 6/pi, so that a grain of diameter d has unit mass
    std::string initial_packing = "loose";  // loose | dense
    double loose_fraction = 0.22;           // phi_i of the loose random placement
    double dense_settle_time = 30.0;        // dense: settle under normal gravity at most this long
  } grains;
  struct ContactSpec {
    std::string normal = "hooke";        // hooke (Silbert L3) | hertz (H3, LAMMPS gran/hertz/history)
    std::string tangential = "history";  // history (spring with Coulomb cap) | none
    double kn = 2.0e5;
    double kt_over_kn = 2.0 / 7.0;
    double gamma_n = 50.0;
    double gamma_t = 0.0;
    double friction = 0.5;             // mu
    std::string base_mass = "frozen";  // frozen: m_eff = m_flowing (fix freeze) | pair: m_i m_j/(m_i+m_j)
  } contact;
  struct BaseSpec {
    std::string file;              // bumpy base HDF5 (from `vibrochute base`); empty: build it here
    std::int64_t seed = 1;         // the base's own seed, so cases share one base
    double diameter = 1.0;         // monodisperse base grains
    std::int64_t bed_count = 600;  // grains poured to make the bed the slab is cut from
    double slab_thickness = 2.0;   // t_b
    std::string keep = "whole";    // whole: grain lies wholly in the slab | centre: centre in slab
    double pour_dt = 1.0e-4;
    double rest_speed = 1.0e-2;  // at rest when every grain is slower than this (sqrt(g d))
    double max_pour_time = 200.0;
    // The base poured on a (L / tiles) x (W / tiles) box and repeated tiles x tiles times: a wide
    // chute on the paper's 10 d x 10 d base, without the holes a wider slab cut may have.
    std::int64_t tiles = 1;
  } base;
  struct VibrationSpec {
    double amplitude = 0.0;  // A, units of d
    double frequency = 0.0;  // f, units of f_g; omega = 2 pi f
  } vibration;
  struct RunSpec {
    double dt = 5.0e-5;
    double duration = 500.0;           // sqrt(d/g)
    double skin = 0.3;                 // Verlet skin, d
    double timeseries_interval = 0.1;  // sqrt(d/g)
    double snapshot_interval = 0.0;    // 0: no snapshots
    std::string progress = "auto";     // auto (when stderr is a terminal) | on | off | lines
    // off: slots keep the order the grains were made in | cells: renumbered in cell order at every
    // neighbour rebuild (big scenes: memory follows space). Another summation order, so other bits;
    // written into a scene's text only when set.
    std::string reorder = "off";
    // A finished run file whose final state the flowing grains start from (io/warm_start.hpp);
    // empty: the initial packing. Written into a scene's text only when set.
    std::string from;
    // Which program steps the grains (app/lammps_run.hpp): vibrochute (this engine, one core or
    // run --threads) | lammps (LAMMPS under MPI on run.ranks ranks, observed by this engine's code).
    // Written into a scene's text only when not the default.
    std::string engine = "vibrochute";
    std::int64_t ranks = 1;  // MPI ranks of engine = "lammps"
  } run;
  struct ApproachSpec {    // the coarse-dt approach (app/run_observers.cpp, issue 16)
    double dt = 0.0;       // 0: off; else the transient runs at this dt until the
                           // sampler's verdict, then run.dt from there to the end
    double settle = 50.0;  // time at run.dt between the switch and the first snapshot
    // wait: an accelerating verdict at the coarse dt does not end the approach (it goes on to a steady
    // verdict or the bound); final: it does, as without an approach. Why: README, The coarse-dt approach.
    std::string accelerating = "wait";
    bool on() const { return dt > 0.0; }
  } approach;
  struct FrameSpec {        // io/frames.hpp: trajectories for ParaView, OVITO, movies
    double interval = 0.0;  // sqrt(d/g) between frames; 0: no frames
    double start = 0.0;     // time of the first frame; frame k at start + k interval
  } frames;
  struct SamplingSpec {                 // depth profiles at steady state (paper Sec. II)
    std::int64_t snapshots = 4000;      // snapshots averaged
    std::int64_t interval_steps = 500;  // fixed base: steps between snapshots
    std::int64_t phases = 40;           // vibrated base: snapshots per cycle, at equal phases
    double bin_width = 0.5;             // bin thickness, d
    double z_top = 40.0;                // top of the highest bin, d (bins start at z = 0)
  } sampling;
  struct SteadySpec {                  // when sampling starts (observe/steady_state.hpp)
    std::string mode = "detect";       // detect | fixed | off
    double start_time = 20.0;          // fixed: sampling starts here; detect: earliest verdict
    double check_interval = 5.0;       // detect: time between verdicts
    double window = 50.0;              // detect: window w; the record tested is >= 2 w
    double stop_speed = 0.01;          // detect: stopped below this mean speed, sqrt(g d)
    double accel_threshold = 0.01;     // detect: accelerating above this dv/dt, g
    double accel_decay_time = 1000.0;  // detect: slopes decaying slower than this are acceleration
    double drift_tolerance = 0.01;     // detect: relative drift over the horizon still called steady
    double drift_horizon = 100.0;      // detect: least horizon of the drift (raised to the averaging window)
    std::string on_unsteady =
        "sample";  // stopping/accelerating verdict: sample anyway | stop the run | wait (until steady or the bound)
  } steady;

  struct GuardSpec {  // observe/guards.hpp: a breach stops the run with a clear message
    // d: ~3.5x the worst impact overlap of the paper's cases (0.07 d at A = 0.5 d, f = 5 f_g; `vibrochute check`)
    double max_overlap = 0.25;
    double max_speed = 200.0;   // sqrt(g d): ~10x the fastest base (A w at A = 0.5 d, f = 5 f_g is 15.7)
    double max_height = 1.0e4;  // d above z = 0: a grain higher than this has left the scene
    double min_height = -2.0;   // d: a flowing centre below this has fallen through the base
    // |ledger residual| / ledger scale (sim/energy_ledger.hpp), checked when the ledger is on. Measured
    // (worst of every check over 10 time units of the hard cases and the fixed base at 23 deg,
    // tests/physics/hard_cases_test.cpp): 5-7e-5 at the paper's dt, 1.2 % at 0.9x and 1.5 % at 1x the
    // stability bound (the largest dt a scene accepts: a margin of 6.8x), 4.9 % at 2x (2x); at 3x the
    // books are off by 21-27 % with no other guard tripping, and this one stops such a run.
    double max_energy_error = 0.1;
    // The rise of the kinetic energy (translational + rotational, flowing grains) between two checks,
    // in m_d g d per flowing grain: absolute, so that a layer at rest (K -> 0) never trips it on noise
    // and a factor of K is not needed. Measured, largest rise over guard.check_interval = 100 steps
    // (the base kicks the bottom layer every cycle; gravity alone adds ~0.01): 1.5-1.6 in the hard
    // cases (theta = 23 deg; A = 0.5 d, f = 5 f_g and A = 0.9 d, f = 2.5 f_g) over 100 time units at
    // the paper's dt, 2.2 at theta = 29 deg: a margin of 9x; at 0.9-2x the stability bound (100 steps
    // then span 14-31x the time) 5.3-6.1 (3.3x); a one-layer flow (N = 100) at the paper's dt 8.8
    // (2.3x). Velocities multiplied by 5 trip it wherever K > 0.83 m_d g d per grain.
    double max_energy_jump = 20.0;
    std::int64_t check_interval = 100;  // steps between checks
  } guard;

  bool vibrated() const { return vibration.amplitude > 0.0 && vibration.frequency > 0.0; }
  double omega() const;  // 2 pi f
  // The paper's two measures of the vibration (0 on a fixed base): S = (A omega)^2 / (g d), the base's
  // kinetic energy scale against a grain's potential one, and Gamma = A omega^2 / g, its peak acceleration.
  double S() const;
  double Gamma() const;
  // The mass of a grain of radius r at grains.density: every grain's, flowing or base, the base pour's
  // and the time-step advice's. One operation order (rho 4/3 pi r^3), so every mass has one set of bits.
  double grain_mass(double radius) const;
  // The time step of the run's first step: approach.dt when the coarse-dt approach is on.
  double start_dt() const { return approach.on() ? approach.dt : run.dt; }
};

// Loads a scene file, applies `key.path=value` overrides in order, validates. Throws SceneError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// Parses scene text (file is used in messages only).
Scene parse_scene(const std::string& text, const std::string& file, const std::vector<std::string>& overrides = {});
// The scene with one `key.path=value` assignment applied as --set applies it, not validated: a query
// (campaign/plan.hpp select_cases asks whether a case holds a value). Throws SceneError on an unknown key.
Scene with_override(const Scene& scene, const std::string& assignment);
// The fully resolved scene as TOML text: the run's provenance (and its checkpoint's match).
std::string to_toml(const Scene& scene);
// to_toml without the keys that never change a trajectory: the [guard] section (guards only stop a
// run) and run.progress (how a run reports itself). A campaign case's identity (campaign/plan.hpp):
// a guard key added or a threshold changed reruns no finished case. The [frames] section is left
// out while frames are off (frames.interval = 0), so the ids of scenes without frames are what they
// were; with frames on it is part of the identity, because the run file it names holds the frames
// (a frame-less run must not stand for a case that asks for them).
std::string identity_toml(const Scene& scene);
// Every key with its type, default and meaning, for `vibrochute keys`.
std::string describe_keys();
// Checks ranges and consistency; throws SceneError naming the key.
void validate(const Scene& scene, const std::string& file);

}  // namespace vibrochute
