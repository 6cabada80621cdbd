// Plot titles reach gnuplot as quoted data: no scenario text can end the string or run a command.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "fdir/monitor/results_writer.h"

namespace fdir::monitor {
namespace {

TEST(GnuplotQuoted, DoublesQuotesAndDropsSubstitutions) {
  EXPECT_EQ(GnuplotQuoted("vehicle 3"), "'vehicle 3'");
  EXPECT_EQ(GnuplotQuoted("a'b"), "'a''b'");
  EXPECT_EQ(GnuplotQuoted("x\ny\rz\t"), "'x?y?z?'");
  EXPECT_EQ(GnuplotQuoted("`id` @m"), "'?id? ?m'");
  EXPECT_EQ(GnuplotQuoted(""), "''");
}

// The attack of issue 13, fed to the real gnuplot: it must print the text, not run it.
TEST(GnuplotQuoted, InjectionIsPrintedNotRun) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "gnuplot_quoted_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const std::string attack : {"a';x=system('touch PWNED');#", "`touch PWNED`", "a'.system('touch PWNED').'",
                                   "a\nsystem('touch PWNED')", "@x"}) {
    const std::string script = "x = 'touch PWNED'\nset print 'printed.txt'\nprint " + GnuplotQuoted(attack) + "\n";
    EXPECT_EQ(RunGnuplot(script, dir.string()), 0) << attack;
    EXPECT_FALSE(std::filesystem::exists(dir / "PWNED")) << attack;
    std::ifstream printed(dir / "printed.txt");
    std::string line;
    std::getline(printed, line);
    EXPECT_EQ(line.size(), attack.size()) << attack;  // the text itself, every character kept or replaced by '?'
  }
  std::filesystem::remove_all(dir);
}

TEST(RunGnuplot, FailuresAreReported) {
  EXPECT_EQ(RunGnuplot("print 1\n", "/nonexistent/folder"), -1);
  EXPECT_NE(RunGnuplot("this is not gnuplot\n", ::testing::TempDir()), 0);
}

}  // namespace
}  // namespace fdir::monitor
