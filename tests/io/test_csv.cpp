// Trajectory CSV (vkc/io/csv.hpp, issue #16 D11): quoting and refusal of names, non-finite values, unwritable
// paths, and the reader: a bit-identical round trip and malformed inputs refused naming line and column.
#include <catch2/catch.hpp>

#include "vkc/io/csv.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using Catch::Contains;

std::filesystem::path tempDir() {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("vkc_test_csv_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Random doubles over many magnitudes, with negative zero, subnormals and extremes mixed in.
Eigen::MatrixXd randomTrajectory(std::mt19937_64& rng, int T, int n) {
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-300, 300);
  Eigen::MatrixXd M(T, n);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < n; ++j) M(t, j) = std::ldexp(mant(rng), expo(rng));
  M(0, 0) = -0.0;
  M(0, 1) = std::numeric_limits<double>::denorm_min();
  M(1, 0) = std::numeric_limits<double>::max();
  M(1, 1) = -std::numeric_limits<double>::min();
  M(2, 0) = 0.1;
  M(2, 1) = 1.0 / 3.0;
  return M;
}

}  // namespace

TEST_CASE("csv: names with commas or quotes are quoted per RFC 4180, line breaks refused", "[io][csv]") {
  const Eigen::MatrixXd M = Eigen::MatrixXd::Zero(1, 3);
  const std::string text = vkc::trajectoryCsv({"a,b", "say \"hi\"", "plain"}, M);
  CHECK(text == "step,\"a,b\",\"say \"\"hi\"\"\",plain\n0,0,0,0\n");
  const vkc::TrajectoryCsv back = vkc::parseTrajectoryCsv(text);
  CHECK(back.names == std::vector<std::string>{"a,b", "say \"hi\"", "plain"});
  CHECK_THROWS_AS(vkc::trajectoryCsv({"ok", "c\nd"}, Eigen::MatrixXd::Zero(1, 2)), vkc::InvalidArgument);
  CHECK_THROWS_WITH(vkc::trajectoryCsv({"ok", "c\nd"}, Eigen::MatrixXd::Zero(1, 2)),
                    Contains("column 3") && Contains("line break"));
  CHECK_THROWS_WITH(vkc::trajectoryCsv({"c\rd"}, Eigen::MatrixXd::Zero(1, 1)), Contains("column 2"));
  CHECK_THROWS_WITH(vkc::trajectoryCsv({"a"}, Eigen::MatrixXd::Zero(1, 2)), Contains("1 names for 2 columns"));
}

TEST_CASE("csv: NaN and infinite values are refused naming row and column", "[io][csv]") {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3, 2);
  M(2, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(vkc::trajectoryCsv({"x", "y"}, M), vkc::InvalidArgument);
  CHECK_THROWS_WITH(vkc::trajectoryCsv({"x", "y"}, M), Contains("row 2") && Contains("column 3 ('y')") &&
                                                           Contains("nan"));
  M(2, 1) = 0.0;
  M(1, 0) = -std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(vkc::trajectoryCsv({"x", "y"}, M), Contains("row 1") && Contains("column 2 ('x')"));
  const std::filesystem::path f = tempDir() / "nan.csv";
  CHECK_THROWS_AS(vkc::writeTrajectoryCsv(f.string(), {"x", "y"}, M), vkc::InvalidArgument);
  CHECK_FALSE(std::filesystem::exists(f));  // nothing is written
}

TEST_CASE("csv: a path under a file is a vkc::RuntimeError, not a filesystem_error", "[io][csv]") {
  const std::filesystem::path dir = tempDir();
  const std::filesystem::path file = dir / "plain_file";
  std::ofstream(file) << "x";
  const std::string bad = (file / "x.csv").string();
  CHECK_THROWS_AS(vkc::writeTrajectoryCsv(bad, {"a"}, Eigen::MatrixXd::Zero(1, 1)), vkc::RuntimeError);
  CHECK_THROWS_WITH(vkc::writeTrajectoryCsv(bad, {"a"}, Eigen::MatrixXd::Zero(1, 1)),
                    Contains("cannot create the folder") && Contains("plain_file"));
  CHECK_THROWS_AS(vkc::writeTrajectoryCsv("/etc/passwd/x.csv", {"a"}, Eigen::MatrixXd::Zero(1, 1)),
                  vkc::RuntimeError);
  CHECK_THROWS_AS(vkc::readTrajectoryCsv((dir / "missing.csv").string()), vkc::RuntimeError);
  CHECK_THROWS_WITH(vkc::readTrajectoryCsv(dir.string()), Contains("is a folder"));
}

