/// @file
/// @brief Trajectories as CSV: a header of joint names, one waypoint per line.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc {

/// @brief A trajectory as CSV text: header `step,<name_1>,...,<name_n>`, then `t,q_1,...,q_n` per waypoint.
/// @param names the column names (size n).
/// @param trajectory T x n trajectory.
/// @param precision significant digits.
/// @return the CSV text.
/// @throws vkc::InvalidArgument if the name count differs from the column count.
inline std::string trajectoryCsv(const std::vector<std::string>& names, const Eigen::MatrixXd& trajectory,
                                 int precision = 10) {
  check(static_cast<int>(names.size()) == trajectory.cols(), "trajectoryCsv: ", names.size(), " names for ",
        trajectory.cols(), " columns");
  std::ostringstream os;
  os << std::setprecision(precision) << "step";
  for (const auto& n : names) os << ',' << n;
  os << '\n';
  for (int t = 0; t < trajectory.rows(); ++t) {
    os << t;
    for (int j = 0; j < trajectory.cols(); ++j) os << ',' << trajectory(t, j);
    os << '\n';
  }
  return os.str();
}

/// @brief Write trajectoryCsv() to a file (parent folders are created).
/// @param path the file.
/// @param names the column names.
/// @param trajectory T x n trajectory.
/// @throws vkc::RuntimeError if the file cannot be written; vkc::InvalidArgument on a size mismatch.
inline void writeTrajectoryCsv(const std::string& path, const std::vector<std::string>& names,
                               const Eigen::MatrixXd& trajectory) {
  const std::string text = trajectoryCsv(names, trajectory);
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream f(path);
  if (!f) throw RuntimeError("writeTrajectoryCsv: cannot open '" + path + "' for writing");
  f << text;
  if (!f) throw RuntimeError("writeTrajectoryCsv: writing '" + path + "' failed");
}

}  // namespace vkc
