#pragma once
// Test harness for the LAMMPS parity checks: finds and runs `lmp`, reads its dumps and series, and
// puts the engine's state in the same per-grain layout (sorted by LAMMPS ID = engine id + 1).
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "sim/simulation.hpp"

namespace vibrochute::lammps_test {

// Path of the LAMMPS binary: $VIBROCHUTE_LMP if set, else `lmp` on PATH; empty when absent. Throws
// when VIBROCHUTE_LMP names no file.
std::string find_lmp();
// Path of the LIGGGHTS binary: $VIBROCHUTE_LIGGGHTS if set (throws when no such file), else
// `liggghts` on PATH; empty when absent.
std::string find_liggghts();
// VIBROCHUTE_PEERS=off: the user opts out of the peer checks (they are skipped, not failed).
bool peers_opted_out();
// Notes that a peer check ran with `peer` (lmp | liggghts): a file <work>/peer_checks/<check>.<peer>,
// which `make test` counts at its end.
void record_peer_check(const std::string& check, const std::string& peer);

// Runs `lmp -in <stem>.in -var k v ...` in `dir`, log in <dir>/<stem>.log; throws on failure.
void run_lmp(const std::string& lmp, const std::string& dir, const std::string& stem,
             const std::vector<std::pair<std::string, std::string>>& vars);
// The same for any LAMMPS-family binary and script: `binary -in <script>`, log in <dir>/<log>.
void run_script(const std::string& binary, const std::string& dir, const std::string& script, const std::string& log,
                const std::vector<std::pair<std::string, std::string>>& vars);

struct GrainRow {
  std::int64_t id = 0;  // LAMMPS ID
  int type = 0;         // 1 flowing, 2 base
  std::array<double, 3> x{}, v{}, w{}, f{}, t{};
};
using Frame = std::vector<GrainRow>;  // sorted by id

// Every frame of a dump written by the exported script, by LAMMPS step. For base grains (type 2)
// f is taken from the fix store/force columns: fix freeze zeroes the force array itself.
std::map<std::int64_t, Frame> read_dump(const std::string& path);
// Rows of a fix ave/time file: the step and the values of that row.
struct SeriesRow {
  std::int64_t step = 0;
  std::vector<double> values;
};
std::vector<SeriesRow> read_series(const std::string& path);

// The engine's grains as a Frame.
Frame engine_frame(const Grains& g);

// |a - b| over the grains of `type` (0: all) for one 3-vector field, with the reference scale.
struct FieldError {
  double max_abs = 0;  // max_i |a_i - b_i|
  double max_ref = 0;  // max_i |b_i|
  double rms_ref = 0;  // sqrt(mean_i |b_i|^2)
  double l2_rel = 0;   // ||a - b||_2 / ||b||_2 over all grains and components
  std::int64_t worst_id = 0;
  double max_rel() const { return max_ref > 0 ? max_abs / max_ref : max_abs; }
};
enum class Field { x, v, w, f, t };
// Positions are compared through the nearest periodic image in x and y.
FieldError compare(const Frame& a, const Frame& b, Field field, int type, const Box& box);

// Batch means of a series (non-overlapping batches of equal size; a trailing partial batch is
// dropped): the mean and its standard error sd(batch means) / sqrt(batches).
struct BatchMean {
  double mean = 0, se = 0;
  std::size_t batches = 0, batch_size = 0;
};
BatchMean batch_mean(const std::vector<double>& x, std::size_t batches);

// Scratch directory for a test (under the build tree), emptied first.
std::string scratch_dir(const std::string& name);

}  // namespace vibrochute::lammps_test