TEST_CASE("csv: write then read is bit-identical on random data", "[io][csv]") {
  std::mt19937_64 rng(20261218);
  const std::filesystem::path dir = tempDir() / "nested" / "deeper";
  for (int trial = 0; trial < 5; ++trial) {
    const int T = 3 + 7 * trial, n = 2 + trial;
    const Eigen::MatrixXd M = randomTrajectory(rng, T, n);
    std::vector<std::string> names;
    for (int j = 0; j < n; ++j) names.push_back("joint_" + std::to_string(j) + (j == 1 ? ",odd \"name\"" : ""));
    const std::string path = (dir / ("traj_" + std::to_string(trial) + ".csv")).string();
    vkc::writeTrajectoryCsv(path, names, M);
    const vkc::TrajectoryCsv back = vkc::readTrajectoryCsv(path);
    CAPTURE(trial);
    CHECK(back.names == names);
    REQUIRE(back.trajectory.rows() == T);
    REQUIRE(back.trajectory.cols() == n);
    int mismatches = 0;
    for (int t = 0; t < T; ++t)
      for (int j = 0; j < n; ++j) mismatches += bits(back.trajectory(t, j)) != bits(M(t, j));
    CHECK(mismatches == 0);
    // 17 significant digits round-trip too; 6 do not.
    CHECK(vkc::parseTrajectoryCsv(vkc::trajectoryCsv(names, M, 17)).trajectory == M);
    CHECK_FALSE(vkc::parseTrajectoryCsv(vkc::trajectoryCsv(names, M, 6)).trajectory == M);
  }
  CHECK(vkc::trajectoryCsv({"a"}, Eigen::MatrixXd::Constant(1, 1, 0.1)) == "step,a\n0,0.1\n");  // shortest form
  // Empty trajectory and CRLF line ends.
  const vkc::TrajectoryCsv empty = vkc::parseTrajectoryCsv(vkc::trajectoryCsv({"a", "b"}, Eigen::MatrixXd(0, 2)));
  CHECK(empty.names.size() == 2);
  CHECK(empty.trajectory.rows() == 0);
  const vkc::TrajectoryCsv crlf = vkc::parseTrajectoryCsv("step,a\r\n0,1.5\r\n1,-2\r\n");
  REQUIRE(crlf.trajectory.rows() == 2);
  CHECK(crlf.trajectory(1, 0) == -2.0);
  CHECK_THROWS_AS(vkc::trajectoryCsv({"a"}, Eigen::MatrixXd::Zero(1, 1), 18), vkc::InvalidArgument);
}

TEST_CASE("csv: malformed input is refused naming the source, line and column", "[io][csv]") {
  auto parse = [](const std::string& text) { return vkc::parseTrajectoryCsv(text, "t.csv"); };
  CHECK_THROWS_AS(parse(""), vkc::InvalidArgument);
  CHECK_THROWS_WITH(parse(""), Contains("t.csv: empty"));
  CHECK_THROWS_WITH(parse("time,a\n0,1\n"), Contains("t.csv:1, column 1") && Contains("'step'") &&
                                                Contains("got 'time'"));
  CHECK_THROWS_WITH(parse("step,a,b\n0,1,2\n1,3\n"), Contains("t.csv:3:") && Contains("expected 3 fields") &&
                                                         Contains("got 2"));
  CHECK_THROWS_WITH(parse("step,a,b\n0,1,2,4\n"), Contains("t.csv:2:") && Contains("got 4"));
  CHECK_THROWS_WITH(parse("step,a,b\n0,1,2\n1,3,4x\n"), Contains("t.csv:3, column 3 ('b')") && Contains("'4x'"));
  CHECK_THROWS_WITH(parse("step,a\n0,nan\n"), Contains("t.csv:2, column 2 ('a')") && Contains("finite"));
  CHECK_THROWS_WITH(parse("step,a\n0,inf\n"), Contains("t.csv:2, column 2"));
  CHECK_THROWS_WITH(parse("step,a\n0, 1\n"), Contains("t.csv:2, column 2"));  // no spaces
  CHECK_THROWS_WITH(parse("step,a\n0,\n"), Contains("t.csv:2, column 2"));    // empty value
  CHECK_THROWS_WITH(parse("step,a\n0,1e999\n"), Contains("t.csv:2, column 2"));  // overflow
  CHECK_THROWS_WITH(parse("step,a\n0,1\n2,1\n"), Contains("t.csv:3, column 1 (step): expected 1") &&
                                                     Contains("got '2'"));
  CHECK_THROWS_WITH(parse("step,a\n1,1\n"), Contains("t.csv:2, column 1 (step): expected 0"));
  CHECK_THROWS_WITH(parse("step,a\n0.5,1\n"), Contains("t.csv:2, column 1 (step)"));
  CHECK_THROWS_WITH(parse("step,a\n0,1\n\n1,2\n"), Contains("t.csv:3: empty line"));
  CHECK_THROWS_WITH(parse("step,\"a\n0,1\n"), Contains("t.csv:1: header") && Contains("not closed"));
  CHECK_THROWS_WITH(parse("step,a\"b\n0,1\n"), Contains("t.csv:1: header") && Contains("column 2"));
  // A file: its path is the source.
  const std::string path = (tempDir() / "ragged.csv").string();
  std::ofstream(path) << "step,a\n0,1\n1\n";
  CHECK_THROWS_WITH(vkc::readTrajectoryCsv(path), Contains(path + ":3:"));
}
