/// @file
/// @brief Pictures of kinematic trees: Graphviz DOT text (links as nodes, joints as edges) and an indented text tree.
#pragma once

#include <sstream>
#include <string>
#include <unordered_set>

#include "vkc/graph/chain.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief Options of toDot().
struct DotOptions {
  std::string title;            ///< graph label; empty uses the model's name
  std::string rankdir = "TB";   ///< Graphviz layout direction ("TB" top-down, "LR" left-right)
  std::string highlight_color = "red3";       ///< edge colour of the highlighted chain
  std::string highlight_fill = "lightskyblue";  ///< fill colour of the highlighted chain's links
};

namespace detail {

inline std::string dotEscape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out;
}

inline std::string toDotImpl(const Model& model, const Chain* chain, const DotOptions& options) {
  std::unordered_set<int> on_links, on_joints;
  if (chain) {
    check(chain->tip_index >= 0 && chain->tip_index < model.nlinks() && model.link(chain->tip_index).name == chain->tip_link,
          "toDot: the chain to '", chain->tip_link, "' was not extracted from model '", model.name(), "'");
    on_links.insert(chain->links.begin(), chain->links.end());
    on_joints.insert(chain->path_joints.begin(), chain->path_joints.end());
  }
  std::ostringstream os;
  os << "digraph \"" << dotEscape(model.name()) << "\" {\n";
  os << "  rankdir=" << options.rankdir << ";\n";
  os << "  label=\"" << dotEscape(options.title.empty() ? model.name() : options.title) << "\";\n";
  os << "  labelloc=t;\n";
  os << "  node [shape=box, style=\"rounded\", fontname=\"Helvetica\", fontsize=10];\n";
  os << "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  for (int i = 0; i < model.nlinks(); ++i) {
    os << "  \"" << dotEscape(model.link(i).name) << "\"";
    if (on_links.count(i)) os << " [style=\"rounded,filled\", fillcolor=\"" << options.highlight_fill << "\"]";
    os << ";\n";
  }
  for (int j = 0; j < model.njoints(); ++j) {
    const JointSpec& js = model.joint(j);
    os << "  \"" << dotEscape(js.parent) << "\" -> \"" << dotEscape(js.child) << "\" [label=\""
       << dotEscape(js.name) << "\\n(" << toString(js.type) << ")\"";
    if (js.type == JointType::Fixed) os << ", style=dashed";
    if (on_joints.count(j)) os << ", color=\"" << options.highlight_color << "\", penwidth=2.5";
    os << "];\n";
  }
  os << "}\n";
  return os.str();
}

}  // namespace detail

/// @brief Graphviz DOT text of a model: links as nodes, joints as edges labelled with name and type (fixed joints
///   dashed), the links and joints of a chain highlighted.
/// @param model the model.
/// @param highlight a chain extracted from this model (its path is drawn in colour).
/// @param options title, layout direction and colours.
/// @return the DOT text (render with `dot -Tsvg file.dot -o file.svg`).
/// @throws vkc::InvalidArgument if the chain does not belong to the model.
inline std::string toDot(const Model& model, const Chain& highlight, const DotOptions& options = DotOptions{}) {
  return detail::toDotImpl(model, &highlight, options);
}

/// @brief Graphviz DOT text of a model without highlighting.
/// @param model the model.
/// @param options title, layout direction and colours.
/// @return the DOT text.
inline std::string toDot(const Model& model, const DotOptions& options = DotOptions{}) {
  return detail::toDotImpl(model, nullptr, options);
}

/// @brief An indented text picture of the tree, one link per line with the joint that carries it.
///
/// Example line: `    door  <- door_hinge (revolute)`.
/// @param model the model.
/// @return the text, ending in a newline.
inline std::string toTreeString(const Model& model) {
  std::ostringstream os;
  std::vector<std::pair<int, int>> stack{{model.rootLink(), 0}};
  while (!stack.empty()) {
    const auto [l, depth] = stack.back();
    stack.pop_back();
    os << std::string(2 * depth, ' ') << model.link(l).name;
    if (l != model.rootLink()) {
      const JointSpec& js = model.joint(model.parentJoint(l));
      os << "  <- " << js.name << " (" << toString(js.type) << ")";
    }
    os << '\n';
    const auto& ch = model.childLinks(l);
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back({*it, depth + 1});
  }
  return os.str();
}

}  // namespace vkc
