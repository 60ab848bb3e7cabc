#pragma once
// Reads graph files: XML elements with their file, line and attributes, includes
// expanded in place. Checks element and attribute names; the meaning of values is
// checked by the graph builder.

#include <alight/runtime.hpp>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace alight::detail {

struct XmlElement {
  std::string tag;
  std::string file;
  int line = 0;
  std::string dir;  // folder of `file`, for relative paths
  std::vector<std::pair<std::string, std::string>> attrs;
  std::vector<XmlElement> children;  // <param> of a <stage>

  const std::string* attr(std::string_view name) const;
};

struct GraphDoc {
  XmlElement root;                    // the top-level <graph>
  std::vector<XmlElement> elements;   // its children, includes expanded, in order
};

/// Parses `path` (or `text`, naming it `path`). Problems are appended; elements
/// with problems are left out of the result.
GraphDoc parse_graph_file(const std::string& path, std::vector<Problem>& problems);
GraphDoc parse_graph_text(std::string_view text, const std::string& path, std::vector<Problem>& problems);

}  // namespace alight::detail
