#include "cli/campaign_command.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/progress.hpp"
#include "app/run.hpp"
#include "campaign/figure_data.hpp"
#include "campaign/plan.hpp"
#include "campaign/slurm.hpp"
#include "campaign/status.hpp"
#include "cli/usage_error.hpp"

namespace vibrochute {
namespace fs = std::filesystem;

namespace {

struct Args {
  std::vector<std::string> manifests;
  std::string tier = "quick", tiers = "campaigns/tiers.toml", root = "runs", makefile, dir, label;
  std::string chain, chain_split;  // override the manifest's and tier's chains (campaign/plan.hpp)
  std::vector<std::string> where;  // a part of the figure: its cases with these key=value (select_cases)
};

// --chain and --chain-split, checked like the tier's keys.
ChainOptions chain_options(const std::string& start, const std::string& split) {
  ChainOptions c;
  if (!start.empty() && start != "off" && start != "fixed" && start != "loose")
    throw SceneError("--chain", "", "'" + start + "' is not off, fixed or loose");
  c.start = start;
  if (!split.empty()) {
    int v = 0;
    const auto* end = split.data() + split.size();
    const auto [p, ec] = std::from_chars(split.data(), end, v);
    if (ec != std::errc() || p != end || v < 1 || v > 1000)
      throw SceneError("--chain-split", "", "'" + split + "' is not a whole number in [1, 1000]");
    c.split = v;
  }
  return c;
}

// The manifest is checked first, so that a missing or mistyped one is named (exit 2).
Plan whole_plan_of(const Args& a, const std::string& manifest) {
  require_file(manifest, "a campaign manifest");
  return make_plan(manifest, a.tiers, a.tier, a.root, chain_options(a.chain, a.chain_split));
}
// The plan's part that --where selects (all of it without one).
Plan plan_of(const Args& a, const std::string& manifest) {
  Plan p = whole_plan_of(a, manifest);
  select_cases(p, a.where);
  return p;
}

// Runs a subcommand's work, turning its exceptions into exit codes (2: bad input, naming it).
template <class F>
void guarded(F&& f) {
  try {
    f();
  } catch (const SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    throw CLI::RuntimeError(2);
  } catch (const RunInterrupted& e) {
    std::fprintf(stderr, "interrupted: %s\n", e.what());
    throw CLI::RuntimeError(75);
  } catch (const GuardError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    throw CLI::RuntimeError(3);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    throw CLI::RuntimeError(1);
  }
}

// One process runs a case at a time: a second `campaign run-case` of the same folder (two makes over
// one tier, a make beside a Slurm task) waits for the first and then finds the case done, instead of
// writing the same checkpoint and partial run file. flock(2) is released by the kernel when its
// holder dies, so a killed run never leaves its case locked. (The Slurm task script locks run.lock
// around this command; this lock is another file, so the two never wait on each other.)
class CaseLock {
 public:
  CaseLock(const std::string& dir, const std::string& label) {
    const std::string path = dir + "/case.lock";
    fd_ = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path + ": cannot open the case's lock: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
    if (errno != EWOULDBLOCK) {
      std::fprintf(stderr, "[run] %s: warning: no lock on %s (%s): running unlocked\n", label.c_str(), path.c_str(),
                   std::strerror(errno));
      return;
    }
    std::string holder;
    std::ifstream(running_file(dir)) >> holder;
    std::fprintf(stderr, "[wait] %s: another process (pid %s) is running it; waiting for it to finish\n", label.c_str(),
                 holder.empty() ? "?" : holder.c_str());
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) throw std::runtime_error(path + ": waiting for the case's lock: " + std::strerror(errno));
  }
  ~CaseLock() { ::close(fd_); }
  CaseLock(const CaseLock&) = delete;
  CaseLock& operator=(const CaseLock&) = delete;

