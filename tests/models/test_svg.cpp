// TopDownSvg (vkc/viz/svg.hpp): the picture's bounds (everything, or the action only after cropToAction()), the
// title, one legend entry per named layer in the order drawn, the scale bar, dashed strokes and escaped text.
#include <catch2/catch.hpp>

#include <regex>
#include <string>
#include <vector>

#include "vkc/viz/svg.hpp"

namespace {

// The viewBox's four numbers.
std::vector<double> viewBox(const std::string& svg) {
  std::smatch m;
  REQUIRE(std::regex_search(svg, m, std::regex("viewBox=\"([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+)\"")));
  return {std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

vkc::StaticObstacle wall() {  // a 10 m long wall along y = 5
  vkc::StaticObstacle o;
  o.name = "wall";
  o.pose.translation() = Eigen::Vector3d(0.0, 5.0, 1.0);
  o.geometries.push_back({vkc::Shape::box(10.0, 0.2, 2.0), Eigen::Isometry3d::Identity(), "wall"});
  return o;
}

}  // namespace

TEST_CASE("TopDownSvg fits everything, or only the action after cropToAction()", "[svg]") {
  const double scale = 100.0;
  vkc::TopDownSvg all(scale), cropped(scale);
  for (vkc::TopDownSvg* svg : {&all, &cropped}) {
    svg->addObstacles({wall()}, {"#555555", "#bbbbbb", 1.0, 1.0});
    svg->addPath({Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(2.0, 1.5)}, {"#1f77b4", "none", 1.0, 2.0}, "path");
  }
  cropped.cropToAction(0.25);
  // without a title or crop: the wall (x -5..5, y 4.9..5.1) and the path, plus a 0.5 m margin; the legend (one
  // entry) adds 190 px to the width
  const auto a = viewBox(all.str());
  CHECK(a[0] == Approx(-5.5 * scale));
  CHECK(a[1] == Approx(-5.6 * scale));  // SVG y is -world y: the top is world y = 5.1 + 0.5
  CHECK(a[2] == Approx(11.0 * scale + 190.0));
  CHECK(a[3] == Approx(5.1 * scale));  // world y 0.5 .. 5.6
  // cropped: only the path (x 1..2, y 1..1.5) plus 0.25 m; the wall is cut at the border by the clip path
  const std::string c = cropped.str();
  const auto b = viewBox(c);
  CHECK(b[0] == Approx(0.75 * scale));
  CHECK(b[1] == Approx(-1.75 * scale));
  CHECK(b[2] == Approx(1.5 * scale + 190.0));
  CHECK(b[3] == Approx(1.0 * scale));
  CHECK_THAT(c, Catch::Contains("clip-path=\"url(#drawing)\""));
}

TEST_CASE("TopDownSvg draws a title, a legend per named layer, a scale bar and escapes text", "[svg]") {
  vkc::TopDownSvg svg(50.0);
  svg.setTitle("Fig. 4e: door <first start> & paths");
  svg.addObstacles({wall()}, {"#555555", "#bbbbbb", 1.0, 1.0});             // legend "obstacles" by default
  svg.addRectangle({0, 0}, {1, 2}, {"#ff7f0e", "#ffe0c0", 0.6, 1.0}, "start region");
  svg.addPath({{0, 0}, {3, 1}}, {"#d62728", "none", 1.0, 2.0, "6,4"}, "B1 (failed)");
  svg.addPath({{0, 0}, {3, 2}}, {"#2ca02c", "none", 1.0, 2.0});              // no legend entry
  svg.addMarker({3, 1}, "#d62728", "x");
  svg.addLabel({0, 0}, "start");
  const std::string s = svg.str();
  CHECK_THAT(s, Catch::Contains("Fig. 4e: door &lt;first start&gt; &amp; paths"));
  CHECK(count(s, "<line ") == 1);  // the one named path's legend swatch
  CHECK(count(s, "font-size=\"12\" font-family=\"sans-serif\">obstacles<") == 1);
  const auto obstacles = s.find(">obstacles<"), region = s.find(">start region<"), b1 = s.find(">B1 (failed)<");
  CHECK(obstacles < region);  // in the order drawn
  CHECK(region < b1);
  CHECK(count(s, "stroke-dasharray=\"6,4\"") == 2);  // the path and its legend swatch
  // the scale bar: the largest of 0.5, 1, 2, 5 m within a quarter of the drawing's width (11 m at 50 px/m)
  CHECK_THAT(s, Catch::Contains(">2 m</text>"));
  CHECK(count(s, "<svg ") == 1);
  CHECK(count(s, "</svg>") == 1);
}
