// `vibrochute campaign slurm` as a user meets it, without a cluster: --dry-run prints a script that
// bash accepts and writes nothing; the default writes the case files, the list and the script; bad
// input exits 2 naming the option; --submit without sbatch exits 1 saying so.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {
namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out;  // stdout
  std::string all;  // stdout and stderr
};

// Runs the binary in `dir`; stderr goes to a file so that stdout alone can be checked.
Result run(const std::string& dir, const std::string& args, const std::string& env = "") {
  const std::string err = dir + "/stderr.txt";
  const std::string cmd = "cd '" + dir + "' && " + env + " " + VIBROCHUTE_BINARY + " " + args + " 2>'" + err + "'";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  std::ifstream e(err);
  std::stringstream ss;
  ss << e.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, out + ss.str()};
}

const std::string manifest = VIBROCHUTE_SOURCE_DIR "/tests/slurm/campaign.toml";
const std::string tiers = VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml";
const std::string common = "campaign slurm " + manifest + " --tier smoke --tiers " + tiers;

std::string fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

}  // namespace

TEST(CliSlurm, DryRunPrintsAScriptBashAcceptsAndWritesNothing) {
  const auto dir = fresh_dir("vc_slurm_cli_dry");
  const auto r = run(dir, common + " --max-running 2 --dry-run");
  ASSERT_EQ(r.code, 0) << r.all;
  EXPECT_EQ(r.out.rfind("#!/bin/bash\n", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\n#SBATCH --array=1-3%2\n"), std::string::npos);
  EXPECT_NE(r.out.find("\n#SBATCH --chdir=" + dir + "\n"), std::string::npos);
  EXPECT_NE(r.all.find("3 cases, 0 finished, 3 to run"), std::string::npos) << r.all;
  EXPECT_FALSE(fs::exists(dir + "/runs")) << "--dry-run wrote files";
  std::ofstream(dir + "/array.sbatch") << r.out;
  EXPECT_EQ(std::system(("bash -n '" + dir + "/array.sbatch'").c_str()), 0);
  // Outside Slurm the script refuses to guess a task.
  FILE* pipe =
      popen(("cd '" + dir + "' && env -u SLURM_ARRAY_TASK_ID bash array.sbatch 2>&1; echo rc=$?").c_str(), "r");
  std::string outside;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) outside += buf.data();
  pclose(pipe);
  EXPECT_NE(outside.find("submit it with sbatch"), std::string::npos) << outside;
  EXPECT_NE(outside.find("rc=1"), std::string::npos) << outside;
}

TEST(CliSlurm, WritesCaseFilesListAndScript) {
  const auto dir = fresh_dir("vc_slurm_cli_write");
  const auto r = run(dir, common + " --name try --time 1:00:00");
  ASSERT_EQ(r.code, 0) << r.all;
  const auto out = dir + "/runs/slurm/try";
  ASSERT_TRUE(fs::exists(out + "/array.sbatch"));
  EXPECT_TRUE(fs::exists(out + "/logs"));
  std::ifstream list(out + "/cases.txt");
  int n = 0;
  for (std::string line; std::getline(list, line); ++n) {
    EXPECT_EQ(line.rfind("runs/smoke/", 0), 0u) << line;
    EXPECT_TRUE(fs::exists(dir + "/" + line + "/case.toml")) << line;
  }
  EXPECT_EQ(n, 3);
  std::ifstream script(out + "/array.sbatch");
  std::stringstream ss;
  ss << script.rdbuf();
  EXPECT_NE(ss.str().find("\n#SBATCH --time=01:00:00\n"), std::string::npos);
  EXPECT_NE(ss.str().find("\n#SBATCH --job-name=vibrochute-try\n"), std::string::npos);
  EXPECT_NE(r.all.find("sbatch runs/slurm/try/array.sbatch"), std::string::npos) << r.all;
  EXPECT_TRUE(fs::status(out + "/array.sbatch").permissions() != fs::perms::none);
}

TEST(CliSlurm, BadInputExitsTwoNamingTheOption) {
  const auto dir = fresh_dir("vc_slurm_cli_bad");
  const std::pair<std::string, std::string> cases[] = {
      {" --max-running many --dry-run", "--max-running"},
      {" --max-running -2 --dry-run", "--max-running"},
      {" --time 1:2:3:4 --dry-run", "--time"},
      {" --time 00:01:30 --dry-run", "--stop-before"},
      {" --stop-before 0 --dry-run", "--stop-before"},
      {" --requeue x --dry-run", "--requeue"},
      {" --partition 'a b' --dry-run", "--partition"},
      {" --dry-run --submit", "--submit"},
      {" --binary /no/such/vibrochute --dry-run", "--binary"},
  };
  for (const auto& [args, word] : cases) {
    const auto r = run(dir, common + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.all;
    EXPECT_NE(r.all.find(word), std::string::npos) << args << ": " << r.all;
  }
  const auto tier = run(dir, "campaign slurm " + manifest + " --tier nope --tiers " + tiers + " --dry-run");
  EXPECT_EQ(tier.code, 2) << tier.all;
  EXPECT_NE(tier.all.find("no such tier"), std::string::npos) << tier.all;
  const auto missing = run(dir, "campaign slurm /no/such.toml --tier smoke --tiers " + tiers + " --dry-run");
  EXPECT_EQ(missing.code, 2) << missing.all;
  EXPECT_NE(missing.all.find("/no/such.toml"), std::string::npos) << missing.all;
  EXPECT_FALSE(fs::exists(dir + "/runs")) << "refused input wrote files";
}

TEST(CliSlurm, SubmitWithoutSbatchSaysSo) {
  const auto dir = fresh_dir("vc_slurm_cli_nosbatch");
  const auto r = run(dir, common + " --submit", "PATH=/nonexistent");
  EXPECT_EQ(r.code, 1) << r.all;
  EXPECT_NE(r.all.find("sbatch not found"), std::string::npos) << r.all;
  EXPECT_FALSE(fs::exists(dir + "/runs/slurm/slurm-test.smoke/jobs.txt"));
}
