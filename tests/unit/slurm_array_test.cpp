// `campaign slurm` without a cluster: time limits as sbatch reads them, the array a plan gives, the
// script's contract (array size and %K, stop signal, time, folders), and bad options refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>

#include "campaign/slurm.hpp"
#include "campaign/status.hpp"
#include "core/hdf5_file.hpp"

using namespace vibrochute;
namespace fs = std::filesystem;

namespace {

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

// The Slurm test's three-case manifest at the smoke tier, under a fresh root.
Plan test_plan(const std::string& root) {
  fs::remove_all(root);
  return make_plan(VIBROCHUTE_SOURCE_DIR "/tests/slurm/campaign.toml", VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml",
                   "smoke", root);
}

SlurmOptions options() {
  SlurmOptions o;
  o.binary = "/opt/vibrochute/bin/vibrochute";
  o.workdir = "/shared/project";
  o.resubmit = "vibrochute campaign slurm ... --submit";
  return o;
}

bool has_line(const std::string& text, const std::string& line) {
  return text.find("\n" + line + "\n") != std::string::npos;
}

}  // namespace

TEST(SlurmTime, ReadsEverySbatchForm) {
  EXPECT_EQ(parse_slurm_time("30"), 30 * 60);
  EXPECT_EQ(parse_slurm_time("5:30"), 6 * 60);  // Slurm rounds up to whole minutes
  EXPECT_EQ(parse_slurm_time("0:1"), 60);
  EXPECT_EQ(parse_slurm_time("01:00:00"), 3600);
  EXPECT_EQ(parse_slurm_time("36:00:00"), 36 * 3600);
  EXPECT_EQ(parse_slurm_time("2-00:00:00"), 2 * 86400);
  EXPECT_EQ(parse_slurm_time("1-2"), 86400 + 2 * 3600);
  EXPECT_EQ(parse_slurm_time("1-2:30"), 86400 + 2 * 3600 + 30 * 60);
  EXPECT_EQ(parse_slurm_time("1-02:03:04"), 93840);  // 1-02:04:00
}

TEST(SlurmTime, RefusesWhatSbatchWouldNot) {
  for (const char* bad : {"", "abc", "1:2:3:4", "-5", "1:", ":30", "1-", "0", "00:00:00", "1h", "2-1:2:3:4", " 5",
                          "99999999999:00:00", "9999999999-00"}) {
    const auto e = refusal([&] { parse_slurm_time(bad); });
    EXPECT_NE(e.find("--time"), std::string::npos) << "'" << bad << "' accepted";
  }
}

TEST(SlurmTime, FormatsAsSbatchReads) {
  EXPECT_EQ(format_slurm_time(3600), "01:00:00");
  EXPECT_EQ(format_slurm_time(59), "00:00:59");
  EXPECT_EQ(format_slurm_time(93784), "1-02:03:04");
  for (long s : {60L, 4020L, 86400L, 200040L}) EXPECT_EQ(parse_slurm_time(format_slurm_time(s)), s);
}

TEST(SlurmArray, OneTaskPerUnfinishedCaseInManifestOrder) {
  const std::string root = (fs::temp_directory_path() / "vc_slurm_unit_runs").string();
  const Plan plan = test_plan(root);
  ASSERT_EQ(plan.cases.size(), 3u);
  auto o = options();
  o.max_running = 2;
  o.partition = "short";
  o.account = "granular";
  o.sbatch = {"--mem=2G"};
  o.setup = {"module load hdf5"};
  const SlurmArray a = make_slurm_array({plan, plan}, o);  // a case in two manifests runs once
  EXPECT_EQ(a.cases, 3);
  EXPECT_EQ(a.done, 0);
  ASSERT_EQ(a.tasks.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a.tasks[k].dir, plan.cases[k].dir);
    EXPECT_EQ(a.tasks[k].base, root + "/bases/" + plan.cases[k].base_id + ".h5");
  }
  EXPECT_EQ(a.name, "slurm-test.smoke");
  EXPECT_EQ(a.out_dir, root + "/slurm/slurm-test.smoke");
  const std::string& s = a.script;
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_TRUE(has_line(s, "#SBATCH --array=1-3%2"));
  EXPECT_TRUE(has_line(s, "#SBATCH --signal=B:USR1@120"));
  EXPECT_TRUE(has_line(s, "#SBATCH --time=" + format_slurm_time(a.time_seconds)));
  EXPECT_TRUE(has_line(s, "#SBATCH --chdir=/shared/project"));
  EXPECT_TRUE(has_line(s, "#SBATCH --output=" + a.log_dir + "/%A_%a.log"));
  EXPECT_TRUE(has_line(s, "#SBATCH --partition=short"));
  EXPECT_TRUE(has_line(s, "#SBATCH --account=granular"));
  EXPECT_TRUE(has_line(s, "#SBATCH --mem=2G"));
  EXPECT_TRUE(has_line(s, "#SBATCH --requeue"));
  EXPECT_TRUE(has_line(s, "module load hdf5"));
  EXPECT_TRUE(has_line(s, "vibrochute='/opt/vibrochute/bin/vibrochute'"));
  EXPECT_TRUE(has_line(s, "  '" + plan.cases[2].dir + " " + a.tasks[2].base + "'"));
  EXPECT_NE(s.find("\"$vibrochute\" campaign run-case \"$dir\" &"), std::string::npos);
  // Every #SBATCH line comes before the first command: sbatch stops reading them there.
  EXPECT_LT(s.rfind("#SBATCH"), s.find("\nset -u"));
}

