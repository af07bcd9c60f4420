/// @file
/// @brief Top-down SVG pictures of a planning scene: obstacles, base paths, link footprints along a trajectory
/// (the robot's footprints, the object's sweep), with a title, a legend and a scale bar, cropped to the action.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/core/exceptions.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/planning/initialization.hpp"

namespace vkc {

/// @brief Style of a drawn layer.
struct SvgStyle {
  /// @brief A style from its parts (each defaulted).
  /// @param stroke_ outline colour.
  /// @param fill_ fill colour.
  /// @param opacity_ fill and stroke opacity.
  /// @param stroke_width_ outline width (px).
  /// @param dash_ SVG stroke-dasharray (e.g. "6,4"; empty: solid).
  SvgStyle(std::string stroke_ = "#333333", std::string fill_ = "none", double opacity_ = 1.0,
           double stroke_width_ = 1.5, std::string dash_ = "")
      : stroke(std::move(stroke_)), fill(std::move(fill_)), opacity(opacity_), stroke_width(stroke_width_),
        dash(std::move(dash_)) {}
  std::string stroke;   ///< outline colour
  std::string fill;     ///< fill colour
  double opacity;       ///< fill and stroke opacity
  double stroke_width;  ///< outline width (px)
  std::string dash;     ///< SVG stroke-dasharray (e.g. "6,4"; empty: solid)
};

/// @brief A top-down picture built layer by layer, written as SVG with the world's x to the right, y up.
class TopDownSvg {
 public:
  /// @brief An empty picture.
  /// @param pixels_per_metre scale.
  explicit TopDownSvg(double pixels_per_metre = 60.0) : scale_(pixels_per_metre) {}

  /// @brief Draw the top-down outlines of static obstacles (every geometry, any height). Obstacles are context:
  /// cropToAction() leaves them out of the bounds.
  /// @param obstacles the obstacles.
  /// @param style the style.
  /// @param legend the legend's entry ("": none).
  void addObstacles(const std::vector<StaticObstacle>& obstacles, const SvgStyle& style,
                    const std::string& legend = "obstacles") {
    const bool was = context_;
    context_ = true;
    for (const auto& o : obstacles)
      for (const auto& g : o.geometries) addGeometry(g, o.pose, style);
    context_ = was;
    addLegend(legend, style, false);
  }

  /// @brief Draw the collision geometry of some links of a model at every `every`-th waypoint (and the last).
  /// @param model the model.
  /// @param trajectory T x nq trajectory of that model.
  /// @param links names of the links to draw (unknown names are skipped).
  /// @param every draw every this many waypoints (>= 1).
  /// @param style the style.
  /// @param legend the legend's entry ("": none).
  void addLinkFootprints(const Model& model, const Eigen::MatrixXd& trajectory, const std::vector<std::string>& links,
                         int every, const SvgStyle& style, const std::string& legend = "") {
    addLegend(legend, style, false);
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
  /// @param legend the legend's entry ("": none).
  void addPath(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style, const std::string& legend = "") {
    if (points.empty()) return;
    addLegend(legend, style, true);
    std::ostringstream os;
    os << "<polyline fill=\"none\" " << strokeAttributes(style) << " points=\"";
    for (const auto& p : points) {
      os << X(p.x()) << ',' << Y(p.y()) << ' ';
      grow(p);
    }
    os << "\"/>\n";
    body_ += os.str();
  }

  /// @brief Draw a closed polygon (e.g. a region of base poses).
  /// @param points world (x, y) corners, in order.
  /// @param style the style.
  /// @param legend the legend's entry ("": none).
  void addPolygon(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style, const std::string& legend = "") {
    if (points.empty()) return;
    addLegend(legend, style, false);
    std::ostringstream os;
    os << "<polygon fill=\"" << style.fill << "\" " << strokeAttributes(style) << " points=\"";
    for (const auto& p : points) {
      os << X(p.x()) << ',' << Y(p.y()) << ' ';
      grow(p);
    }
    os << "\"/>\n";
    body_ += os.str();
  }

  /// @brief Draw an axis-aligned rectangle (e.g. a start region).
  /// @param lo, hi opposite corners (world x, y).
  /// @param style the style.
  /// @param legend the legend's entry ("": none).
  void addRectangle(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const SvgStyle& style,
                    const std::string& legend = "") {
    addPolygon({lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())}, style, legend);
  }

