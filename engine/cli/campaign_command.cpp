#include "cli/campaign_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/progress.hpp"
#include "app/run.hpp"
#include "campaign/figure_data.hpp"
#include "campaign/plan.hpp"
#include "campaign/status.hpp"

namespace vibrochute {
namespace fs = std::filesystem;

namespace {

struct Args {
  std::vector<std::string> manifests;
  std::string tier = "quick", tiers = "campaigns/tiers.toml", root = "runs", makefile, dir, label;
};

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

void run_case(const Args& a) {
  const std::string dir = a.dir;
  if (fs::exists(run_file(dir))) {
    std::fprintf(stderr, "[skip] %s: %s already done\n", a.label.c_str(), run_file(dir).c_str());
    return;
  }
  {
    std::ofstream pid(running_file(dir));
    pid << getpid() << "\n";
  }
  fs::remove(failed_file(dir));
  const auto start = std::chrono::steady_clock::now();
  std::fprintf(stderr, "[start] %s (%s)\n", a.label.c_str(), dir.c_str());
  try {
    const Scene scene = load_scene(dir + "/case.toml", {"run.progress=lines"});
    run_scene(scene, RunOptions{run_file(dir), "vibrochute campaign run-case " + dir, "[run] " + a.label});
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
  sub->add_option("manifest", a.manifests, what)->required()->check(CLI::ExistingFile);
  sub->add_option("--tier", a.tier, "fidelity tier in the tiers file")->capture_default_str();
  sub->add_option("--tiers", a.tiers, "tiers file")->capture_default_str();
  sub->add_option("--root", a.root, "folder of the run results")->capture_default_str();
}

}  // namespace

void add_campaign_command(CLI::App& app) {
  auto args = std::make_shared<Args>();
  auto* camp = app.add_subcommand("campaign", "Campaigns: plan a figure's cases, run one, report status");
  camp->require_subcommand(1);

  auto* plan = camp->add_subcommand("plan", "Resolve a manifest's cases at a tier; write case files and a Makefile fragment");
  manifest_options(plan, *args, "campaign manifest (campaigns/<fig>.toml)");
  plan->add_option("--makefile", args->makefile, "Makefile fragment to write")->required();
  plan->callback([args] {
    guarded([&] {
      const Plan p = make_plan(args->manifests.at(0), args->tiers, args->tier, args->root);
      write_plan(p, args->makefile);
    });
  });

  auto* list = camp->add_subcommand("list", "Print each case of a manifest at a tier: id, state, folder, label");
  manifest_options(list, *args, "campaign manifest");
  list->callback([args] {
    guarded([&] {
      const Plan p = make_plan(args->manifests.at(0), args->tiers, args->tier, args->root);
      for (const auto& c : p.cases)
        std::printf("%s  %-8s %s  %s\n", c.id.c_str(), state_name(case_state(c.dir)), c.dir.c_str(), c.spec.label.c_str());
    });
  });

  auto* status = camp->add_subcommand("status", "Per figure: cases done, running, failed, missing; time left");
  manifest_options(status, *args, "campaign manifests");
  status->callback([args] {
    guarded([&] {
      std::printf("%-8s %-6s %5s %7s %6s %7s %10s %10s\n", "figure", "tier", "done", "running", "failed", "missing",
                  "cost", "left");
      for (const auto& m : args->manifests) {
        const auto st = campaign_status(make_plan(m, args->tiers, args->tier, args->root));
        std::printf("%-8s %-6s %5d %7d %6d %7d %10s %10s\n", st.figure.c_str(), st.tier.c_str(), st.done, st.running,
                    st.failed, st.missing, format_duration(st.wall_seconds_done).c_str(),
                    st.seconds_left < 0 ? "unknown" : format_duration(st.seconds_left).c_str());
      }
    });
  });

  auto* data = camp->add_subcommand("data", "Write a figure's gnuplot tables from its finished runs");
  manifest_options(data, *args, "campaign manifest");
  data->add_option("--to", args->dir, "output folder")->required();
  data->callback([args] {
    guarded([&] { write_figure_data(make_plan(args->manifests.at(0), args->tiers, args->tier, args->root), args->dir); });
  });

  auto* rc = camp->add_subcommand("run-case", "Run one planned case folder (what make calls); skip it if done");
  rc->add_option("dir", args->dir, "case folder holding case.toml")->required()->check(CLI::ExistingDirectory);
  rc->add_option("--label", args->label, "name in progress lines");
  rc->callback([args] {
    if (args->label.empty()) {  // written by `campaign plan`
      std::ifstream in(args->dir + "/label.txt");
      if (!std::getline(in, args->label)) args->label = args->dir;
    }
    guarded([&] { run_case(*args); });
  });
}

}  // namespace vibrochute
