#include "io/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "contact/contact_laws.hpp"
#include "io/version.hpp"

namespace vibrochute {
namespace {

// 17 significant digits: every double survives the text round trip (LAMMPS parses with strtod).
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::ofstream open_for_writing(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  return out;
}

void check_written(std::ofstream& out, const std::string& path) {
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

// LAMMPS atom IDs are positive: engine id k becomes LAMMPS ID k + 1.
std::int64_t lammps_id(const Grains& g, std::size_t k) { return g.id[k] + 1; }

enum class Dialect { lammps, liggghts };

struct ScriptContext {
  const Grains& g;
  const Physics& p;
  std::int64_t step;
  std::string header;
  bool phase_zero;
};

// One `fix property/global NAME peratomtypepair 2 v v v v`: LIGGGHTS's material constants, the same
// for every pair of the two atom types (flowing-flowing and flowing-base contacts).
std::string liggghts_property(const std::string& name, double v) {
  return "fix m_" + name + " all property/global " + name + " peratomtypepair 2 " + num(v) + " " + num(v) + " " +
         num(v) + " " + num(v) + "\n";
}

// The engine's rule: rebuild when a grain has moved more than skin/2; base-base pairs never exist.
std::string neighbor_lines(const Physics& p) {
  return "neighbor " + num(p.skin) + " bin\nneigh_modify delay 0 every 1 check yes exclude group base base\n";
}

// The fixes after the pair style: integration, gravity, the base's force store, freeze and motion.
// `displace`: move the base from its rest positions to the current phase (a data file's start; a
// restart file holds the base where it was, and fix move's original positions with it).
std::string dynamics_lines(Dialect dialect, const ScriptContext& x, bool displace) {
  const bool lig = dialect == Dialect::liggghts;
  const Physics& p = x.p;
  const std::int64_t step = x.step;
  const BaseMotion& motion = p.motion;
  const double theta = p.gravity_angle;
  std::ostringstream out;
  out << "fix integrate flowing nve/sphere\n"
      << "fix gravity flowing gravity " << num(p.gravity) << " chute " << num(theta)
      << "\n"
      // store/force runs before freeze (fixes act in the order defined), so it keeps the contact
      // forces on the base grains that fix freeze then zeroes.
      << "fix base_force base store/force\n";
  if (p.frozen_base) out << "fix freeze base freeze\n";  // m_eff = m_flowing for base contacts (pair_gran doc)
  if (motion.moving()) {
    const double period = 1.0 / (motion.omega / (2 * std::numbers::pi));
    if (x.phase_zero) {
      out << "fix base_motion base move wiggle 0.0 0.0 " << num(motion.amplitude) << " " << num(period)
          << " units box\n";
    } else {
      // z_b = A sin(omega t), t = (step0 + step) dt, on the rest positions the data file holds.
      // LAMMPS's fix move takes its origin when the fix is defined, before displace_atoms moves the
      // base to the current phase (for the set-up). LIGGGHTS 3.8's takes it later, after the
      // displacement (measured: tests/lammps/README.md), so its script displaces first and states
      // the motion relative to the current phase: A sin(omega t) - A sin(omega t0).
      const std::string t = "((" + std::to_string(step) + "+step)*dt)";
      const double t0 = static_cast<double>(step) * p.dt;
      const std::string displace_line = "displace_atoms base move 0.0 0.0 " + num(motion.offset(t0)) + " units box\n";
      if (lig && displace) out << displace_line;
      out << "variable base_zero equal 0.0\n"
          << "variable base_z equal \"" << num(motion.amplitude) << "*sin(" << num(motion.omega) << "*" << t << ")"
          << (lig ? "-(" + num(motion.offset(t0)) + ")" : "") << "\"\n"
          << "variable base_vz equal \"" << num(motion.amplitude) << "*" << num(motion.omega) << "*cos("
          << num(motion.omega) << "*" << t << ")\"\n"
          << "fix base_motion base move variable v_base_zero v_base_zero v_base_z v_base_zero v_base_zero v_base_vz\n";
      if (!lig && displace) out << displace_line;
    }
  }
  return out.str();
}

// The input script, in LAMMPS's dialect (pair gran/hooke/history, 29 Sep 2021 stable) or LIGGGHTS
// 3.8's (pair gran model hooke/stiffness tangential history): the same state, contact law, base
// and output; the lines differ only where the two programs spell the same thing differently.
void write_script(Dialect dialect, const ScriptContext& x, const std::string& path, const LammpsExportOptions& o) {
  const bool lig = dialect == Dialect::liggghts;
  const Grains& g = x.g;
  const Physics& p = x.p;
  const std::int64_t step = x.step;
  const ContactParams& c = p.contact;
  // The laws' own names for the two programs' pair styles (contact/contact_laws.hpp), and the
  // friction coefficient they export (0 for NoTangential: xmu = 0 caps every tangential force at zero).
  const LawNames& normal = NormalLaws::names_of(p.normal);
  const LawNames& tangential = TangentialLaws::names_of(p.tangential);
  const double mu = TangentialLaws::visit(p.tangential, [&c]<class T>(T) { return T::exported_friction(c); });
  const std::string binary = lig ? "liggghts" : "lmp";
  const std::string out_default = lig ? o.stem + "_liggghts" : o.stem;
  const std::string script = lig ? o.stem + "_liggghts.in" : o.stem + ".in";
  auto out = open_for_writing(path);
  out << "# " << x.header << (lig ? " (LIGGGHTS 3.8 dialect)" : "") << "\n"
      << "# " << g.n_flowing << " flowing (type 1) + " << g.n_base()
      << " base (type 2) grains; LAMMPS ID = engine id + 1.\n"
      << "# Units: `units lj` read as lengths in d, time in sqrt(d/g), mass in m_d (grain of diameter d), g = 1.\n"
      << "# " << (lig ? "LIGGGHTS" : "LAMMPS") << " step k is engine step " << step << " + k (t = (" << step
      << " + k) dt).\n"
      << "# Contact history is not carried: every tangential spring starts at zero (data files cannot hold it).\n";
  if (lig)
    out << "# LIGGGHTS's own tangential law differs from LAMMPS's (and the engine's) in two documented-by-test\n"
        << "# ways (tests/lammps/README.md, \"LIGGGHTS\"): the lever arm of the contact point is r - delta/2,\n"
        << "# not r, and a pair that parts and touches again keeps the spring of its last contact.\n";
  out << "# Run: " << binary << " -in " << script
      << " -var steps N [-var dump_every K] [-var series_every M] [-var out NAME]\n"
      << "variable steps index " << o.steps << "\n"
      << "variable dump_every index " << o.dump_every << "\n"
      << "variable series_every index " << o.series_every << "\n"
      << "variable out index " << out_default << "\n\n"
      << "units lj\natom_style sphere\natom_modify map array\ndimension 3\n"
      << "boundary p p m\n";
  // Under MPI, decomposed in x and y only: the layer is thin in z (LAMMPS's chute benchmark does the same).
  if (!lig) out << "processors * * 1\n";
  // Granular pair styles need ghost velocities (pair_gran doc); LIGGGHTS's with shear history also
  // need `newton off`, set before the box exists.
  if (lig)
    out << "newton off\ncommunicate single vel yes\n";
  else
    out << "comm_modify vel yes\n";
  out << "read_data " << o.stem << ".data\n"
      << "include " << o.stem << ".mass\n"
      << "group flowing type 1\ngroup base type 2\n"
      << "timestep " << num(p.dt) << "\n"
      << neighbor_lines(p);
  if (lig) {
    // hooke/stiffness takes k_n, k_t as given and, with absolute_damping off (its default), multiplies
    // the damping constants by m_eff: F = k_n delta - m_eff gamma_n v_n, as gran/hooke/history and the
    // engine (gran_model_hooke_stiffness doc). gamma_t = 0 here (liggghts_cannot_express), so the
    // tangential force is the spring alone, capped at mu |F_n| with |F_n| the total normal force.
    out << liggghts_property("kn", c.kn) << liggghts_property("kt", c.kt) << liggghts_property("gamman", c.gamma_n)
        << liggghts_property("gammat", c.gamma_t) << liggghts_property("coefficientFriction", mu)
        << "pair_style gran model " << normal.liggghts << " tangential " << tangential.liggghts
        << tangential.liggghts_options << normal.liggghts_options << " limitForce off\n";
  } else {
    out << "pair_style gran/" << normal.lammps << "/" << tangential.lammps << " " << num(c.kn) << " " << num(c.kt)
        << " " << num(c.gamma_n) << " " << num(c.gamma_t) << " " << num(mu) << " " << (c.gamma_t > 0 ? 1 : 0) << "\n";
  }
  out << "pair_coeff * *\n" << dynamics_lines(dialect, x, /*displace=*/true);
  if (o.driven) {
    out << "# Driven (app/lammps_run.cpp): the runs, dumps and restarts come from the driver on stdin.\n";
    check_written(out, path);
    return;
  }
  out << "\n# Output: every ${series_every} steps into ${out}.series, averages over the flowing grains (number\n"
      << "# averages, as the paper's mean v_x(t)): v_x, translational and rotational kinetic energy\n"
      << "# (m_d g d), height z (d). The full state every ${dump_every} steps into ${out}.dump.\n";
  if (lig) out << "# (LIGGGHTS's fix ave/time has no format keyword: the series holds 6 significant digits.)\n";
  out << "compute vx flowing reduce ave vx\n"
      << "variable ke_atom atom 0.5*mass*(vx*vx+vy*vy+vz*vz)\n"
      << "compute ke flowing reduce ave v_ke_atom\n"
      << "compute erot_atom flowing erotate/sphere/atom\n"
      << "compute erot flowing reduce ave c_erot_atom\n"
      << "compute zmean flowing reduce ave z\n"
      << "fix series flowing ave/time ${series_every} 1 ${series_every} c_vx c_ke c_erot c_zmean file ${out}.series"
      << (lig ? "" : " format \" %.17g\"")
      << "\n"
      // dump_every 0: every ${steps} steps (the first and the last), or every step for a zero-step run.
      << "variable dump_n equal \"(v_dump_every>0)*v_dump_every + (v_dump_every<=0)*((v_steps>0)*v_steps + "
         "(v_steps<=0))\"\n"
      << "dump state all custom " << (lig ? "${dump_n}" : "$(v_dump_n)") << " ${out}.dump id type x y z vx vy vz "
      << "omegax omegay omegaz fx fy fz tqx tqy tqz f_base_force[1] f_base_force[2] f_base_force[3]\n";
  if (lig) {
    // LIGGGHTS's dump_modify format takes the whole line: 2 integers, then 18 reals.
    out << "dump_modify state sort id format \"%d %d";
    for (int k = 0; k < 18; ++k) out << " %.17g";
    out << "\"\n";
  } else {
    out << "dump_modify state sort id format float %.17g\n";
  }
  out << "thermo_style custom step time c_vx\nthermo 10000\n"
      << "run ${steps}\n";
  check_written(out, path);
}

// The driven run's continuation (app/lammps_run.cpp): the state, springs included, from a restart
// file (`write_restart`: atoms, box, groups, time step, the pair style and its contact history, fix
// move's original positions; read_restart doc), then the same settings and fixes as the data start.
void write_restart_script(const ScriptContext& x, const std::string& path) {
  const Physics& p = x.p;
  auto out = open_for_writing(path);
  out << "# " << x.header << ": the continuation of a driven run from ${restart}\n"
      << "atom_modify map array\n"
      << "processors * * 1\n"
      << "read_restart ${restart}\n"
      << "comm_modify vel yes\n"
      << neighbor_lines(p) << dynamics_lines(Dialect::lammps, x, /*displace=*/false)
      << "# Driven (app/lammps_run.cpp): the runs, dumps and restarts come from the driver on stdin.\n";
  check_written(out, path);
}

}  // namespace

std::string liggghts_cannot_express(const Physics& p) {
  const bool friction = TangentialLaws::visit(p.tangential, []<class T>(T) { return T::has_force; });
  if (friction && p.contact.gamma_t > 0)
    return "gamma_t > 0: LIGGGHTS drops the tangential damping while a contact slides "
           "(gran_tangential_history doc), LAMMPS and the engine cap spring + damping together";
  return "";
}

LammpsFiles write_lammps_export(const Grains& g, const Physics& p, std::int64_t step, const std::string& dir,
                                const LammpsExportOptions& o) {
  if (p.floor)
    throw std::invalid_argument("export-lammps: the flat floor of the base pour has no LAMMPS counterpart here");
  if (g.size() == 0) throw std::invalid_argument("export-lammps: no grains");
  std::filesystem::create_directories(dir);
  LammpsFiles files;
  files.data = (std::filesystem::path(dir) / (o.stem + ".data")).string();
  files.mass = (std::filesystem::path(dir) / (o.stem + ".mass")).string();
  files.input = (std::filesystem::path(dir) / (o.stem + ".in")).string();

  const double t0 = static_cast<double>(step) * p.dt;  // the engine's clock, as Simulation::time()
  const BaseMotion& motion = p.motion;
  const bool moving = motion.moving();
  // fix move wiggle starts its sine at the moment the fix is defined (fix_move doc: X(t) = X0 +
  // A sin(omega delta), delta = time since the fix was specified). That is the engine's base only
  // when the state sits at phase zero (a whole number of periods); elsewhere the script states
  // z_b(t) = A sin(omega t) itself through fix move's variable style, which the fix_move doc gives
  // as identical to wiggle.
  // A driven run states the motion in absolute steps (the variable style) so that a restart continues it.
  const bool phase_zero =
      !moving || (!o.driven && std::abs(std::sin(motion.omega * t0)) <= 1e-12 && std::cos(motion.omega * t0) > 0);

  // z extent: LAMMPS needs a box enclosing every grain; `boundary p p m` lets it grow from there.
  double zlo = INFINITY, zhi = -INFINITY;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double z = g.is_base(k) ? g.z_rest[k] : g.z[k];
    zlo = std::min(zlo, z - g.radius[k]);
    zhi = std::max(zhi, z + g.radius[k]);
  }
  zlo -= motion.amplitude + 1.0;
  zhi += motion.amplitude + 1.0;