  /// @brief Mark a point with a short symbol in a colour (e.g. "x" where a failed path ends).
  /// @param p where (world x, y).
  /// @param colour the text colour.
  /// @param symbol the text (bold, 16 px, centred on p).
  void addMarker(const Eigen::Vector2d& p, const std::string& colour, const std::string& symbol) {
    grow(p);
    std::ostringstream os;
    os << "<text x=\"" << X(p.x()) << "\" y=\"" << Y(p.y()) + 6 << "\" font-size=\"16\" font-weight=\"bold\" "
       << "text-anchor=\"middle\" font-family=\"sans-serif\" fill=\"" << colour << "\">" << escape(symbol)
       << "</text>\n";
    body_ += os.str();
  }

  /// @brief Mark the layers drawn from now on as context (like the obstacles: left out of cropToAction()'s bounds,
  /// e.g. a large start region), or as action again.
  /// @param on true: context.
  void setContext(bool on) { context_ = on; }

  /// @brief A title above the picture.
  /// @param title the text.
  void setTitle(const std::string& title) { title_ = title; }

  /// @brief Fit the picture to what was drawn apart from the obstacles (the paths, footprints, regions, labels),
  /// plus a margin, instead of to everything: the walls of a room no longer shrink the action. Obstacles reaching
  /// outside are cut at the border.
  /// @param margin the margin (m) around the action.
  void cropToAction(double margin = 0.5) {
    crop_ = true;
    crop_margin_ = margin;
  }

  /// @brief Add a text label at a world point.
  /// @param p where (world x, y).
  /// @param text the label.
  void addLabel(const Eigen::Vector2d& p, const std::string& text) {
    grow(p);
    std::ostringstream os;
    os << "<text x=\"" << X(p.x()) << "\" y=\"" << Y(p.y()) << "\" font-size=\"12\" font-family=\"sans-serif\">"
       << escape(text) << "</text>\n";
    body_ += os.str();
  }

