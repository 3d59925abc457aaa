// shell_quote / shell_command: each argument reaches the program unchanged
// through /bin/sh -c, whatever characters it holds.
#include "drivers/process/shell_quote.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/process/child_process.hpp"

namespace hil::process {
namespace {

TEST(ShellQuote, WrapsInSingleQuotesAndEscapesEmbeddedOnes) {
  EXPECT_EQ(shell_quote("plain"), "plain");  // nothing special: left as typed
  EXPECT_EQ(shell_quote("build/bin/hil"), "build/bin/hil");
  EXPECT_EQ(shell_quote("workpiece.zeta_m=0.0025"), "workpiece.zeta_m=0.0025");
  EXPECT_EQ(shell_quote("workpiece.rigidity=\"high\""), "'workpiece.rigidity=\"high\"'");
  EXPECT_EQ(shell_quote("$HOME;rm -rf *"), "'$HOME;rm -rf *'");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("'"), "''\\'''");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
}

TEST(ShellCommand, JoinsQuotedWords) {
  EXPECT_EQ(shell_command({"ls", "-l", "my dir"}), "ls -l 'my dir'");
  EXPECT_EQ(shell_command({}), "");
}

// Through a real shell: printf prints each argument in <>, so splitting,
// expansion or a lost empty argument would show.
TEST(ShellQuote, ArgumentsSurviveTheShellUnchanged) {
  const std::vector<std::string> args = {"with space", "it's", "\"double\"", "$HOME", "`id`",
                                         "", "a\\b", "*", "; exit 7", "new\nline", "-n"};
  std::vector<std::string> argv = {"printf", "<%s>"};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto r = run({"/bin/sh", "-c", shell_command(argv)});
  ASSERT_EQ(r.status, 0) << r.output;
  std::string expected;
  for (const auto& a : args) expected += "<" + a + ">";
  EXPECT_EQ(r.output, expected);
}

}  // namespace
}  // namespace hil::process
