// vkc_qp_bench: run vkc::QpSolver on a folder of QPS files (free MPS with QUADOBJ / QMATRIX, e.g. the
// Maros-Meszaros set) or on the generated hard families of tests/optim/qp_hard_problems.hpp, and judge every run
// with the qpbenchmark rules: success = the solver says Solved AND the recomputed absolute primal residual
// ||Ax - Pi(Ax)||, dual residual ||Px + q + A'y|| and duality gap |x'Px + q'x + u'y+ + l'y-| are below tol.
//
//   vkc_qp_bench DIR|--generated|--generated-large|--mm-like [--method prox|ipm|admm] [--settings default|high|low]
//                [--eps-abs E] [--eps-rel E] [--tol T] [--time-limit S] [--max-iter N] [--only NAME_PART] [--log]
//                [--q-variant]
//
// --mm-like: the problems of tests/optim/qp_mm_like.hpp (formulas of Maros-Meszaros problems at our sizes, judged
// by the residual rules only). --q-variant (with DIR): each file's problem with a sparse rank-deficient P added.
//
// --settings: default (solver defaults, tol 1), high (eps_abs 1e-9, eps_rel 0, tol 1e-9), low (eps_abs 1e-3,
// eps_rel 0, tol 1e-3), as qpbenchmark. Prints one line per problem (status, method, iterations, residuals, gap,
// time, verdict) and the success rate; a "FALSE SUCCESS" verdict is a Solved status that fails the recomputed check.
// On the generated set, problems known to be infeasible succeed when the status names the right infeasibility and
// the certificate passes the test-side check; a wrong certificate is counted.
#include "../tests/optim/qp_hard_problems.hpp"
#include "../tests/optim/qp_mm_like.hpp"
#include "../tests/optim/qps_reader.hpp"
#include "vkc/optim/qp.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using vkc::testing::hard::HardQp;
using vkc::testing::hard::Known;

struct Options {
  std::string source, only;
  bool q_variant = false;
  vkc::QpSettings settings;
  double tol = 1.0;
};

struct Tally {
  int runs = 0, success = 0, false_success = 0, wrong_certificate = 0;
  double time = 0.0;
};

// from_file: nothing is known of the problem (a QPS/MPS file), so an infeasibility status is judged by its
// certificate alone; the generated problems say what they are.
void run(const std::string& name, const std::string& family, const vkc::QpProblem& p, Known known, bool from_file,
         const Options& o, Tally& all, std::map<std::string, Tally>& per_family) {
  if (!o.only.empty() && name.find(o.only) == std::string::npos) return;
  const auto t0 = std::chrono::steady_clock::now();
  const vkc::QpResult r = vkc::solveQp(p, o.settings);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const vkc::testing::hard::Check c = vkc::testing::hard::check(p, r.x, r.y);
  std::string verdict;
  bool ok = false;
  if (known == Known::Optimum) {
    const bool residuals_ok = c.prim <= o.tol && c.dual <= o.tol && c.gap <= o.tol;
    ok = r.status == vkc::QpStatus::Solved && residuals_ok;
    const bool infeasible_status =
        r.status == vkc::QpStatus::PrimalInfeasible || r.status == vkc::QpStatus::DualInfeasible;
    if (r.status == vkc::QpStatus::Solved && !residuals_ok) verdict = "FALSE SUCCESS";
    else if (infeasible_status && from_file &&
             (r.status == vkc::QpStatus::PrimalInfeasible ? vkc::testing::hard::provesPrimalInfeasible(p, r.y, r)
                                                          : vkc::testing::hard::provesDualInfeasible(p, r.x))) {
      ok = true;  // a certificate that passes the check on the unscaled data proves the file infeasible
      verdict = "success (certified infeasible)";
    } else if (infeasible_status) verdict = "WRONG CERTIFICATE";
    else verdict = ok ? "success" : "failure";
  } else {
    const bool right = known == Known::PrimalInfeasible ? r.status == vkc::QpStatus::PrimalInfeasible
                                                        : r.status == vkc::QpStatus::DualInfeasible;
    const bool proven = known == Known::PrimalInfeasible ? vkc::testing::hard::provesPrimalInfeasible(p, r.y, r)
                                                         : vkc::testing::hard::provesDualInfeasible(p, r.x);
    ok = right && proven;
    if (r.status == vkc::QpStatus::Solved) verdict = "FALSE SUCCESS";
    else if (right && !proven) verdict = "WRONG CERTIFICATE";
    else verdict = ok ? "success" : "failure";
  }
  Tally& f = per_family[family];
  for (Tally* t : {&all, &f}) {
    ++t->runs;
    t->success += ok;
    t->false_success += verdict == "FALSE SUCCESS";
    t->wrong_certificate += verdict == "WRONG CERTIFICATE";
    t->time += wall;
  }
  std::printf("%-24s n=%-6ld m=%-6ld %-17s %-22s it=%-4d fact=%-4d prim=%-10.3g dual=%-10.3g gap=%-10.3g "
              "obj=%-13.6g t=%-9.4f %s\n",
              name.c_str(), static_cast<long>(p.q.size()), static_cast<long>(p.A.rows()), vkc::toString(r.status),
              vkc::toString(r.method), r.iterations, r.factorizations, c.prim, c.dual, c.gap, c.objective, wall, verdict.c_str());
  std::fflush(stdout);
}

