#include "graph_file.hpp"

#include <alight/checks.hpp>

#include <tinyxml2.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace fs = std::filesystem;

namespace alight::detail {

const std::string* XmlElement::attr(std::string_view name) const {
  for (const auto& [k, v] : attrs)
    if (k == name) return &v;
  return nullptr;
}

namespace {

struct ElementSchema {
  std::string_view tag;
  std::vector<std::string_view> required;
  std::vector<std::string_view> optional;
};

// The vocabulary of graph files. docs/graph-format.md describes each.
const std::vector<ElementSchema>& schema() {
  static const std::vector<ElementSchema> s = {
      {"plugin", {}, {"name", "path"}},
      {"plugin_dir", {"path"}, {}},
      {"include", {"file"}, {}},
      {"thread", {"name"}, {"priority", "cpu", "spin_us"}},
      {"stage",
       {"name", "type"},
       {"rate_hz", "offset_ms", "trigger", "deadline_ms", "on_miss", "on_error", "on_fault",
        "thread", "sim_exec_ms", "sim_latency_ms"}},
      {"connect", {"from", "to"}, {"queue", "full", "delay"}},
      {"path", {"name", "from", "to"}, {"budget_ms"}},
      {"tap", {"port", "topic"}, {"rate_hz", "qos", "deadline_ms", "queue"}},
      {"record",
       {},
       {"path", "ports", "sources", "compression", "max_mb", "max_s", "flush_s", "queue", "views",
        "nice"}},
  };
  return s;
}

const std::vector<std::string_view> kRootAttrs = {"name", "clock", "duration_s", "seed", "lock_memory",
                                                  "dds", "dds_domain", "dds_profile", "dds_timing_hz"};

std::string join(const std::vector<std::string_view>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::string(v[i]);
  return s;
}

// tinyxml2's messages read "Error=XML_ERROR_MISMATCHED_ELEMENT ErrorID=14 (0xe)
// Line number=3: XMLElement name=param"; say it in words.
std::string xml_error_text(const tinyxml2::XMLDocument& xml) {
  std::string detail = xml.ErrorStr() ? xml.ErrorStr() : "";
  size_t colon = detail.find(": ");
  detail = colon == std::string::npos ? std::string() : detail.substr(colon + 2);
  if (detail.rfind("XMLElement name=", 0) == 0) detail = "<" + detail.substr(16) + ">";
  std::string what;
  switch (xml.ErrorID()) {
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT: what = "an element is not closed, or closed by the wrong end tag"; break;
    case tinyxml2::XML_ERROR_PARSING_ELEMENT: what = "cannot read an element"; break;
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE: what = "cannot read an attribute (quotes?)"; break;
    case tinyxml2::XML_ERROR_PARSING_TEXT: what = "cannot read text"; break;
    case tinyxml2::XML_ERROR_PARSING_COMMENT: what = "a comment is not closed"; break;
    case tinyxml2::XML_ERROR_PARSING_DECLARATION: what = "cannot read the <?xml ...?> declaration"; break;
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT: what = "the file is empty"; break;
    default: what = xml.ErrorName(); break;
  }
  return detail.empty() ? what : what + " (" + detail + ")";
}

class Parser {
 public:
  explicit Parser(std::vector<Problem>& problems) : problems_(problems) {}

  GraphDoc parse_top(std::string_view text, const std::string& path) {
    GraphDoc doc;
    tinyxml2::XMLDocument xml;
    const tinyxml2::XMLElement* root = open(text, path, xml);
    if (!root) return doc;
    doc.root = element_header(*root, path);
    check_attrs(*root, path, "graph", {}, kRootAttrs);
    top_ = &doc.root;
    stack_.push_back(canonical(path));
    children(*root, path, doc.elements);
    stack_.pop_back();
    return doc;
  }

 private:
  void problem(const std::string& file, int line, std::string message) {
    problems_.push_back(Problem{file, line, std::move(message)});
  }

  static std::string canonical(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    return p.string();
  }

  const tinyxml2::XMLElement* open(std::string_view text, const std::string& path, tinyxml2::XMLDocument& xml) {
    if (xml.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      problem(path, xml.ErrorLineNum(), "malformed XML: " + xml_error_text(xml));
      return nullptr;
    }
    const tinyxml2::XMLElement* root = xml.RootElement();
    if (!root || std::string_view(root->Name()) != "graph") {
      problem(path, root ? root->GetLineNum() : 1,
              "the root element must be <graph>, not <" + std::string(root ? root->Name() : "") + ">");
      return nullptr;
    }
    return root;
  }

  static XmlElement element_header(const tinyxml2::XMLElement& e, const std::string& path) {
    XmlElement out;
    out.tag = e.Name();
    out.file = path;
    out.line = e.GetLineNum();
    out.dir = fs::path(path).parent_path().string();
    if (out.dir.empty()) out.dir = ".";
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next())
      out.attrs.emplace_back(a->Name(), a->Value());
    return out;
  }