  /// @brief The SVG document: the drawing (bounds fitted to everything drawn, or to the action after
  /// cropToAction(), plus a margin), the title above it, a scale bar in its lower left corner and the legend (one
  /// entry per layer given a legend text, in the order drawn) to its right.
  /// @return the SVG text.
  std::string str() const {
    const bool crop = crop_ && (action_hi_.array() >= action_lo_.array()).all();
    const double m = crop ? crop_margin_ : 0.5;
    const Eigen::Vector2d lo = (crop ? action_lo_ : lo_).array() - m, hi = (crop ? action_hi_ : hi_).array() + m;
    const double w = (hi.x() - lo.x()) * scale_, h = (hi.y() - lo.y()) * scale_;
    const double top = title_.empty() ? 0.0 : 28.0, legend_w = legend_.empty() ? 0.0 : 190.0;
    const double H = std::max(h, 20.0 * static_cast<double>(legend_.size()) + 10.0);
    const double x0 = lo.x() * scale_, y0 = -hi.y() * scale_;  // the drawing's top left, in SVG units
    std::ostringstream os;
    os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w + legend_w << "\" height=\"" << H + top
       << "\" viewBox=\"" << x0 << ' ' << y0 - top << ' ' << w + legend_w << ' ' << H + top << "\">\n"
       << "<rect x=\"" << x0 << "\" y=\"" << y0 - top << "\" width=\"" << w + legend_w << "\" height=\"" << H + top
       << "\" fill=\"white\"/>\n"
       << "<defs><clipPath id=\"drawing\"><rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << w
       << "\" height=\"" << h << "\"/></clipPath></defs>\n"
       << "<g clip-path=\"url(#drawing)\">\n" << body_ << "</g>\n";
    if (!title_.empty())
      os << "<text x=\"" << x0 + (w + legend_w) / 2 << "\" y=\"" << y0 - 9 << "\" font-size=\"15\" "
         << "font-family=\"sans-serif\" text-anchor=\"middle\">" << escape(title_) << "</text>\n";
    // scale bar: the largest of 0.5, 1, 2, 5 m that fits in a quarter of the width
    double bar = 0.5;
    for (double b : {1.0, 2.0, 5.0})
      if (b * scale_ <= 0.25 * w) bar = b;
    const double bx = x0 + 10, by = y0 + h - 12;
    os << "<g font-family=\"sans-serif\" font-size=\"11\"><rect x=\"" << bx - 4 << "\" y=\"" << by - 16
       << "\" width=\"" << bar * scale_ + 8 << "\" height=\"24\" fill=\"white\" opacity=\"0.8\"/>"
       << "<path d=\"M" << bx << ',' << by - 4 << " V" << by << " H" << bx + bar * scale_ << " V" << by - 4
       << "\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/><text x=\"" << bx + bar * scale_ / 2 << "\" y=\""
       << by - 6 << "\" text-anchor=\"middle\">" << bar << " m</text></g>\n";
    for (std::size_t i = 0; i < legend_.size(); ++i) {
      const LegendEntry& e = legend_[i];
      const double lx = x0 + w + 10, ly = y0 + 14 + 20.0 * static_cast<double>(i);
      if (e.line)
        os << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 24 << "\" y2=\"" << ly << "\" "
           << strokeAttributes(e.style) << "/>";
      else
        os << "<rect x=\"" << lx << "\" y=\"" << ly - 6 << "\" width=\"24\" height=\"12\" fill=\"" << e.style.fill
           << "\" " << strokeAttributes(e.style) << "/>";
      os << "<text x=\"" << lx + 30 << "\" y=\"" << ly + 4 << "\" font-size=\"12\" font-family=\"sans-serif\">"
         << escape(e.text) << "</text>\n";
    }
    os << "</svg>\n";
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
  struct LegendEntry {
    std::string text;
    SvgStyle style;
    bool line;
  };
  void addLegend(const std::string& text, const SvgStyle& style, bool line) {
    if (!text.empty()) legend_.push_back({text, style, line});
  }
  static std::string strokeAttributes(const SvgStyle& style) {
    std::ostringstream os;
    os << "stroke=\"" << style.stroke << "\" stroke-width=\"" << style.stroke_width << "\" opacity=\"" << style.opacity
       << "\"";
    if (!style.dash.empty()) os << " stroke-dasharray=\"" << style.dash << "\"";
    return os.str();
  }
  static std::string escape(const std::string& text) {
    std::string out;
    for (char c : text) {
      if (c == '<') out += "&lt;";
      else if (c == '>') out += "&gt;";
      else if (c == '&') out += "&amp;";
      else out += c;
    }
    return out;
  }
  void grow(const Eigen::Vector2d& p) {
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
    if (context_) return;
    action_lo_ = action_lo_.cwiseMin(p);
    action_hi_ = action_hi_.cwiseMax(p);
  }
  void addGeometry(const Geometry& g, const Eigen::Isometry3d& T, const SvgStyle& style) {
    Shape2 s;
    if (!detail::footprint2(g, T, -1e9, 1e9, s)) return;
    std::ostringstream os;
    const std::string attrs = "fill=\"" + style.fill + "\" " + strokeAttributes(style);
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
  std::string body_, title_;
  std::vector<LegendEntry> legend_;
  bool context_ = false, crop_ = false;
  double crop_margin_ = 0.5;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Constant(1e300), hi_ = Eigen::Vector2d::Constant(-1e300);
  Eigen::Vector2d action_lo_ = Eigen::Vector2d::Constant(1e300), action_hi_ = Eigen::Vector2d::Constant(-1e300);
};

}  // namespace vkc