int usage(const char* why) {
  std::fprintf(stderr,
               "vkc_qp_bench: %s\nusage: vkc_qp_bench DIR|--generated|--generated-large|--mm-like [--method prox|ipm|admm] "
               "[--settings default|high|low] [--eps-abs E] [--eps-rel E] [--tol T] [--time-limit S] "
               "[--max-iter N] [--only NAME_PART] [--log] [--q-variant]\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.settings.time_limit = 60.0;
  if (argc < 2) return usage("expected a folder of .QPS files or --generated");
  o.source = argv[1];
  try {
    for (int k = 2; k < argc; ++k) {
      const std::string a = argv[k];
      auto value = [&]() -> std::string {
        if (k + 1 >= argc) throw std::runtime_error(a + " expects a value");
        return argv[++k];
      };
      if (a == "--method") {
        const std::string v = value();
        if (v == "prox") o.settings.method = vkc::QpMethod::ProximalInteriorPoint;
        else if (v == "ipm") o.settings.method = vkc::QpMethod::InteriorPoint;
        else if (v == "admm") o.settings.method = vkc::QpMethod::Admm;
        else throw std::runtime_error("--method: expected prox, ipm or admm, got " + v);
      } else if (a == "--settings") {
        const std::string v = value();
        if (v == "default") o.tol = 1.0;
        else if (v == "high") o.settings.eps_abs = 1e-9, o.settings.eps_rel = 0.0, o.tol = 1e-9;
        else if (v == "low") o.settings.eps_abs = 1e-3, o.settings.eps_rel = 0.0, o.tol = 1e-3;
        else throw std::runtime_error("--settings: expected default, high or low, got " + v);
      } else if (a == "--only") o.only = value();
      else if (a == "--q-variant") o.q_variant = true;
      else if (a == "--log") {
        o.settings.callback = [](const vkc::QpIterationLog& e) {
          std::printf("  %-22s it %4d prim %-10.3g dual %-10.3g gap %-10.3g mu %-10.3g step %.3g\n",
                      vkc::toString(e.method), e.iteration, e.primal_residual, e.dual_residual, e.gap, e.mu, e.step);
        };
      } else if (a == "--eps-abs") o.settings.eps_abs = std::stod(value());
      else if (a == "--eps-rel") o.settings.eps_rel = std::stod(value());
      else if (a == "--tol") o.tol = std::stod(value());
      else if (a == "--time-limit") o.settings.time_limit = std::stod(value());
      else if (a == "--max-iter") {
        const int v = std::stoi(value());
        o.settings.max_iter = o.settings.prox_max_iter = o.settings.ipm_max_iter = v;
      } else throw std::runtime_error("unknown option " + a);
    }
  } catch (const std::exception& e) {
    return usage(e.what());
  }
  if (const std::string bad = vkc::validateQpSettings(o.settings); !bad.empty()) return usage(bad.c_str());
  Tally all;
  std::map<std::string, Tally> fam;
  if (o.source == "--generated" || o.source == "--generated-large") {
    const std::vector<HardQp> set =
        o.source == "--generated" ? vkc::testing::hard::hardSet(true) : vkc::testing::hard::largeSet();
    for (const HardQp& h : set) run(h.name, h.family, h.qp, h.known, false, o, all, fam);
  } else if (o.source == "--mm-like") {
    for (const HardQp& h : vkc::testing::mmlike::mmLikeSet()) run(h.name, h.family, h.qp, Known::Optimum, true, o, all, fam);
  } else {
    std::vector<std::filesystem::path> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(o.source, ec)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (ext == ".qps" || ext == ".mps" || ext == ".sif") files.push_back(e.path());
    }
    if (ec) return usage(("cannot read folder " + o.source + ": " + ec.message()).c_str());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      vkc::QpProblem p;
      try {
        p = vkc::testing::readQps(f.string());
      } catch (const std::exception& e) {
        std::printf("%-24s READ ERROR: %s\n", f.stem().string().c_str(), e.what());
        continue;
      }
      if (o.q_variant) p = vkc::testing::mmlike::qVariant(std::move(p), 1);
      run(f.stem().string(), o.q_variant ? "file (Q-variant)" : "file", p, Known::Optimum, true, o, all, fam);
    }
  }
  std::printf("\nfamily                          runs  success  false-success  wrong-cert  time[s]\n");
  for (const auto& [name, t] : fam)
    std::printf("%-30s %5d %8d %14d %11d %8.3f\n", name.c_str(), t.runs, t.success, t.false_success,
                t.wrong_certificate, t.time);
  std::printf("success rate %d/%d = %.1f %%, false successes %d, wrong certificates %d, total time %.3f s\n",
              all.success, all.runs, all.runs ? 100.0 * all.success / all.runs : 0.0, all.false_success,
              all.wrong_certificate, all.time);
  return 0;
}
