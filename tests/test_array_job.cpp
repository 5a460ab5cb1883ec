// The sbatch script of `rheo-campaign array`: array range and throttle, resources, the
// task command, and shell quoting of every user string (checked by running bash on it).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "scale/array_job.h"
#include "scale/shell_quote.h"

namespace rheo {
namespace {

// What bash makes of `printf '%s\n' WORD`: the word after quote removal.
std::string bash_echo(const std::string& word) {
  const std::string path = testing::TempDir() + "/quote_test.sh";
  std::ofstream(path) << "printf '%s' " << word << "\n";
  FILE* pipe = popen(("bash " + path).c_str(), "r");
  std::string out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  pclose(pipe);
  return out;
}

TEST(ShellQuote, PlainWordsStayAsTheyAre) {
  EXPECT_EQ(shell_quote("/scratch/user/run.db"), "/scratch/user/run.db");
  EXPECT_EQ(shell_quote("a_b-c.d:e+f"), "a_b-c.d:e+f");
}

TEST(ShellQuote, EverythingElseIsOneSingleQuotedWord) {
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("-rf"), "'-rf'");
  EXPECT_EQ(shell_quote("x=1"), "'x=1'");
}

TEST(ShellQuote, BashReadsBackTheExactText) {
  for (const std::string text :
       {"plain", "with space", "it's", "$(touch /tmp/pwned)", "`id`", "a\"b", "back\\slash",
        "semi;colon && rm -rf /", "*glob?", "tab\there", "$HOME", "'", "''", "new\nline", "-n"}) {
    EXPECT_EQ(bash_echo(shell_quote(text)), text) << text;
  }
}

ArrayJobOptions options() {
  ArrayJobOptions o;
  o.executable = "/opt/rheo/bin/rheo-campaign";
  o.spec_path = "/home/u/my campaign/spec.json";
  o.db_path = "/scratch/u/it's.db";
  o.output_dir = "/scratch/u/logs";
  o.points = 10;
  return o;
}

TEST(ArrayJob, TaskCountAndRange) {
  EXPECT_EQ(array_task_count(10, 1), 10u);
  EXPECT_EQ(array_task_count(10, 3), 4u);
  EXPECT_EQ(array_task_count(9, 3), 3u);
  EXPECT_EQ(array_task_count(0, 3), 1u);
  EXPECT_THROW(array_task_count(5, 0), std::invalid_argument);
  EXPECT_EQ(array_range(4, std::nullopt), "0-3");
  EXPECT_EQ(array_range(4, 2), "0-3%2");
  EXPECT_EQ(array_range(1, std::nullopt), "0-0");
}

TEST(ArrayJob, ScriptHasTheDirectivesAndTheTaskCommand) {
  auto o = options();
  o.points_per_task = 3;
  o.ranks_per_point = 2;
  o.time_limit = "01:30:00";
  o.partition = "short";
  o.max_running = 2;
  const std::string s = render_sbatch_script(o);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(s.find("#SBATCH --array=0-3%2\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --ntasks=2\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --signal=B:TERM@120\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --time=01:30:00\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --partition=short\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --output=/scratch/u/logs/slurm-%A_%a.out\n"), std::string::npos);
  EXPECT_NE(s.find("exec /opt/rheo/bin/rheo-campaign run '/home/u/my campaign/spec.json' "
                   "--db '/scratch/u/it'\\''s.db' --task-store --task \"$SLURM_ARRAY_TASK_ID\" "
                   "--of 4 --ranks-per-point 2 --quiet\n"),
            std::string::npos)
      << s;
}

TEST(ArrayJob, OptionalDirectivesAreLeftOut) {
  const std::string s = render_sbatch_script(options());
  EXPECT_NE(s.find("#SBATCH --array=0-9\n"), std::string::npos);
  EXPECT_EQ(s.find("--time"), std::string::npos);
  EXPECT_EQ(s.find("--partition"), std::string::npos);
}

TEST(ArrayJob, AnOutputFolderThatNeedsQuotingFallsBackToSlurmsDefault) {
  auto o = options();
  o.output_dir = "/scratch/my logs";
  EXPECT_EQ(render_sbatch_script(o).find("--output"), std::string::npos);
}

TEST(ArrayJob, MalformedOptionsAreRefused) {
  auto o = options();
  o.time_limit = "1:00:00; rm -rf ~";
  EXPECT_THROW(render_sbatch_script(o), std::invalid_argument);
  o = options();
  o.partition = "a b";
  EXPECT_THROW(render_sbatch_script(o), std::invalid_argument);
  o = options();
  o.db_path = "/x\n#SBATCH --exclusive";
  EXPECT_THROW(render_sbatch_script(o), std::invalid_argument);
  o = options();
  o.max_running = 0;
  EXPECT_THROW(render_sbatch_script(o), std::invalid_argument);
  for (const char* ok : {"10", "1-00:00:00", "00:05:00", "2-12"}) {
    o = options();
    o.time_limit = ok;
    EXPECT_NO_THROW(render_sbatch_script(o)) << ok;
  }
}

TEST(SbatchScript, StopSignalOnlyWhenTheLimitLeavesRoomForIt) {
  EXPECT_DOUBLE_EQ(time_limit_minutes("90"), 90);
  EXPECT_DOUBLE_EQ(time_limit_minutes("05:30"), 5.5);
  EXPECT_DOUBLE_EQ(time_limit_minutes("01:30:00"), 90);
  EXPECT_DOUBLE_EQ(time_limit_minutes("2-12"), 2 * 1440 + 12 * 60);
  EXPECT_DOUBLE_EQ(time_limit_minutes("1-00:10"), 1440 + 10);
  EXPECT_DOUBLE_EQ(time_limit_minutes("1-00:00:30"), 1440.5);
  ArrayJobOptions o;
  o.executable = "/opt/rheo-campaign";
  o.spec_path = "/s.json";
  o.db_path = "/d.db";
  o.points = 2;
  o.time_limit = "00:09:00";  // Slurm may signal a minute early: none
  EXPECT_EQ(render_sbatch_script(o).find("--signal"), std::string::npos);
  o.time_limit = "00:10:00";
  EXPECT_NE(render_sbatch_script(o).find("#SBATCH --signal=B:TERM@120\n"), std::string::npos);
  o.time_limit.clear();  // the partition's limit, hours as a rule
  EXPECT_NE(render_sbatch_script(o).find("#SBATCH --signal=B:TERM@120\n"), std::string::npos);
}

}  // namespace
}  // namespace rheo