  // Reports unknown and missing attributes. Returns false only when a required
  // one is missing: an element with an unknown attribute is still used, so that
  // one typo does not cascade into errors about what the element would have done.
  bool check_attrs(const tinyxml2::XMLElement& e, const std::string& path, std::string_view what,
                   const std::vector<std::string_view>& required, const std::vector<std::string_view>& optional) {
    bool ok = true;
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
      std::string_view n = a->Name();
      if (std::find(required.begin(), required.end(), n) == required.end() &&
          std::find(optional.begin(), optional.end(), n) == optional.end()) {
        std::vector<std::string_view> all = required;
        all.insert(all.end(), optional.begin(), optional.end());
        problem(path, e.GetLineNum(),
                "<" + std::string(what) + ">: unknown attribute '" + std::string(n) + "' (allowed: " + join(all) + ")");
      }
    }
    for (std::string_view r : required) {
      if (!e.Attribute(std::string(r).c_str())) {
        problem(path, e.GetLineNum(), "<" + std::string(what) + ">: missing attribute '" + std::string(r) + "'");
        ok = false;
      }
    }
    return ok;
  }

  void children(const tinyxml2::XMLElement& parent, const std::string& path, std::vector<XmlElement>& out) {
    for (const tinyxml2::XMLElement* e = parent.FirstChildElement(); e; e = e->NextSiblingElement()) {
      std::string_view tag = e->Name();
      const ElementSchema* s = nullptr;
      for (const ElementSchema& candidate : schema())
        if (candidate.tag == tag) s = &candidate;
      if (!s) {
        std::vector<std::string_view> tags;
        for (const ElementSchema& c : schema()) tags.push_back(c.tag);
        problem(path, e->GetLineNum(), "unknown element <" + std::string(tag) + "> (allowed in <graph>: " + join(tags) + ")");
        continue;
      }
      bool ok = check_attrs(*e, path, tag, s->required, s->optional);
      XmlElement x = element_header(*e, path);
      if (tag == "stage") {
        for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
          if (std::string_view(c->Name()) != "param") {
            problem(path, c->GetLineNum(),
                    "stage '" + std::string(e->Attribute("name") ? e->Attribute("name") : "") +
                        "': unknown element <" + c->Name() + "> (allowed in <stage>: param)");
            ok = false;
            continue;
          }
          if (!check_attrs(*c, path, "param", {"name", "value"}, {})) {
            ok = false;
            continue;
          }
          x.children.push_back(element_header(*c, path));
        }
      } else if (e->FirstChildElement()) {
        problem(path, e->FirstChildElement()->GetLineNum(),
                "<" + std::string(tag) + "> takes no child elements");
        ok = false;
      }
      if (tag == "plugin") {
        bool has_name = e->Attribute("name"), has_path = e->Attribute("path");
        if (has_name == has_path) {
          problem(path, e->GetLineNum(), "<plugin>: give exactly one of 'name' or 'path'");
          ok = false;
        }
      }
      if (!ok) continue;
      if (tag == "include") {
        include(x, out);
        continue;
      }
      out.push_back(std::move(x));
    }
  }

  void include(const XmlElement& inc, std::vector<XmlElement>& out) {
    const std::string& rel = *inc.attr("file");
    fs::path target = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(inc.dir) / rel;
    std::string target_str = target.lexically_normal().string();
    std::string key = canonical(target_str);
    if (std::find(stack_.begin(), stack_.end(), key) != stack_.end()) {
      problem(inc.file, inc.line, "include '" + rel + "' includes itself (through " + fs::path(stack_.back()).filename().string() + ")");
      return;
    }
    std::string reason;
    const std::optional<std::string> read = read_file(target_str, kMaxTextFileBytes, reason);
    if (!read) {
      const bool missing = reason == std::strerror(ENOENT);
      problem(inc.file, inc.line,
              "include '" + rel + "': " + (missing ? "file not found" : "cannot read it: " + reason) + " (" + target_str + ")");
      return;
    }
    const std::string& text = *read;
    tinyxml2::XMLDocument xml;
    const tinyxml2::XMLElement* root = open(text, target_str, xml);
    if (!root) return;
    check_attrs(*root, target_str, "graph (included)", {}, kRootAttrs);
    // An included graph's settings are defaults: the including graph's own win.
    // (dds_profile is a path: only the top-level file may name one.)
    for (const tinyxml2::XMLAttribute* a = root->FirstAttribute(); a; a = a->Next()) {
      const std::string name = a->Name();
      if (name == "name" || name == "dds_profile" || !top_) continue;
      if (!top_->attr(name)) top_->attrs.emplace_back(name, a->Value());
    }
    stack_.push_back(key);
    children(*root, target_str, out);
    stack_.pop_back();
  }

  std::vector<Problem>& problems_;
  std::vector<std::string> stack_;  // files being read, for include cycles
  XmlElement* top_ = nullptr;       // the top-level <graph>, which inherits included settings
};

}  // namespace

GraphDoc parse_graph_text(std::string_view text, const std::string& path, std::vector<Problem>& problems) {
  return Parser(problems).parse_top(text, path);
}

GraphDoc parse_graph_file(const std::string& path, std::vector<Problem>& problems) {
  std::string reason;
  const std::optional<std::string> text = read_file(path, kMaxTextFileBytes, reason);
  if (!text) {
    problems.push_back(Problem{path, 0, "cannot read graph file: " + reason});
    return {};
  }
  return parse_graph_text(*text, path, problems);
}

}  // namespace alight::detail