 private:
  int fd_ = -1;
};

void run_case(const Args& a) {
  const std::string dir = a.dir;
  const Scene scene = load_scene(dir + "/case.toml", {"run.progress=lines"});
  const CaseLock lock(dir, a.label);
  // A chain link (run.from) runs after its predecessor, and again when the predecessor's final
  // state is no longer the one it started from.
  const std::string predecessor = scene.run.from.empty() ? "" : fs::path(scene.run.from).parent_path().string();
  if (fs::exists(run_file(dir))) {
    if (!is_stale(dir, predecessor)) {
      // Newer than its predecessor again, so that make does not ask twice.
      if (!predecessor.empty()) fs::last_write_time(run_file(dir), fs::file_time_type::clock::now());
      std::fprintf(stderr, "[skip] %s: %s already done\n", a.label.c_str(), run_file(dir).c_str());
      return;
    }
    const std::string old = dir + "/run.stale.h5";
    fs::rename(run_file(dir), old);
    std::fprintf(stderr,
                 "[stale] %s: its predecessor %s was rerun with another final state: running it again (the "
                 "old result is %s)\n",
                 a.label.c_str(), scene.run.from.c_str(), old.c_str());
  }
  if (!scene.run.from.empty() && !fs::exists(scene.run.from))
    throw std::runtime_error(a.label + ": waits for its predecessor " + scene.run.from + ", which has not finished");
  {
    std::ofstream pid(running_file(dir));
    pid << getpid() << "\n";
  }
  fs::remove(failed_file(dir));
  const auto start = std::chrono::steady_clock::now();
  std::fprintf(stderr, "[start] %s (%s)\n", a.label.c_str(), dir.c_str());
  try {
    RunOptions options;
    options.out = run_file(dir);
    options.command_line = "vibrochute campaign run-case " + dir;
    options.label = "[run] " + a.label;
    options.identity = planned_case_id(dir);  // the case id, which names a chain link's predecessor
    run_scene(scene, options);
  } catch (const RunInterrupted&) {
    fs::remove(running_file(dir));
    std::fprintf(stderr, "[interrupted] %s: resumes from its checkpoint next time\n", a.label.c_str());
    throw;
  } catch (const std::exception& e) {
    std::ofstream(failed_file(dir)) << e.what() << "\n";
    fs::remove(running_file(dir));
    std::fprintf(stderr, "[failed] %s: %s (see %s)\n", a.label.c_str(), e.what(), failed_file(dir).c_str());
    throw;
  }
  fs::remove(running_file(dir));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "[done] %s in %s\n", a.label.c_str(), format_duration(s).c_str());
}

// The options every manifest-reading subcommand takes.
void manifest_options(CLI::App* sub, Args& a, const char* what) {
  sub->add_option("manifest", a.manifests, what)->required();
  sub->add_option("--tier", a.tier, "fidelity tier in the tiers file")->capture_default_str();
  sub->add_option("--tiers", a.tiers, "tiers file")->capture_default_str();
  sub->add_option("--root", a.root, "folder of the run results")->capture_default_str();
  sub->add_option("--chain", a.chain,
                  "chains of vibrated cases, over the manifest's and tier's `chain`: off, fixed (the first link "
                  "starts from the fixed-base case) or loose (from the initial packing)");
  sub->add_option("--chain-split", a.chain_split,
                  "sub-chains per chain (interleaved in S), over the manifest's and tier's");
  sub->add_option("--where", a.where,
                  "only the cases whose scene has KEY=VALUE (repeatable), e.g. gravity.angle=23: a part of a figure "
                  "too long for one sitting; ids are the whole figure's");
}

// `campaign slurm`: numbers are read as text so that a bad one is refused like any bad input
// (exit 2, naming the option), not with CLI11's parse-error code.
struct SlurmArgs {
  std::vector<std::string> manifests;
  std::string tier = "quick", tiers = "campaigns/tiers.toml", root = "runs";
  std::string max_running = "0", partition, account, time = "auto", stop_before = "120", requeue = "3";
  std::string name, out, binary, chain, chain_split;
  std::vector<std::string> sbatch, setup, where;
  bool dry_run = false, submit = false;
};

// A word as the shell reads it back: quoted only when it needs to be.
std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:=@%+,-") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int count_option(const std::string& text, const char* option, int lo) {
  int v = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || p != end || v < lo)
    throw SceneError(option, "", "'" + text + "' is not a whole number >= " + std::to_string(lo));
  return v;
}

