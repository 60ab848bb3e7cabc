#pragma once
// What a stage type declares, for `alight plugins` and the docs.

#include "plugin_registry.hpp"

#include <string>
#include <vector>

namespace alight::detail {

struct PortDescription {
  std::string name, type, doc;
  bool optional = false;
};

struct ParamDescription {
  std::string name, type, default_value, range, unit, doc;
};

struct StageDescription {
  std::string type, doc, plugin, plugin_path;
  std::vector<PortDescription> inputs, outputs;
  std::vector<ParamDescription> params;
  std::vector<std::string> problems;  // the type failed to construct or declares badly
};

/// Creates a stage of the type, lets it declare, and reads what it declared.
StageDescription describe(const StageTypeEntry& entry);

}  // namespace alight::detail
