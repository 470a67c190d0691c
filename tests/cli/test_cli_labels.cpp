// Texts a user writes (policy labels, sweep labels, --vary values, run folder and file names,
// CSV column names, the names in a deep run's config) reach the gnuplot scripts as plain text:
// none of them runs a command when the plot is drawn, and the plot is still drawn.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "experiments/plot.hpp"

namespace maxinfo::testing {
namespace {

namespace fs = std::filesystem;
using experiments::gnuplot_line;
using experiments::gnuplot_quote;
using ::testing::HasSubstr;

// Every way out of a gnuplot string literal, each creating a file pwned-* in gnuplot's working
// folder (the run folder) if it ever runs: a backquote command, a shell $(...) (were the text
// ever given to a shell), closing the quote around a system() call (single or double quote),
// a backslash before a backquote, and a newline that starts gnuplot's `!` shell line.
const std::vector<std::string> kOneLine = {
    "bq `touch pwned-bq`",
    "dollar $(touch pwned-dollar)",
    "it's' . system('touch pwned-sq') . '",
    "bs \\`touch pwned-bs\\` \\",
};
const std::vector<std::string> kAnyText = {
    "dq \" . system(\"touch pwned-dq\") . \"",
    "nl\n!touch pwned-nl\nprint 'x",
    "cr\r!touch pwned-cr\tsystem \"touch pwned-sys\"",
};

std::vector<std::string> all_texts() {
  std::vector<std::string> v = kOneLine;
  v.insert(v.end(), kAnyText.begin(), kAnyText.end());
  return v;
}

// A text as a YAML double-quoted scalar.
std::string yaml_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// A text as one shell word.
std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The pwned-* files under dir and in the working folder: any is a command that ran.
std::vector<std::string> canaries(const fs::path& dir) {
  std::vector<std::string> found;
  auto look = [&](const fs::path& p) {
    if (p.filename().string().rfind("pwned", 0) == 0) found.push_back(p.string());
  };
  for (const auto& e : fs::recursive_directory_iterator(dir)) look(e.path());
  for (const auto& e : fs::directory_iterator(fs::current_path())) look(e.path());
  return found;
}

std::string tiny_bandit(const std::vector<std::string>& labels) {
  std::string yaml =
      "problem: {name: gaussian-arms}\narms: {count: 4}\nhorizon: 12\nreplicates: 2\n"
      "policies:\n";
  for (const std::string& l : labels) yaml += "  - {name: greedy, label: " + yaml_quoted(l) + "}\n";
  return yaml;
}

TEST(GnuplotQuote, WritesSingleQuotedTextOnOneLine) {
  EXPECT_EQ(gnuplot_quote("plain ± text"), "'plain ± text'");
  EXPECT_EQ(gnuplot_quote("it's"), "'it''s'");
  EXPECT_EQ(gnuplot_quote("''"), "''''''");
  EXPECT_EQ(gnuplot_quote("a `b` $(c) \\n \"d\""), "'a `b` $(c) \\n \"d\"'");
  EXPECT_EQ(gnuplot_quote("a\nb\r\tc\x7f"
                          "d\x01"),
            "'a b  c d '");
  EXPECT_EQ(gnuplot_quote(""), "''");
  EXPECT_EQ(gnuplot_line("a\nb\r\n"), "a b  ");
}

// gnuplot itself reads each quoted text back as the text (control characters as spaces), and
// runs none of the commands in them.
TEST(GnuplotQuote, GnuplotReadsTheTextBackAsWritten) {
  TempDir dir("labels-quote");
  std::string script = "set print '-'\n";
  for (const std::string& s : all_texts()) script += "print " + gnuplot_quote(s) + "\n";
  std::ofstream(dir.path() / "print.gp") << script;
  const CommandOutput r = run_shell("cd " + dir.str() + " && gnuplot print.gp");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string want;
  for (const std::string& s : all_texts()) want += gnuplot_line(s) + "\n";
  EXPECT_EQ(r.output, want);
  EXPECT_THAT(canaries(dir.path()), ::testing::IsEmpty());
}

// Policy labels (anything but , " / and newlines) in every bandit plot, drawn by the run and
// redrawn by `maxinfo plot`, in a run folder whose own name is hostile too (it titles a redraw
// without a problem name).
TEST(CliLabels, BanditPolicyLabelsRunNothing) {
  TempDir dir("labels-bandit");
  std::ofstream(dir.path() / "b.yaml") << tiny_bandit(kOneLine);
  const fs::path out = dir.path() / "run `touch pwned-dir` $(touch pwned-dir2) it's";
  const CommandOutput r = run_maxinfo("bandit --quiet --config " + dir.str("b.yaml") + " --out " +
                                      shell_word(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* png : {"regret.png", "simple_regret.png", "regret_loglog.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png;
  EXPECT_THAT(read_file(out / "regret.gp"),
              HasSubstr("'it''s'' . system(''touch pwned-sq'') . '''"));
  EXPECT_THAT(canaries(dir.path()), ::testing::IsEmpty());
  fs::remove(out / "regret.png");
  const CommandOutput redraw = run_maxinfo("plot " + shell_word(out.string()));
  ASSERT_EQ(redraw.exit_code, 0) << redraw.output;
  EXPECT_TRUE(fs::exists(out / "regret.png"));
  EXPECT_THAT(canaries(dir.path()), ::testing::IsEmpty());
}

// A sweep file's labels may be any text: quotes and line breaks included. The cells' policy
// labels are hostile too, so the report's titles (variant | method) combine both.
TEST(CliLabels, SweepLabelsRunNothing) {
  TempDir dir("labels-sweep");
  std::string labels;
  for (const std::string& l : kAnyText) labels += (labels.empty() ? "" : ", ") + yaml_quoted(l);
  std::ofstream(dir.path() / "base.yaml") << tiny_bandit({kOneLine[0], kOneLine[2]});
  std::ofstream(dir.path() / "s.yaml")
      << "command: bandit\nconfig: base.yaml\nvary:\n  horizon: [10, 11, 12]\nseeds: [0]\n"
      << "labels: [" << labels << "]\n";
  const std::string sw = dir.str("sw");
  const CommandOutput plan =
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + sw);
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  const CommandOutput run = run_maxinfo("sweep run --quiet " + sw);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const CommandOutput col = run_maxinfo("sweep collect --quiet " + sw);
  ASSERT_EQ(col.exit_code, 0) << col.output;
  EXPECT_TRUE(fs::exists(dir.path() / "sw" / "report" / "comparison.png"));
  EXPECT_THAT(read_file(dir.path() / "sw" / "report" / "comparison.gp"),
              HasSubstr("'nl !touch pwned-nl print ''x | bq `touch pwned-bq`'"));
  EXPECT_THAT(canaries(dir.path()), ::testing::IsEmpty());
}

// --vary values label the variants: here lists of policies whose YAML text and labels carry
// the commands.
TEST(CliLabels, CompareVaryValuesRunNothing) {
  TempDir dir("labels-compare");
  std::ofstream(dir.path() / "base.yaml") << tiny_bandit({"plain"});
  const std::string vary = "policies=[{name: greedy, label: " + yaml_quoted(kOneLine[0]) +
                           "}],[{name: greedy, label: " + yaml_quoted(kOneLine[2]) +
                           "}],[{name: greedy, label: " + yaml_quoted(kOneLine[1]) + "}]";
  const CommandOutput r =
      run_maxinfo("compare --quiet --base " + dir.str("base.yaml") + " --vary " + shell_word(vary) +
                  " --seeds 0 --out " + dir.str("cmp"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir.path() / "cmp" / "comparison.png"));
  EXPECT_THAT(canaries(dir.path()), ::testing::IsEmpty());
}

// A deep run folder's agent and env names title its plots, and the path of its states.csv is
// a file name in the coverage plot's `plot` command: `maxinfo plot` draws all three from a
// hand-made folder whose names and path carry the commands.
TEST(CliLabels, DeepPlotTitlesAndPathsRunNothing) {
  TempDir dir("labels-deep");
  const fs::path run = dir.path() / "deep `touch pwned-path` $(touch pwned-path2) it's" / "r";
  fs::create_directories(run);
  std::ofstream(run / "config.yaml")
      << "experiment: deep\nagent: {name: " << yaml_quoted(kOneLine[2] + " " + kAnyText[0])
      << "}\nenv: {name: " << yaml_quoted(kOneLine[0] + " " + kAnyText[1])
      << "}\nseed: 0\nsteps: 100\n";
  std::ofstream(run / "eval.csv") << "step,episode,return\n50,0,-3\n50,1,-2\n100,0,-1\n100,1,0\n";
  std::ofstream(run / "train.csv") << "step,alpha\n50,0.5\n100,0.25\n";
  std::ofstream(run / "states.csv")
      << "step,theta,theta_dot\n1,0.1,0.2\n2,-1.5,3\n50,2.5,-6\n100,0.5,1\n";
  const CommandOutput r = run_maxinfo("plot " + shell_word(run.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* png : {"learning_curve.png", "temperatures.png", "coverage.png"})
    EXPECT_TRUE(fs::exists(run / png)) << png;
  EXPECT_THAT(canaries(dir.path()), ::testing::IsEmpty());
}

// An MDP file's name titles `tabular check`'s convergence plot.
TEST(CliLabels, TabularMdpFileNameRunsNothing) {
  TempDir dir("labels-tabular");
  const fs::path mdp =
      dir.path() /
      "m `touch pwned-mdp` $(touch pwned-mdp2) it's' . system('touch pwned-mdp3') . '.yaml";
  std::ofstream(mdp) << "states: 1\nactions: 2\ngamma: 0.8\nrewards: [[1, 0.5]]\n"
                        "transitions: [[0,0,0,1],[0,1,0,1]]\n";
  const CommandOutput r = run_maxinfo("tabular check --quiet --mdp " + shell_word(mdp.string()) +
                                      " --out " + dir.str("check"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir.path() / "check" / "convergence.png"));
  EXPECT_THAT(canaries(dir.path()), ::testing::IsEmpty());
}

// A data file's column names label the GP plots' axes and titles, in one and two dimensions.
TEST(CliLabels, GpColumnNamesRunNothing) {
  TempDir dir("labels-gp");
  const std::string x1 = "x1 `touch pwned-x1`", x2 = "x2 it's' . system('touch pwned-x2') . '",
                    y = "y' . system('touch pwned-y') . ' $(touch pwned-y2)";
  {
    std::ofstream csv(dir.path() / "two.csv");
    csv << "\"" << x1 << "\",\"" << x2 << "\",\"" << y << "\"\n";
    for (int i = 0; i < 6; ++i)
      csv << 0.15 * i << "," << 0.9 - 0.13 * i << "," << (i % 3) * 0.4 - 0.2 << "\n";
  }
  {
    std::ofstream csv(dir.path() / "one.csv");
    csv << "\"" << x1 << "\",\"" << y << "\"\n";
    for (int i = 0; i < 6; ++i) csv << 0.15 * i << "," << (i % 3) * 0.4 - 0.2 << "\n";
  }
  for (const char* data : {"one.csv", "two.csv"}) {
    const std::string out = dir.str(std::string("run-") + data);
    const CommandOutput r = run_maxinfo("gp --quiet --data " + dir.str(data) + " --set " +
                                        shell_word("y=" + y) + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << data << ": " << r.output;
    EXPECT_TRUE(fs::exists(fs::path(out) / "posterior.png")) << data;
  }
  EXPECT_THAT(canaries(dir.path()), ::testing::IsEmpty());
}

}  // namespace
}  // namespace maxinfo::testing
