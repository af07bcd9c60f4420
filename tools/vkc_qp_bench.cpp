// vkc_qp_bench: run vkc::QpSolver on a folder of QPS files (free MPS with QUADOBJ / QMATRIX, e.g. the
// Maros-Meszaros set) or on the generated hard families of tests/optim/qp_hard_problems.hpp, and judge every run
// with the qpbenchmark rules: success = the solver says Solved AND the recomputed absolute primal residual
// ||Ax - Pi(Ax)||, dual residual ||Px + q + A'y|| and duality gap |x'Px + q'x + u'y+ + l'y-| are below tol.
//
//   vkc_qp_bench DIR|--generated|--generated-large [--method prox|ipm|admm] [--settings default|high|low] [--eps-abs E]
//                [--eps-rel E] [--tol T] [--time-limit S] [--max-iter N] [--only NAME_PART] [--log]
//
// --settings: default (solver defaults, tol 1), high (eps_abs 1e-9, eps_rel 0, tol 1e-9), low (eps_abs 1e-3,
// eps_rel 0, tol 1e-3), as qpbenchmark. Prints one line per problem (status, method, iterations, residuals, gap,
// time, verdict) and the success rate; a "FALSE SUCCESS" verdict is a Solved status that fails the recomputed check.
// On the generated set, problems known to be infeasible succeed when the status names the right infeasibility and
// the certificate passes the test-side check; a wrong certificate is counted.
#include "../tests/optim/qp_hard_problems.hpp"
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

// A QPS file -> QpProblem: rows of A, then one bound row per column with a finite bound (as qpbenchmark's solvers
// see lb <= x <= ub). Objective constant (RHS on the objective row) is ignored. Throws std::runtime_error naming
// the line on malformed input.
struct QpsReader {
  std::map<std::string, int> row_index, col_index;
  std::vector<char> row_type;  // 'E', 'L', 'G'
  std::string obj_row;
  std::vector<std::vector<std::pair<int, double>>> cols;  // per column: (row, value)
  std::vector<double> c, rhs, range, lb, ub;
  std::vector<char> has_range;
  std::vector<Eigen::Triplet<double>> quad;

  static double num(const std::string& s, int line) {
    try {
      std::size_t pos = 0;
      const double v = std::stod(s, &pos);
      if (pos != s.size()) throw std::invalid_argument(s);
      return v;
    } catch (const std::exception&) {
      throw std::runtime_error("line " + std::to_string(line) + ": expected a number, got '" + s + "'");
    }
  }
  int col(const std::string& name) {
    auto it = col_index.find(name);
    if (it != col_index.end()) return it->second;
    const int j = static_cast<int>(cols.size());
    col_index[name] = j;
    cols.emplace_back();
    c.push_back(0.0), lb.push_back(0.0), ub.push_back(vkc::kQpInfinity * 10);
    return j;
  }
  int colExisting(const std::string& name, int line) const {
    auto it = col_index.find(name);
    if (it == col_index.end()) throw std::runtime_error("line " + std::to_string(line) + ": unknown column '" + name + "'");
    return it->second;
  }