void slurm_command(const SlurmArgs& a) {
  if (a.dry_run && a.submit)
    throw SceneError("--dry-run", "", "and --submit exclude each other: print the script, or submit it");
  for (const auto& m : a.manifests) require_file(m, "a campaign manifest");
  SlurmOptions o;
  o.name = a.name;
  o.out_dir = a.out;
  o.max_running = count_option(a.max_running, "--max-running", 0);
  o.partition = a.partition;
  o.account = a.account;
  o.time = a.time;
  o.stop_before = count_option(a.stop_before, "--stop-before", 1);
  o.requeue = count_option(a.requeue, "--requeue", 0);
  o.sbatch = a.sbatch;
  o.setup = a.setup;
  o.workdir = fs::current_path().string();
  if (a.binary.empty()) {
    o.binary = fs::canonical("/proc/self/exe").string();
  } else {
    if (!fs::is_regular_file(a.binary)) throw SceneError("--binary", "", "no such file: " + a.binary);
    o.binary = fs::absolute(a.binary).lexically_normal().string();
  }
  // The command that submits what is left, as a task prints it when it was interrupted.
  std::string r = "cd " + shell_word(o.workdir) + " && " + shell_word(o.binary) + " campaign slurm";
  for (const auto& m : a.manifests) r += " " + shell_word(m);
  r += " --tier " + shell_word(a.tier);
  const auto opt = [&r](const char* name, const std::string& value, const std::string& dflt = "") {
    if (value != dflt) r += std::string(" ") + name + " " + shell_word(value);
  };
  opt("--tiers", a.tiers, "campaigns/tiers.toml");
  opt("--root", a.root, "runs");
  opt("--max-running", a.max_running, "0");
  opt("--partition", a.partition);
  opt("--account", a.account);
  opt("--time", a.time, "auto");
  opt("--stop-before", a.stop_before, "120");
  opt("--requeue", a.requeue, "3");
  opt("--name", a.name);
  opt("--out", a.out);
  opt("--binary", a.binary);
  opt("--chain", a.chain);
  opt("--chain-split", a.chain_split);
  for (const auto& x : a.sbatch) r += " " + shell_word("--sbatch=" + x);  // the value may start with --
  for (const auto& x : a.setup) r += " " + shell_word("--setup=" + x);
  for (const auto& x : a.where) r += " " + shell_word("--where=" + x);
  o.resubmit = r + " --submit";

  std::vector<Plan> plans;
  const ChainOptions chain = chain_options(a.chain, a.chain_split);
  for (const auto& m : a.manifests) {
    plans.push_back(make_plan(m, a.tiers, a.tier, a.root, chain));
    select_cases(plans.back(), a.where);
  }
  const SlurmArray arr = make_slurm_array(plans, o);
  const auto shown = [](const std::string& path) {
    const auto rel = fs::path(path).lexically_relative(fs::current_path());
    return rel.empty() || *rel.begin() == ".." ? path : rel.string();
  };
  std::fprintf(stderr, "[slurm] %s: %d case%s, %d finished, %zu to run\n", arr.name.c_str(), arr.cases,
               arr.cases == 1 ? "" : "s", arr.done, arr.tasks.size());
  if (arr.tasks.empty()) {
    std::fprintf(stderr, "[slurm] nothing to run: every case has its run.h5\n");
    return;
  }
  std::fprintf(stderr, "[slurm] time limit %s per task: %s\n", format_slurm_time(arr.time_seconds).c_str(),
               arr.time_note.c_str());
  if (arr.tasks.size() > 1000)
    std::fprintf(stderr, "[slurm] warning: %zu tasks: Slurm's default MaxArraySize (1001) refuses more than 1000\n",
                 arr.tasks.size());
  if (!arr.stages.empty())
    std::fprintf(stderr,
                 "[slurm] chains: %zu arrays, one per link position, each task after the same task of the "
                 "array before (aftercorr)\n",
                 arr.stages.size());
  if (a.dry_run) {
    if (arr.stages.empty()) std::fputs(arr.script.c_str(), stdout);
    for (std::size_t k = 0; k < arr.stages.size(); ++k)
      std::printf("%s# ---- stage %zu of %zu: %s\n%s", k ? "\n" : "", k + 1, arr.stages.size(),
                  shown(arr.stages[k].script_path).c_str(), arr.stages[k].script.c_str());
    return;
  }
  write_slurm_array(plans, arr);
  std::fprintf(stderr, "[slurm] wrote %s and %s; logs go to %s/\n", shown(arr.script_path).c_str(),
               shown(arr.cases_path).c_str(), shown(arr.log_dir).c_str());
  if (!a.submit) {
    std::fprintf(stderr, "[slurm] submit it with: sbatch %s (or rerun with --submit)\n",
                 shown(arr.script_path).c_str());
    return;
  }
  const std::string id = submit_slurm_array(arr);
  std::fprintf(stderr, "[slurm] submitted job array%s %s: %zu task%s%s; recorded in %s\n",
               arr.stages.size() > 1 ? "s" : "", id.c_str(), arr.tasks.size(), arr.tasks.size() == 1 ? "" : "s",
               o.max_running > 0 ? (", at most " + std::to_string(o.max_running) + " running").c_str() : "",
               shown(arr.jobs_path).c_str());
  std::printf("%s\n", id.c_str());
}

}  // namespace

