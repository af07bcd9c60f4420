/// @file
/// @brief A reader of QPS files (free MPS with QUADOBJ / QMATRIX, the format of the Maros-Meszaros set) into a
/// vkc::QpProblem, for the QP solver's tests and vkc_qp_bench (tools/). Test-side code: not part of the library.
#pragma once

#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "vkc/optim/qp.hpp"

namespace vkc::testing {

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
  std::vector<Eigen::Triplet<double>> quadobj;  // QUADOBJ as written: one triangle, or (some writers) both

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
    bool marker_int = false, ended = false;
    std::string last_col;  // the column of the previous COLUMNS line
    while (std::getline(in, line)) {
      ++ln;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '*') continue;
      std::istringstream ss(line);
      std::vector<std::string> t;
      for (std::string w; ss >> w;) {
        if (!t.empty() && w[0] == '$') break;  // IBM's fixed MPS: a '$' opening field 3 or 5 starts a comment
        t.push_back(w);
      }
      if (t.empty()) continue;
      if (line[0] != ' ' && line[0] != '\t') {
        section = t[0];
        if (section == "ENDATA") ended = true;  // a second part may follow (CoinUtils' share2qp: NAME, QUADOBJ)
        else if (ended && section != "NAME" && section != "QUADOBJ" && section != "QMATRIX" && section != "QSECTION")
          throw std::runtime_error("line " + std::to_string(ln) + ": after ENDATA only a NAME and a quadratic "
                                   "section may follow, got '" + section + "'");
        continue;
      }
      if (section == "ENDATA") throw std::runtime_error("line " + std::to_string(ln) + ": data after ENDATA");
      if (section == "ROWS") {
        if (t.size() != 2)
          throw std::runtime_error("line " + std::to_string(ln) + ": ROWS expects TYPE NAME, got " +
                                   std::to_string(t.size()) + " fields");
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
        // fixed MPS (GLPK's examples): a blank name field (columns 5-12, the first 14 characters blank) continues
        // the previous column
        const bool continued = line.find_first_not_of(" \t") >= 14 && !last_col.empty();
        if (continued) t.insert(t.begin(), last_col);
        if (t.size() < 3 || t.size() % 2 == 0)
          throw std::runtime_error("line " + std::to_string(ln) + ": COLUMNS expects COLUMN ROW VALUE [ROW VALUE], got " +
                                   std::to_string(t.size()) + " fields");
        last_col = t[0];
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
        // TYPE COLUMN or TYPE SET COLUMN [VALUE] for the value-less types (MIPLIB writes BV ... 1.0), TYPE [SET]
        // COLUMN VALUE for the others
        const std::string& cname = novalue ? (t.size() == 2 ? t[1] : t[2]) : t[t.size() - 2];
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
        if (section == "QUADOBJ") {  // one triangle (mirrored in build()), or both
          quadobj.emplace_back(a, b, v);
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
    // QUADOBJ lists one triangle; a file that lists an off-diagonal entry in both orientations (CoinUtils'
    // share2qp) gives the whole matrix, of which the upper triangle is kept, as for QMATRIX
    std::vector<Eigen::Triplet<double>> upper = quad;
    std::map<std::pair<int, int>, int> seen;
    for (const auto& e : quadobj)
      if (e.row() != e.col()) seen[{e.row(), e.col()}] = 1;
    bool both = false;
    for (const auto& [key, one] : seen) both = both || seen.count({key.second, key.first}) > 0;
    for (const auto& e : quadobj)
      if (!both) upper.emplace_back(std::min(e.row(), e.col()), std::max(e.row(), e.col()), e.value());
      else if (e.row() <= e.col()) upper.push_back(e);
    vkc::QpProblem p;
    p.P.resize(n, n);
    p.P.setFromTriplets(upper.begin(), upper.end());
    p.q = Eigen::Map<const Eigen::VectorXd>(c.data(), n);
    p.A.resize(row, n);
    p.A.setFromTriplets(at.begin(), at.end());
    p.l = Eigen::Map<const Eigen::VectorXd>(l.data(), row);
    p.u = Eigen::Map<const Eigen::VectorXd>(u.data(), row);
    return p;
  }
};

/// A QPS file as a QpProblem (QpsReader::read()); throws std::runtime_error naming the line on malformed input.
inline QpProblem readQps(const std::string& path) { return QpsReader().read(path); }

}  // namespace vkc::testing
