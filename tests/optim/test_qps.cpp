// The QPS reader of vkc_qp_bench (tests/optim/qps_reader.hpp) on the two hand-written files of tests/data/qp, whose
// optima are known in closed form, and on malformed files: each error names the line and what was expected.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <random>
#include <fstream>
#include <string>

#include "qps_reader.hpp"
#include "vkc/optim/qp.hpp"

namespace {

std::string qpsData(const std::string& name) { return std::string(VKC_TEST_DATA_DIR) + "/qp/" + name; }

// The reader's error on a file holding `text`.
std::string qpsError(const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("vkc_test_qps_" + std::to_string(std::random_device{}()) + ".qps"))
          .string();
  std::ofstream(path) << text;
  std::string what;
  try {
    (void)vkc::testing::readQps(path);
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  std::remove(path.c_str());
  return what;
}

}  // namespace

TEST_CASE("QPS reader: HS21 has the known optimum x = (2, 0), objective 0.04 without the constant",
          "[optim][qp][qps]") {
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("HS21.QPS"));
  REQUIRE(p.q.size() == 2);
  REQUIRE(p.A.rows() == 3);  // the row R1 and one bound row per bounded column
  CHECK(p.P.coeff(0, 0) == Approx(0.02));
  CHECK(p.P.coeff(1, 1) == Approx(2.0));
  CHECK(p.l[0] == Approx(10.0));
  CHECK(std::isinf(p.u[0]));
  CHECK(p.l[1] == Approx(2.0));
  CHECK(p.u[1] == Approx(50.0));
  const vkc::QpResult r = vkc::solveQp(p);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.x[0] == Approx(2.0).margin(1e-5));
  CHECK(r.x[1] == Approx(0.0).margin(1e-5));
  CHECK(r.objective == Approx(0.04).margin(1e-6));
}

TEST_CASE("QPS reader: DEGLP3 (a dependent equality, a ranged row, a free column) solves to -3",
          "[optim][qp][qps]") {
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("DEGLP3.QPS"));
  REQUIRE(p.q.size() == 3);
  CHECK(p.P.nonZeros() == 0);
  // E1, E2, R (ranged: x1 - x2 in [0, 1]), G3, then the bound rows of x1 and x2 (x3 is free: none)
  REQUIRE(p.A.rows() == 6);
  CHECK(p.l[2] == Approx(0.0));
  CHECK(p.u[2] == Approx(1.0));
  const vkc::QpResult r = vkc::solveQp(p);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.objective == Approx(-3.0).margin(1e-5));
  CHECK(r.x[2] == Approx(-1.0).margin(1e-5));
  CHECK(r.x[0] + r.x[1] == Approx(3.0).margin(1e-5));
  CHECK(r.x[0] - r.x[1] >= -1e-5);
  CHECK(r.x[0] - r.x[1] <= 1.0 + 1e-5);
}

TEST_CASE("QPS reader: a malformed file names the line and what was expected", "[optim][qp][qps][bad]") {
  const std::string head = "NAME T\nROWS\n N  OBJ\n G  R1\nCOLUMNS\n";
  CHECK(qpsError(head + "    X1  R1  ten\nENDATA\n") == "line 6: expected a number, got 'ten'");
  CHECK(qpsError(head + "    X1  R9  1.0\nENDATA\n") == "line 6: unknown row 'R9'");
  CHECK(qpsError(head + "    X1  R1  1.0\nBOUNDS\n UP BND  X7  1.0\nENDATA\n") == "line 8: unknown column 'X7'");
  CHECK(qpsError(head + "    X1  R1  1.0\nBOUNDS\n XX BND  X1  1.0\nENDATA\n") ==
        "line 8: unknown bound type 'XX'");
  CHECK(qpsError(head + "    X1  R1  1.0\nSOS\n S1 SOS  X1  1\nENDATA\n") == "line 8: unsupported section 'SOS'");
  CHECK(qpsError("NAME T\nROWS\n N\n") == "line 3: ROWS expects TYPE NAME");
  CHECK_THROWS_WITH(vkc::testing::readQps(qpsData("NO_SUCH_FILE.QPS")), Catch::Contains("cannot open"));
}