TEST(SlurmArray, FinishedCasesAreLeftOut) {
  const std::string root = (fs::temp_directory_path() / "vc_slurm_unit_done").string();
  const Plan plan = test_plan(root);
  fs::create_directories(plan.cases[1].dir);
  std::ofstream(plan.cases[1].dir + "/run.h5") << "finished";
  const SlurmArray a = make_slurm_array({plan}, options());
  EXPECT_EQ(a.done, 1);
  ASSERT_EQ(a.tasks.size(), 2u);
  EXPECT_EQ(a.tasks[0].dir, plan.cases[0].dir);
  EXPECT_EQ(a.tasks[1].dir, plan.cases[2].dir);
  EXPECT_TRUE(has_line(a.script, "#SBATCH --array=1-2"));  // no %K: no limit
}

TEST(SlurmArray, ALammpsCaseAsksForItsRanks) {
  const std::string root = (fs::temp_directory_path() / "vc_slurm_unit_ranks").string();
  Plan plan = test_plan(root);
  EXPECT_TRUE(has_line(make_slurm_array({plan}, options()).script, "#SBATCH --ntasks=1"));
  plan.cases[1].scene.run.engine = "lammps";  // run.engine = lammps: mpirun -np run.ranks in the allocation
  plan.cases[1].scene.run.ranks = 4;
  const SlurmArray a = make_slurm_array({plan}, options());
  EXPECT_EQ(a.ntasks, 4);
  EXPECT_TRUE(has_line(a.script, "#SBATCH --ntasks=4"));
}

TEST(SlurmArray, TimeFromTheAssumedSpeedWhenNothingIsMeasured) {
  const std::string root = (fs::temp_directory_path() / "vc_slurm_unit_time").string();
  const Plan plan = test_plan(root);
  const SlurmArray a = make_slurm_array({plan}, options());
  double worst = 0;
  for (const auto& c : plan.cases) worst = std::max(worst, particle_steps(c.scene));
  const double expected = kTimeSafety * worst / kAssumedParticleStepsPerSecond + kTimeOverheadSeconds + 120;
  EXPECT_GE(a.time_seconds, expected);
  EXPECT_LT(a.time_seconds, expected + 60);
  EXPECT_EQ(a.time_seconds % 60, 0);
  EXPECT_NE(a.time_note.find("assumed"), std::string::npos);
  auto o = options();
  o.time = "2-00:00:00";
  EXPECT_EQ(make_slurm_array({plan}, o).time_seconds, 2 * 86400);
}

TEST(SlurmArray, BadOptionsNamed) {
  const Plan plan = test_plan((fs::temp_directory_path() / "vc_slurm_unit_bad").string());
  const auto refused = [&](auto change) {
    auto o = options();
    change(o);
    return refusal([&] { make_slurm_array({plan}, o); });
  };
  EXPECT_NE(refused([](SlurmOptions& o) { o.max_running = -1; }).find("--max-running"), std::string::npos);
  EXPECT_NE(refused([](SlurmOptions& o) { o.partition = "two words"; }).find("--partition"), std::string::npos);
  EXPECT_NE(refused([](SlurmOptions& o) { o.account = "a\tb"; }).find("--account"), std::string::npos);
  EXPECT_NE(refused([](SlurmOptions& o) { o.stop_before = 0; }).find("--stop-before"), std::string::npos);
  EXPECT_NE(refused([](SlurmOptions& o) { o.stop_before = 70000; }).find("--stop-before"), std::string::npos);
  EXPECT_NE(refused([](SlurmOptions& o) { o.time = "soon"; }).find("--time"), std::string::npos);
  const auto tight = refused([](SlurmOptions& o) { o.time = "00:02:00"; });
  EXPECT_NE(tight.find("--time"), std::string::npos);
  EXPECT_NE(tight.find("--stop-before"), std::string::npos);
  EXPECT_NE(refused([](SlurmOptions& o) { o.name = "a/b"; }).find("--name"), std::string::npos);
  EXPECT_NE(refused([](SlurmOptions& o) { o.binary = "build/vibrochute"; }).find("--binary"), std::string::npos);
}

namespace {
// tests/campaign/chain.toml (the fixed base, then f = 1, 2, 3 in order of S) in two sub-chains:
// [fixed, f = 1, f = 3] and [fixed, f = 2].
Plan chain_plan(const std::string& root) {
  fs::remove_all(root);
  return make_plan(VIBROCHUTE_SOURCE_DIR "/tests/campaign/chain.toml", VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml",
                   "smoke", root, ChainOptions{"fixed", 2});
}
}  // namespace

