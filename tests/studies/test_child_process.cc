// Child processes start from an argument vector: hostile paths (quotes, ;, $(...), newlines)
// are names, never commands.
#include "studies/child_process.h"

#include <gtest/gtest.h>

#include <csignal>

#include <filesystem>

namespace fs = std::filesystem;
using softimpact::studies::on_path;
using softimpact::studies::run_program;

namespace {
std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("softimpact_child_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}
} // namespace

TEST(ChildProcess, ReturnsTheExitStatusAndFailsCleanlyOnAMissingProgram) {
  EXPECT_EQ(run_program({"sh", "-c", "exit 3"}), 3);
  EXPECT_EQ(run_program({"true"}), 0);
  EXPECT_EQ(run_program({"softimpact-no-such-program"}), softimpact::studies::not_started);
  EXPECT_EQ(run_program({}), softimpact::studies::not_started);
  EXPECT_TRUE(on_path("sh"));
  EXPECT_FALSE(on_path("softimpact-no-such-program"));
  EXPECT_FALSE(on_path("/bin/sh")); // a path is not a name to look up
}

TEST(ChildProcess, SaysHowAChildEnded) {
  // A child ended by a signal is told apart from one that exited or never started.
  const int killed = run_program({"sh", "-c", "kill -KILL $$"});
  EXPECT_EQ(killed, -SIGKILL);
  EXPECT_EQ(softimpact::studies::how_it_ended(killed), "killed by signal 9 (Killed)");
  EXPECT_EQ(softimpact::studies::how_it_ended(3), "exit 3");
  EXPECT_EQ(softimpact::studies::how_it_ended(run_program({"softimpact-no-such-program"})),
            "could not start");
}

TEST(ChildProcess, HostileArgumentsAreNamesNotCommands) {
  const std::string d = fresh_dir("hostile");
  // Run in d: a shell would create d/pwned, d/pwned2, d/pwned3.
  const std::string name = "a'; touch pwned; '$(touch pwned2)`touch pwned3`\nb\"c";
  ASSERT_EQ(run_program({"touch", name}, d), 0);
  EXPECT_TRUE(fs::exists(d + "/" + name));
  EXPECT_FALSE(fs::exists(d + "/pwned"));
  EXPECT_FALSE(fs::exists(d + "/pwned2"));
  EXPECT_FALSE(fs::exists(d + "/pwned3"));
}

TEST(ChildProcess, RunsInTheGivenDirectoryAndCanBeQuiet) {
  const std::string d = fresh_dir("cwd");
  const std::string odd = d + "/dir; $(x)";
  fs::create_directories(odd);
  ASSERT_EQ(run_program({"touch", "here"}, odd, true), 0);
  EXPECT_TRUE(fs::exists(odd + "/here"));
  EXPECT_EQ(run_program({"ls", "softimpact-no-such-file"}, odd, true), 2); // quiet, still counted
}
