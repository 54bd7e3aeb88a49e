// CSV transitions: round trip, the column convention, and every error naming file, line, column.
#include "safepilco/envs/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace safepilco::envs {
namespace {

TransitionDataset parse(const std::string& text, const CsvReadOptions& options = {}) {
  std::istringstream in(text);
  return parse_transitions_csv(in, "data.csv", options);
}

// Expects a DataError with exactly this line and column and a message containing `what`.
void expect_error(const std::string& text, long line, const std::string& column, const std::string& what,
                  const CsvReadOptions& options = {}) {
  try {
    parse(text, options);
    FAIL() << "no DataError for:\n" << text;
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "data.csv");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

const char kHeader[] = "episode,x0,x1,u0,xn0,xn1\n";

TEST(Csv, ReadsTheDefaultConvention) {
  const TransitionDataset data = parse(std::string(kHeader) +
                                       "0,1,2,0.5,1.5,2.5\n"
                                       "0,1.5,2.5,-0.5,1,3\n"
                                       "1,0,0,1e-3,+0.1,-2E2\n");
  ASSERT_EQ(data.size(), 3);
  EXPECT_EQ(data.state_dim(), 2);
  EXPECT_EQ(data.action_dim(), 1);
  EXPECT_EQ(data[2].episode, 1);
  EXPECT_EQ(data[2].u[0], 1e-3);
  EXPECT_EQ(data[2].x_next, Eigen::Vector2d(0.1, -200.0));
}

TEST(Csv, ColumnsInAnyOrderWithCommentsBlankLinesAndCrlf) {
  const TransitionDataset data = parse(
      "# logged on the test rig\r\n"
      "xn1, u0 ,x1,episode,xn0,x0\r\n"
      "\r\n"
      "2.5,0.5,2,4,1.5,1\r\n");
  ASSERT_EQ(data.size(), 1);
  EXPECT_EQ(data[0].episode, 4);
  EXPECT_EQ(data[0].x, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(data[0].x_next, Eigen::Vector2d(1.5, 2.5));
}

TEST(Csv, ConfigurableColumnNames) {
  CsvReadOptions options;
  options.columns = {"run", "s", "a", "s_next"};
  const TransitionDataset data = parse("run,s0,a0,a1,s_next0\n0,1,2,3,4\n", options);
  EXPECT_EQ(data.action_dim(), 2);
  EXPECT_EQ(data[0].x_next[0], 4.0);
}

TEST(Csv, UnknownColumnsRejectedOrIgnored) {
  const std::string text = "episode,time,x0,u0,xn0\n0,0.1,1,2,3\n";
  expect_error(text, 1, "time", "unknown column");
  CsvReadOptions options;
  options.ignore_unknown_columns = true;
  EXPECT_EQ(parse(text, options)[0].x[0], 1.0);
}

TEST(Csv, HeaderErrors) {
  expect_error("x0,u0,xn0\n1,2,3\n", 1, "episode", "missing column");
  expect_error("episode,x0,x2,u0,xn0,xn1,xn2\n", 1, "x1", "missing column");
  expect_error("episode,x0,x1,u0,xn0\n", 1, "xn1", "missing column");
  expect_error("episode,x0,xn0\n", 1, "u0", "missing column");
  expect_error("episode,x0,x0,u0,xn0\n", 1, "x0", "duplicate column");
  expect_error("episode,x0,,u0,xn0\n", 1, "", "empty column name at position 3");
  expect_error("episode,x00,u0,xn0\n", 1, "x00", "unknown column");
  CsvReadOptions dims;
  dims.state_dim = 3;
  expect_error(std::string(kHeader) + "0,1,2,3,4,5\n", 1, "", "2 state columns (x0..), expected 3", dims);
  CsvReadOptions actions;
  actions.action_dim = 2;
  expect_error(std::string(kHeader), 1, "", "1 action columns (u0..), expected 2", actions);
  CsvReadOptions same;
  same.columns.action = "x";
  expect_error(kHeader, 0, "", "prefixes must be non-empty and distinct", same);
}

TEST(Csv, RowErrors) {
  const std::string h = kHeader;
  expect_error(h + "0,1,2,3,4\n", 2, "", "5 fields, the header has 6");
  expect_error(h + "0,1,2,3,4,5,6\n", 2, "", "7 fields, the header has 6");
  expect_error(h + "0,1,2,3,4,5\n0,1,abc,3,4,5\n", 3, "x1", "not a number: 'abc'");
  expect_error(h + "0,1,2,3,4,nan\n", 2, "xn1", "not finite");
  expect_error(h + "0,1,2,-inf,4,5\n", 2, "u0", "not finite");
  expect_error(h + "0,1,2,,4,5\n", 2, "u0", "empty value");
  expect_error(h + "0,1,2,3,4,1e999\n", 2, "xn1", "out of range");
  expect_error(h + "0,1 2,2,3,4,5\n", 2, "x0", "not a number");
  expect_error(h + "0.5,1,2,3,4,5\n", 2, "episode", "not an integer");
  expect_error(h + "-1,1,2,3,4,5\n", 2, "episode", "negative episode id");
  expect_error(h + "1,1,2,3,4,5\n2,1,2,3,4,5\n# note\n1,1,2,3,4,5\n", 5, "episode", "episode 1 after episode 2");
}

TEST(Csv, FileErrors) {
  expect_error("", 0, "", "no header line");
  expect_error("# only a comment\n\n", 0, "", "no header line");
  expect_error(kHeader, 0, "", "no data rows");
  try {
    read_transitions_csv("/nonexistent/data.csv");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/data.csv: cannot read CSV log: No such file or directory");
  }
}

TEST(Csv, MessageFormat) {
  try {
    parse(std::string(kHeader) + "0,1,x,3,4,5\n");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), "data.csv:2: column 'x1': not a number: 'x'");
  }
}

TEST(Csv, WriteReadRoundTripIsExact) {
  TransitionDataset data(3, 2);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d x = Eigen::Vector3d::Random() * 1e3;
    data.add(k / 7, x, Eigen::Vector2d::Random() / 3.0, x * (1.0 / 7.0) + Eigen::Vector3d::Constant(1e-300));
  }
  const std::string path = ::testing::TempDir() + "/envs_round_trip_" + std::to_string(::getpid()) + ".csv";
  write_transitions_csv(path, data);
  const TransitionDataset back = read_transitions_csv(path);
  ASSERT_EQ(back.size(), data.size());
  EXPECT_EQ(back.inputs(), data.inputs());
  EXPECT_EQ(back.next_states(), data.next_states());
  EXPECT_EQ(back.episode_ids(), data.episode_ids());
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "episode,x0,x1,x2,u0,u1,xn0,xn1,xn2");
  std::remove(path.c_str());
}

TEST(Csv, FailedWriteThrowsAndRewriteReplacesTheFile) {
  TransitionDataset one(1, 1);
  one.add(0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  EXPECT_THROW(write_transitions_csv("/nonexistent/dir/data.csv", one), DataError);
  TransitionDataset two = one;
  two.add(1, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  const std::string path = ::testing::TempDir() + "/envs_rewrite_" + std::to_string(::getpid()) + ".csv";
  write_transitions_csv(path, two);
  write_transitions_csv(path, one);  // a shorter file: no stale rows may remain
  EXPECT_EQ(read_transitions_csv(path).size(), 1);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace safepilco::envs