  vkc::QpProblem read(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::string line, section;
    int ln = 0;
    bool marker_int = false;
    while (std::getline(in, line)) {
      ++ln;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '*') continue;
      std::istringstream ss(line);
      std::vector<std::string> t;
      for (std::string w; ss >> w;) t.push_back(w);
      if (t.empty()) continue;
      if (line[0] != ' ' && line[0] != '\t') {
        section = t[0];
        if (section == "ENDATA") break;
        continue;
      }
      if (section == "ROWS") {
        if (t.size() < 2) throw std::runtime_error("line " + std::to_string(ln) + ": ROWS expects TYPE NAME");
        if (t[0] == "N") {
          if (obj_row.empty()) obj_row = t[1];
          continue;
        }
        row_index[t[1]] = static_cast<int>(row_type.size());
        row_type.push_back(t[0][0]);
        rhs.push_back(0.0), range.push_back(0.0), has_range.push_back(0);
      } else if (section == "COLUMNS") {
        if (t.size() >= 3 && t[1] == "'MARKER'") {
          marker_int = t[2] == "'INTORG'";
          continue;
        }
        (void)marker_int;
        const int j = col(t[0]);
        for (std::size_t k = 1; k + 1 < t.size(); k += 2) {
          const double v = num(t[k + 1], ln);
          if (t[k] == obj_row) c[static_cast<std::size_t>(j)] += v;
          else {
            auto it = row_index.find(t[k]);
            if (it == row_index.end()) throw std::runtime_error("line " + std::to_string(ln) + ": unknown row '" + t[k] + "'");
            cols[static_cast<std::size_t>(j)].emplace_back(it->second, v);
          }
        }
      } else if (section == "RHS" || section == "RANGES") {
        const std::size_t first = (t.size() % 2 == 1) ? 1 : 0;  // the set name is optional
        for (std::size_t k = first; k + 1 < t.size(); k += 2) {
          if (t[k] == obj_row) continue;
          auto it = row_index.find(t[k]);
          if (it == row_index.end()) throw std::runtime_error("line " + std::to_string(ln) + ": unknown row '" + t[k] + "'");
          const double v = num(t[k + 1], ln);
          const std::size_t i = static_cast<std::size_t>(it->second);
          if (section == "RHS") rhs[i] = v;
          else range[i] = v, has_range[i] = 1;
        }
      } else if (section == "BOUNDS") {
        // TYPE [SET] COLUMN [VALUE]
        const std::string& type = t[0];
        const bool novalue = type == "FR" || type == "MI" || type == "PL" || type == "BV";
        const std::size_t need = novalue ? 2 : 3;
        if (t.size() < need) throw std::runtime_error("line " + std::to_string(ln) + ": BOUNDS line too short");
        const std::string& cname = novalue ? t[t.size() - 1] : t[t.size() - 2];
        const std::size_t j = static_cast<std::size_t>(colExisting(cname, ln));
        const double v = novalue ? 0.0 : num(t.back(), ln);
        const double inf = std::numeric_limits<double>::infinity();
        if (type == "UP") {
          ub[j] = v;
          if (v < 0 && lb[j] == 0.0) lb[j] = -inf;
        } else if (type == "LO") lb[j] = v;
        else if (type == "FX") lb[j] = ub[j] = v;
        else if (type == "FR") lb[j] = -inf, ub[j] = inf;
        else if (type == "MI") lb[j] = -inf;
        else if (type == "PL") ub[j] = inf;
        else if (type == "BV") lb[j] = 0, ub[j] = 1;
        else if (type == "LI") lb[j] = v;
        else if (type == "UI") ub[j] = v;
        else throw std::runtime_error("line " + std::to_string(ln) + ": unknown bound type '" + type + "'");
      } else if (section == "QUADOBJ" || section == "QMATRIX" || section == "QSECTION") {
        if (t.size() < 3) throw std::runtime_error("line " + std::to_string(ln) + ": " + section + " expects COL COL VALUE");
        const int a = colExisting(t[0], ln), b = colExisting(t[1], ln);
        const double v = num(t[2], ln);
        if (section == "QUADOBJ") {  // one triangle: mirror
          quad.emplace_back(std::min(a, b), std::max(a, b), v);
        } else if (a <= b) {  // QMATRIX: both triangles given; keep the upper one
          quad.emplace_back(a, b, v);
        }
      } else if (section == "NAME" || section == "OBJSENSE" || section == "OBJSENSE MAX") {
        continue;
      } else {
        throw std::runtime_error("line " + std::to_string(ln) + ": unsupported section '" + section + "'");
      }
    }
    return build();
  }

  vkc::QpProblem build() const {
    const int n = static_cast<int>(cols.size()), mr = static_cast<int>(row_type.size());
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<Eigen::Triplet<double>> at;
    for (int j = 0; j < n; ++j)
      for (const auto& [i, v] : cols[static_cast<std::size_t>(j)]) at.emplace_back(i, j, v);
    std::vector<double> l, u;
    for (int i = 0; i < mr; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      double lo = -inf, hi = inf;
      const double b = rhs[k], r = range[k];
      switch (row_type[k]) {
        case 'E':
          lo = hi = b;
          if (has_range[k]) (r > 0 ? hi : lo) = b + r;
          break;
        case 'L': hi = b, lo = has_range[k] ? b - std::abs(r) : -inf; break;
        case 'G': lo = b, hi = has_range[k] ? b + std::abs(r) : inf; break;
        default: throw std::runtime_error(std::string("unknown row type '") + row_type[k] + "'");
      }
      l.push_back(lo), u.push_back(hi);
    }
    int row = mr;
    for (int j = 0; j < n; ++j) {
      const std::size_t k = static_cast<std::size_t>(j);
      const double lo = lb[k], hi = ub[k] >= vkc::kQpInfinity ? inf : ub[k];
      if (lo <= -vkc::kQpInfinity && hi >= vkc::kQpInfinity) continue;
      at.emplace_back(row++, j, 1.0);
      l.push_back(lo), u.push_back(hi);
    }
    vkc::QpProblem p;
    p.P.resize(n, n);
    p.P.setFromTriplets(quad.begin(), quad.end());
    p.q = Eigen::Map<const Eigen::VectorXd>(c.data(), n);
    p.A.resize(row, n);
    p.A.setFromTriplets(at.begin(), at.end());
    p.l = Eigen::Map<const Eigen::VectorXd>(l.data(), row);
    p.u = Eigen::Map<const Eigen::VectorXd>(u.data(), row);
    return p;
  }
};

struct Options {
  std::string source, only;
  vkc::QpSettings settings;
  double tol = 1.0;
};

struct Tally {
  int runs = 0, success = 0, false_success = 0, wrong_certificate = 0;
  double time = 0.0;
};

void run(const std::string& name, const std::string& family, const vkc::QpProblem& p, Known known,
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
    if (r.status == vkc::QpStatus::Solved && !residuals_ok) verdict = "FALSE SUCCESS";
    else if (r.status == vkc::QpStatus::PrimalInfeasible || r.status == vkc::QpStatus::DualInfeasible)
      verdict = "WRONG CERTIFICATE";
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
               "vkc_qp_bench: %s\nusage: vkc_qp_bench DIR|--generated|--generated-large [--method prox|ipm|admm] "
               "[--settings default|high|low] [--eps-abs E] [--eps-rel E] [--tol T] [--time-limit S] "
               "[--max-iter N] [--only NAME_PART] [--log]\n",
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
    for (const HardQp& h : set) run(h.name, h.family, h.qp, h.known, o, all, fam);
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
        QpsReader reader;
        p = reader.read(f.string());
      } catch (const std::exception& e) {
        std::printf("%-24s READ ERROR: %s\n", f.stem().string().c_str(), e.what());
        continue;
      }
      run(f.stem().string(), "file", p, Known::Optimum, o, all, fam);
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