void add_campaign_command(CLI::App& app) {
  auto args = std::make_shared<Args>();
  auto* camp = app.add_subcommand("campaign", "Campaigns: plan a figure's cases, run one, report status");
  camp->require_subcommand(1);

  auto* plan =
      camp->add_subcommand("plan", "Resolve a manifest's cases at a tier; write case files and a Makefile fragment");
  manifest_options(plan, *args, "campaign manifest (campaigns/<fig>.toml)");
  plan->add_option("--makefile", args->makefile, "Makefile fragment to write")->required();
  plan->callback([args] { guarded([&] { write_plan(plan_of(*args, args->manifests.at(0)), args->makefile); }); });

  auto* list = camp->add_subcommand("list", "Print each case of a manifest at a tier: id, state, folder, label");
  manifest_options(list, *args, "campaign manifest");
  list->callback([args] {
    guarded([&] {
      const Plan p = plan_of(*args, args->manifests.at(0));
      for (const ResolvedCase* c : cases_to_run(p))
        std::printf("%s  %-8s %s  %s\n", c->id.c_str(), state_name(case_state(*c)), c->dir.c_str(),
                    c->spec.label.c_str());
      // Each chain on one line: its links' folders in order (the fixed-base start first).
      for (std::size_t k = 0; k < p.chains.size(); ++k) {
        std::printf("chain %zu:", k + 1);
        for (const auto& dir : p.chains[k]) std::printf(" %s", fs::path(dir).filename().c_str());
        std::printf("\n");
      }
    });
  });

  auto* status = camp->add_subcommand("status", "Per figure: cases done, running, failed, missing; time left");
  manifest_options(status, *args, "campaign manifests");
  status->callback([args] {
    guarded([&] {
      std::printf("%-10s %-6s %5s %6s %7s %6s %7s %5s %7s %10s %10s %s\n", "figure", "tier", "done", "steady",
                  "running", "failed", "missing", "stale", "waiting", "cost", "left", "chains");
      std::string without;  // figures with no case in the part (--where), over several figures
      for (const auto& m : args->manifests) {
        Plan plan = whole_plan_of(*args, m);
        if (args->manifests.size() > 1 && !has_part(plan, args->where)) {
          without += (without.empty() ? "" : " ") + plan.manifest.figure;
          continue;
        }
        select_cases(plan, args->where);
        const auto st = campaign_status(plan);
        // With chains, the longest one's work left: no number of cores finishes sooner.
        const std::string chains =
            st.chains == 0 ? "-"
                           : std::to_string(st.chains) + ", longest left " +
                                 (st.chain_seconds_left < 0 ? "unknown" : format_duration(st.chain_seconds_left));
        std::printf("%-10s %-6s %5d %6d %7d %6d %7d %5d %7d %10s %10s %s\n", st.figure.c_str(), st.tier.c_str(),
                    st.done, st.steady, st.running, st.failed, st.missing, st.stale, st.waiting,
                    format_duration(st.wall_seconds_done).c_str(),
                    st.seconds_left < 0 ? "unknown" : format_duration(st.seconds_left).c_str(), chains.c_str());
      }
      if (!without.empty()) std::printf("not in this part (--where): %s\n", without.c_str());
      std::printf(
          "steady: done cases sampled after a steady verdict (the others: cases.dat's steady = 0); left: "
          "each open case as long as the finished cases of its kind ran\n");
      std::printf(
          "stale: chain links whose predecessor changed since they ran; waiting: links whose predecessor has not "
          "finished; chains: how many, and the longest one's work left\n");
    });
  });

  auto* data = camp->add_subcommand("data", "Write a figure's gnuplot tables from its finished runs");
  manifest_options(data, *args, "campaign manifest");
  data->add_option("--to", args->dir, "output folder")->required();
  data->callback([args] { guarded([&] { write_figure_data(plan_of(*args, args->manifests.at(0)), args->dir); }); });

  auto sl = std::make_shared<SlurmArgs>();
  auto* slurm = camp->add_subcommand(
      "slurm", "Write (and --submit) a Slurm job array running the unfinished cases of manifests at a tier");
  slurm->add_option("manifest", sl->manifests, "campaign manifests (campaigns/<fig>.toml)")->required();
  slurm->add_option("--tier", sl->tier, "fidelity tier in the tiers file")->capture_default_str();
  slurm->add_option("--tiers", sl->tiers, "tiers file")->capture_default_str();
  slurm->add_option("--root", sl->root, "folder of the run results (on a filesystem the nodes share)")
      ->capture_default_str();
  slurm->add_option("--max-running", sl->max_running, "at most K tasks at once (--array=1-N%K; 0: no limit)")
      ->capture_default_str();
  slurm->add_option("--partition", sl->partition, "sbatch --partition (default: the site's)");
  slurm->add_option("--account", sl->account, "sbatch --account (default: the site's)");
  slurm
      ->add_option("--time", sl->time,
                   "time limit per task, HH:MM:SS or D-HH:MM:SS, or auto: from the measured speed of finished "
                   "runs of the tier, x2 + 5 min + --stop-before")
      ->capture_default_str();
  slurm
      ->add_option("--stop-before", sl->stop_before,
                   "seconds before the time limit at which the run checkpoints and stops (--signal=B:USR1@S)")
      ->capture_default_str();
  slurm
      ->add_option("--requeue", sl->requeue,
                   "requeue a task stopped by its time limit up to N times; it resumes from its checkpoint "
                   "(0: never, resubmit)")
      ->capture_default_str();
  // One value per occurrence, so that a manifest after them is not taken for one.
  slurm->add_option("--sbatch", sl->sbatch, "one more #SBATCH option, e.g. --sbatch=--mem=2G (repeatable)")
      ->expected(1)
      ->take_all();
  slurm->add_option("--setup", sl->setup, "a shell line each task runs first, e.g. 'module load hdf5' (repeatable)")
      ->expected(1)
      ->take_all();
  slurm->add_option("--where", sl->where, "only the cases whose scene has KEY=VALUE (repeatable; as campaign plan)");
  slurm->add_option("--name", sl->name, "job and folder name (default: the figures and the tier, e.g. fig-4.quick)");
  slurm->add_option("--out", sl->out, "folder of the script, case list, job ids and logs (default ROOT/slurm/NAME)");
  slurm->add_option("--binary", sl->binary, "the vibrochute the tasks run (default: this one)");
  slurm->add_option("--chain", sl->chain, "chains of vibrated cases: off, fixed or loose (as campaign plan)");
  slurm->add_option("--chain-split", sl->chain_split, "sub-chains per chain (as campaign plan)");
  slurm->add_flag("--dry-run", sl->dry_run, "print the script; write and submit nothing");
  slurm->add_flag("--submit", sl->submit, "submit the array with sbatch and record its job id in OUT/jobs.txt");
  slurm->footer(
      "Without --dry-run or --submit: writes the case files, OUT/cases.txt (one case folder per line) and "
      "OUT/array.sbatch. Task i runs `vibrochute campaign run-case DIR_i` exactly as make does. Exit codes: 0 "
      "done, 1 sbatch missing or refusing, 2 bad input.");
  slurm->callback([sl] { guarded([&] { slurm_command(*sl); }); });

  auto* rc = camp->add_subcommand("run-case", "Run one planned case folder (what make calls); skip it if done");
  rc->add_option("dir", args->dir, "case folder holding case.toml")->required();
  rc->add_option("--label", args->label, "name in progress lines");
  rc->callback([args] {
    guarded([&] { require_folder(args->dir, "a case folder from `campaign plan`"); });
    if (args->label.empty()) {  // written by `campaign plan`
      std::ifstream in(args->dir + "/label.txt");
      if (!std::getline(in, args->label)) args->label = args->dir;
    }
    guarded([&] { run_case(*args); });
  });
}

}  // namespace vibrochute
