#include "maxinfo/core/csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "maxinfo/core/error.hpp"

namespace {

namespace fs = std::filesystem;
using maxinfo::core::CsvWriter;
using maxinfo::core::read_csv;
using ::testing::HasSubstr;

class CsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("maxinfo_test_csv_" + std::to_string(::getpid()) + "_" + info->name() + ".csv");
  }
  void TearDown() override { fs::remove(path_); }
  void write(const std::string& text) { std::ofstream(path_, std::ios::binary) << text; }
  std::string error_reading() {
    try {
      read_csv(path_);
    } catch (const maxinfo::UsageError& e) {
      return e.what();
    }
    return "";
  }
  fs::path path_;
};

TEST_F(CsvTest, WriteReadRoundTripWithQuotes) {
  const double third = 1.0 / 3.0;
  {
    std::ofstream out(path_);
    CsvWriter w(out, {"policy", "replicate", "step", "regret", "ok"});
    w.write("eps,greedy", 0, std::int64_t{1}, third, true);
    w.write(std::string("say \"hi\""), 1u, 2L, 1e-300, false);
    w.write("multi\nline", -3, 3LL, 0.1f, true);
    EXPECT_THROW(w.row({"too", "few"}), maxinfo::Error);
  }
  const auto t = read_csv(path_);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.header, (std::vector<std::string>{"policy", "replicate", "step", "regret", "ok"}));
  EXPECT_EQ(t.rows[0][0], "eps,greedy");
  EXPECT_EQ(t.rows[1][0], "say \"hi\"");
  EXPECT_EQ(t.rows[2][0], "multi\nline");
  EXPECT_EQ(t.rows[2][1], "-3");
  EXPECT_EQ(t.rows[0][4], "true");
  const std::size_t regret = t.column("regret");
  EXPECT_EQ(maxinfo::core::parse_double_field(t, 0, regret, path_.string()), third);  // exact
  EXPECT_EQ(maxinfo::core::parse_double_field(t, 1, regret, path_.string()), 1e-300);
  EXPECT_EQ(t.rows[2][regret], "0.1");  // float written in its own shortest form
  EXPECT_EQ(t.lines, (std::vector<std::size_t>{2, 3, 4}));  // row 3 starts on line 4
}

TEST_F(CsvTest, CrlfAndTrailingBlankLines) {
  write("a,b\r\n1,2\r\n3,\"4\"\r\n\r\n\n");
  const auto t = read_csv(path_);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1], (std::vector<std::string>{"3", "4"}));
}

TEST_F(CsvTest, WrongFieldCountNamesFileAndLine) {
  write("a,b,c\n1,2,3\n4,5\n");
  EXPECT_THAT(error_reading(), HasSubstr(path_.string() + ":3: expected 3 fields, found 2"));
  write("a,b\n\"x\ny\",1\n1,2,3\n");  // a quoted line break shifts the line count
  EXPECT_THAT(error_reading(), HasSubstr(":4: expected 2 fields, found 3"));
  write("a,b\n\"open,1\n");
  EXPECT_THAT(error_reading(), HasSubstr("unterminated"));
  write("");
  EXPECT_THAT(error_reading(), HasSubstr("empty"));
}

TEST_F(CsvTest, DuplicateColumnNamesAreRefusedNamingTheColumn) {
  write("x,x,y\n1,2,3\n");
  const std::string msg = error_reading();
  EXPECT_THAT(msg, HasSubstr(path_.string() + ":1: duplicate column name 'x'"));
  EXPECT_THAT(msg, HasSubstr("columns 1 and 2"));
  write("a,b,c,b\n1,2,3,4\n");
  EXPECT_THAT(error_reading(), HasSubstr("duplicate column name 'b' (columns 2 and 4)"));
}

TEST_F(CsvTest, ADirectoryOrFifoIsNamedForWhatItIs) {
  try {
    read_csv(fs::temp_directory_path());
    FAIL();
  } catch (const maxinfo::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a directory, not a file"));
  }
  ASSERT_EQ(::mkfifo(path_.c_str(), 0600), 0);
  EXPECT_THAT(error_reading(), HasSubstr("is not a regular file (it is a FIFO)"));
}

TEST_F(CsvTest, NonNumericAndNonFiniteFields) {
  write("step,regret\n1,0.5\n2,abc\n3,nan\n4,inf\n");
  const auto t = read_csv(path_);
  const std::string f = path_.string();
  EXPECT_EQ(maxinfo::core::parse_double_field(t, 0, 1, f), 0.5);
  try {
    maxinfo::core::parse_double_field(t, 1, 1, f);
    FAIL();
  } catch (const maxinfo::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr(f + ":3:2 'regret': 'abc' is not a number"));
  }
  try {
    maxinfo::core::parse_double_field(t, 2, 1, f);
    FAIL();
  } catch (const maxinfo::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr(f + ":4:2 'regret': 'nan' is not finite"));
  }
  EXPECT_THROW(maxinfo::core::parse_double_field(t, 3, 1, f), maxinfo::UsageError);
  try {
    t.column("regert");
    FAIL();
  } catch (const maxinfo::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'regert'"));
    EXPECT_THAT(e.what(), HasSubstr("step, regret"));
  }
}

}  // namespace

namespace {

// What spreadsheet programs write: a UTF-8 byte order mark, CR-only (old Mac) or CRLF line
// ends, and a space after each comma of the header, all read as the plain file.
TEST_F(CsvTest, ByteOrderMarkCrOnlyLineEndsAndSpacesInTheHeaderAreAccepted) {
  for (const std::string& text :
       {std::string("\xEF\xBB\xBFx, y\n1, 2\n3, 4\n"), std::string("x,y\r1,2\r3, 4\r"),
        std::string("\xEF\xBB\xBF x ,\ty\r\n1,2\r\n3,4\r\n"), std::string("x,y\r1,2\r3,4")}) {
    write(text);
    const auto t = read_csv(path_);
    EXPECT_EQ(t.header, (std::vector<std::string>{"x", "y"})) << text;
    ASSERT_EQ(t.rows.size(), 2u) << text;
    EXPECT_EQ(t.column("y"), 1u);
    EXPECT_EQ(maxinfo::core::parse_double_field(t, 1, 1, path_.string()), 4.0) << text;
  }
  // Line numbers count CR-only line ends.
  write("x,y\r1,2\r3,4\r\r");
  const auto t = read_csv(path_);
  EXPECT_EQ(t.lines, (std::vector<std::size_t>{2, 3}));
  write("x,y\r1,2\r3\r");
  EXPECT_THAT(error_reading(), HasSubstr(path_.string() + ":3: expected 2 fields, found 1"));
  // Names that differ only by spaces are the same name.
  write("x, x\n1,2\n");
  EXPECT_THAT(error_reading(), HasSubstr("duplicate column name 'x'"));
}

}  // namespace
