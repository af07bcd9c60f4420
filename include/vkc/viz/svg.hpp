/// @file
/// @brief Top-down SVG pictures of a planning scene: obstacles, base paths, link footprints along a trajectory
/// (the robot's footprints, the object's sweep).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/core/exceptions.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/planning/initialization.hpp"

namespace vkc {

/// @brief Style of a drawn layer.
struct SvgStyle {
  std::string stroke = "#333333";  ///< outline colour
  std::string fill = "none";       ///< fill colour
  double opacity = 1.0;            ///< fill and stroke opacity
  double stroke_width = 1.5;       ///< outline width (px)
};

/// @brief A top-down picture built layer by layer, written as SVG with the world's x to the right, y up.
class TopDownSvg {
 public:
  /// @brief An empty picture.
  /// @param pixels_per_metre scale.
  explicit TopDownSvg(double pixels_per_metre = 60.0) : scale_(pixels_per_metre) {}

  /// @brief Draw the top-down outlines of static obstacles (every geometry, any height).
  /// @param obstacles the obstacles.
  /// @param style the style.
  void addObstacles(const std::vector<StaticObstacle>& obstacles, const SvgStyle& style) {
    for (const auto& o : obstacles)
      for (const auto& g : o.geometries) addGeometry(g, o.pose, style);
  }

  /// @brief Draw the collision geometry of some links of a model at every `every`-th waypoint (and the last).
  /// @param model the model.
  /// @param trajectory T x nq trajectory of that model.
  /// @param links names of the links to draw (unknown names are skipped).
  /// @param every draw every this many waypoints (>= 1).
  /// @param style the style.
  void addLinkFootprints(const Model& model, const Eigen::MatrixXd& trajectory, const std::vector<std::string>& links,
                         int every, const SvgStyle& style) {
    check(trajectory.cols() == model.nq(), "TopDownSvg::addLinkFootprints: trajectory has ", trajectory.cols(),
          " columns, expected nq = ", model.nq());
    Data d(model);
    for (int t = 0; t < trajectory.rows(); ++t) {
      if (t % std::max(1, every) != 0 && t + 1 != trajectory.rows()) continue;
      forwardKinematics(model, d, trajectory.row(t).transpose());
      for (const auto& name : links) {
        if (!model.hasLink(name)) continue;
        const int l = model.linkIndex(name);
        for (const auto& g : model.link(l).collision) addGeometry(g, d.link_poses[l], style);
      }
    }
  }

  /// @brief Draw a polyline (e.g. the A* base path or the planned base path).
  /// @param points world (x, y) points.
  /// @param style the style (fill is ignored).
  void addPath(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style) {
    if (points.empty()) return;
    std::ostringstream os;
    os << "<polyline fill=\"none\" stroke=\"" << style.stroke << "\" stroke-width=\"" << style.stroke_width
       << "\" opacity=\"" << style.opacity << "\" points=\"";
    for (const auto& p : points) {
      os << X(p.x()) << ',' << Y(p.y()) << ' ';
      grow(p);
    }
    os << "\"/>\n";
    body_ += os.str();
  }

  /// @brief Add a text label at a world point.
  /// @param p where (world x, y).
  /// @param text the label.
  void addLabel(const Eigen::Vector2d& p, const std::string& text) {
    grow(p);
    std::ostringstream os;
    os << "<text x=\"" << X(p.x()) << "\" y=\"" << Y(p.y()) << "\" font-size=\"12\" font-family=\"sans-serif\">"
       << text << "</text>\n";
    body_ += os.str();
  }

  /// @brief The SVG document (bounds fitted to everything drawn, plus a margin).
  /// @return the SVG text.
  std::string str() const {
    const double m = 0.5;
    const double w = (hi_.x() - lo_.x() + 2 * m) * scale_, h = (hi_.y() - lo_.y() + 2 * m) * scale_;
    std::ostringstream os;
    os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\""
       << (lo_.x() - m) * scale_ << ' ' << (-hi_.y() - m) * scale_ << ' ' << w << ' ' << h << "\">\n"
       << "<rect x=\"" << (lo_.x() - m) * scale_ << "\" y=\"" << (-hi_.y() - m) * scale_ << "\" width=\"" << w
       << "\" height=\"" << h << "\" fill=\"white\"/>\n"
       << body_ << "</svg>\n";
    return os.str();
  }

  /// @brief Write str() to a file (parent folders created).
  /// @param path the file.
  /// @throws vkc::RuntimeError if it cannot be written.
  void write(const std::string& path) const {
    const std::filesystem::path p(path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    std::ofstream f(path);
    if (!f) throw RuntimeError("TopDownSvg::write: cannot open '" + path + "'");
    f << str();
  }

 private:
  double X(double x) const { return x * scale_; }
  double Y(double y) const { return -y * scale_; }
  void grow(const Eigen::Vector2d& p) {
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
  }
  void addGeometry(const Geometry& g, const Eigen::Isometry3d& T, const SvgStyle& style) {
    Shape2 s;
    if (!detail::footprint2(g, T, -1e9, 1e9, s)) return;
    std::ostringstream os;
    const std::string attrs = detail::cat("stroke=\"", style.stroke, "\" fill=\"", style.fill, "\" stroke-width=\"",
                                          style.stroke_width, "\" opacity=\"", style.opacity, "\"");
    if (const auto* d = std::get_if<Disc2>(&s)) {
      os << "<circle cx=\"" << X(d->center.x()) << "\" cy=\"" << Y(d->center.y()) << "\" r=\""
         << d->radius * scale_ << "\" " << attrs << "/>\n";
      grow(d->center - Eigen::Vector2d::Constant(d->radius));
      grow(d->center + Eigen::Vector2d::Constant(d->radius));
    } else if (const auto* p = std::get_if<ConvexPolygon2>(&s)) {
      os << "<polygon points=\"";
      for (const auto& v : p->vertices) {
        os << X(v.x()) << ',' << Y(v.y()) << ' ';
        grow(v);
      }
      os << "\" " << attrs << "/>\n";
    }
    body_ += os.str();
  }

  double scale_;
  std::string body_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Constant(1e300), hi_ = Eigen::Vector2d::Constant(-1e300);
};

}  // namespace vkc
