#include "hil/lib/shell_quote.hpp"

#include <gtest/gtest.h>

using hil::runner::shell_join;
using hil::runner::shell_quote;

TEST(ShellQuote, LeavesPlainWordsAlone) {
  EXPECT_EQ(shell_quote("build/bin/hil"), "build/bin/hil");
  EXPECT_EQ(shell_quote("workpiece.zeta_m=0.0025"), "workpiece.zeta_m=0.0025");
  EXPECT_EQ(shell_quote("--can"), "--can");
}

TEST(ShellQuote, QuotesWhatAShellWouldInterpret) {
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("workpiece.rigidity=\"high\""), "'workpiece.rigidity=\"high\"'");
  EXPECT_EQ(shell_quote("$HOME;rm -rf *"), "'$HOME;rm -rf *'");
  EXPECT_EQ(shell_quote("~user"), "'~user'");
}

TEST(ShellQuote, WritesASingleQuoteAsCloseEscapeReopen) {
  // What the naive '...' quoting got wrong: a ' inside the word.
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("'"), "''\\'''");
}

TEST(ShellQuote, JoinsQuotedWordsWithSpaces) {
  EXPECT_EQ(shell_join({"hil", "run", "my scenario.toml", "--set", "a.b=\"x y\""}),
            "hil run 'my scenario.toml' --set 'a.b=\"x y\"'");
  EXPECT_EQ(shell_join({}), "");
}

// The quoting survives a real shell: sh -c 'printf %s WORD' gives WORD back.
TEST(ShellQuote, ARealShellGivesTheWordBack) {
  for (const std::string word : {"it's", "a \"b\" $c `d` \\e", "", "*?[x]", "tab\there"}) {
    const std::string cmd = "printf %s " + shell_quote(word);
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string got;
    char buf[256];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) got.append(buf, n);
    ::pclose(p);
    EXPECT_EQ(got, word) << cmd;
  }
}