TEST(SlurmArray, ChainsGoAsOneArrayPerLinkPositionTaskByTask) {
  const std::string root = (fs::temp_directory_path() / "vc_slurm_unit_chain").string();
  const Plan plan = chain_plan(root);
  ASSERT_EQ(plan.chains.size(), 2u);
  const auto& c1 = plan.chains[0];
  const auto& c2 = plan.chains[1];
  ASSERT_EQ(c1.size(), 3u);
  ASSERT_EQ(c2.size(), 2u);
  const SlurmArray a = make_slurm_array({plan, plan}, options());
  EXPECT_EQ(a.cases, 4);
  ASSERT_EQ(a.tasks.size(), 4u);
  ASSERT_EQ(a.stages.size(), 3u);
  const auto dirs = [](const SlurmStage& s) {
    std::vector<std::pair<int, std::string>> out;
    for (const auto& [i, t] : s.tasks) out.emplace_back(i, t.dir);
    return out;
  };
  using V = std::vector<std::pair<int, std::string>>;
  EXPECT_EQ(dirs(a.stages[0]), (V{{1, c1[0]}, {2, c2[0]}})) << "both chains start from the shared fixed base";
  EXPECT_EQ(dirs(a.stages[1]), (V{{1, c1[1]}, {2, c2[1]}}));
  EXPECT_EQ(dirs(a.stages[2]), (V{{1, c1[2]}}));
  EXPECT_EQ(a.stages[0].script_path, a.script_path);
  EXPECT_EQ(a.stages[2].script_path, a.out_dir + "/array-3.sbatch");
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string& s = a.stages[k].script;
    EXPECT_TRUE(has_line(s, k == 2 ? "#SBATCH --array=1" : "#SBATCH --array=1-2")) << k;
    EXPECT_EQ(has_line(s, "#SBATCH --kill-on-invalid-dep=yes"), k > 0) << k;
    EXPECT_TRUE(has_line(s, "wait_for_lock=1")) << "a shared start must be waited for, not left: stage " << k;
    EXPECT_TRUE(has_line(s, "read -r dir base <<<\"${tasks[task]}\"")) << k;
    EXPECT_TRUE(has_line(s, "  [1]='" + c1[k] + " " + root + "/bases/" + plan.cases[0].base_id + ".h5'")) << k;
  }
  EXPECT_TRUE(has_line(a.script, "#SBATCH --job-name=vibrochute-chain-test.smoke"));
  EXPECT_TRUE(has_line(a.stages[1].script, "#SBATCH --job-name=vibrochute-chain-test.smoke.2"));
  // Without chains the script is the one array it always was.
  const Plan cold = make_plan(VIBROCHUTE_SOURCE_DIR "/tests/campaign/chain.toml",
                              VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml", "smoke", root, ChainOptions{"off", 0});
  const SlurmArray b = make_slurm_array({cold}, options());
  EXPECT_TRUE(b.stages.empty());
  EXPECT_TRUE(has_line(b.script, "wait_for_lock=0"));
  EXPECT_TRUE(has_line(b.script, "#SBATCH --array=1-4"));
}

TEST(SlurmArray, AFinishedChainIsLeftOutAndAStaleLinkIsNot) {
  const std::string root = (fs::temp_directory_path() / "vc_slurm_unit_chain_done").string();
  const Plan plan = chain_plan(root);
  const auto& c2 = plan.chains[1];
  // Chain 2 finished: its fixed base and its link, which started from that base's final state.
  const auto finish = [](const std::string& dir, const std::string& digest, const std::string& from_digest) {
    fs::create_directories(dir);
    auto f = H5File::create(run_file(dir));
    f.group("/final");
    f.attr("/final", "digest", digest);
    if (!from_digest.empty()) f.attr("/", "from_digest", from_digest);
  };
  finish(c2[0], "base-state", "");
  finish(c2[1], "f2-state", "base-state");
  SlurmArray a = make_slurm_array({plan}, options());
  EXPECT_EQ(a.done, 2);
  ASSERT_EQ(a.stages.size(), 3u);
  ASSERT_EQ(a.stages[1].tasks.size(), 1u) << "only chain 1 is left";
  EXPECT_EQ(a.stages[1].tasks[0].second.dir, plan.chains[0][1]);
  EXPECT_EQ(a.stages[0].tasks[0].second.dir, c2[0]) << "chain 1 starts from the finished base: a task that skips";
  // The base's final state changed since f = 2 started from it: f = 2 is stale and runs again.
  finish(c2[1], "f2-state", "another-state");
  EXPECT_EQ(case_state(plan.cases[2]), CaseState::stale);
  a = make_slurm_array({plan}, options());
  EXPECT_EQ(a.done, 1);
  ASSERT_EQ(a.stages.size(), 3u);
  ASSERT_EQ(a.stages[1].tasks.size(), 2u);
  EXPECT_EQ(a.stages[1].tasks[1].second.dir, c2[1]);
}