  const std::string header = "vibrochute " + std::string(engine_version()) + " (" + git_hash() +
                             (git_dirty() ? ", dirty" : "") + ") export-lammps" +
                             (o.source.empty() ? std::string() : " from " + o.source) + ", engine step " +
                             std::to_string(step);
  {
    auto out = open_for_writing(files.data);
    out << "LAMMPS data file: " << header << "\n\n";
    out << g.size() << " atoms\n2 atom types\n\n";
    out << "0 " << num(p.box.length) << " xlo xhi\n";
    out << "0 " << num(p.box.width) << " ylo yhi\n";
    out << num(zlo) << " " << num(zhi) << " zlo zhi\n\n";
    // atom_style sphere: atom-ID atom-type diameter density x y z. The density only seeds rmass;
    // <stem>.mass then sets every mass exactly.
    out << "Atoms # sphere\n\n";
    for (std::size_t k = 0; k < g.size(); ++k) {
      const double d = 2 * g.radius[k];
      const double density = g.mass[k] / (std::numbers::pi / 6.0 * d * d * d);
      const double z = g.is_base(k) ? g.z_rest[k] : g.z[k];  // base at rest: the script sets the phase
      out << lammps_id(g, k) << " " << (g.is_base(k) ? 2 : 1) << " " << num(d) << " " << num(density) << " "
          << num(p.box.wrap_x(g.x[k])) << " " << num(p.box.wrap_y(g.y[k])) << " " << num(z) << "\n";
    }
    // Velocities (sphere): atom-ID vx vy vz wx wy wz. The base moves with z_b'(t), rotates never.
    out << "\nVelocities\n\n";
    for (std::size_t k = 0; k < g.size(); ++k) {
      if (g.is_base(k))
        out << lammps_id(g, k) << " 0 0 " << num(moving ? motion.velocity(t0) : 0.0) << " 0 0 0\n";
      else
        out << lammps_id(g, k) << " " << num(g.vx[k]) << " " << num(g.vy[k]) << " " << num(g.vz[k]) << " "
            << num(g.wx[k]) << " " << num(g.wy[k]) << " " << num(g.wz[k]) << "\n";
    }
    check_written(out, files.data);
  }
  {
    auto out = open_for_writing(files.mass);
    out << "# per-grain masses (m_d), exactly the engine's\n";
    for (std::size_t k = 0; k < g.size(); ++k)
      out << "set atom " << lammps_id(g, k) << " mass " << num(g.mass[k]) << "\n";
    check_written(out, files.mass);
  }

  const ScriptContext ctx{g, p, step, header, phase_zero};
  write_script(Dialect::lammps, ctx, files.input, o);
  if (o.driven) {
    files.restart_input = (std::filesystem::path(dir) / (o.stem + "_restart.in")).string();
    write_restart_script(ctx, files.restart_input);
  }
  if (o.liggghts && !o.driven) {
    files.liggghts_skipped = liggghts_cannot_express(p);
    if (files.liggghts_skipped.empty()) {
      files.liggghts_input = (std::filesystem::path(dir) / (o.stem + "_liggghts.in")).string();
      write_script(Dialect::liggghts, ctx, files.liggghts_input, o);
    }
  }
  return files;
}

}  // namespace vibrochute
