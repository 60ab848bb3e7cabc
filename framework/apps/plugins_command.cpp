// `alight plugins`: every stage type on the plugin search path, with its ports
// and parameters, read from the stages' own declarations.

#include "describe.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

namespace alight::app {

int plugins_command(const std::vector<std::string>& dirs, bool json, const std::vector<std::string>& only) {
  using detail::PluginRegistry;
  std::vector<std::string> errors;
  PluginRegistry::instance().load_all(dirs, errors);
  std::vector<detail::StageDescription> stages;
  for (const detail::StageTypeEntry& t : PluginRegistry::instance().types()) {
    if (!only.empty() && std::find(only.begin(), only.end(), t.type->type_name) == only.end()) continue;
    stages.push_back(detail::describe(t));
  }
  for (const std::string& t : only)
    if (std::none_of(stages.begin(), stages.end(), [&](auto& s) { return s.type == t; }))
      errors.push_back("no stage type '" + t + "'");

  if (json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& s : stages) {
      nlohmann::ordered_json j{{"type", s.type}, {"doc", s.doc}, {"plugin", s.plugin}, {"path", s.plugin_path}};
      auto ports = [](const std::vector<detail::PortDescription>& v) {
        nlohmann::ordered_json a = nlohmann::ordered_json::array();
        for (auto& p : v) a.push_back({{"name", p.name}, {"type", p.type}, {"doc", p.doc}, {"optional", p.optional}});
        return a;
      };
      j["inputs"] = ports(s.inputs);
      j["outputs"] = ports(s.outputs);
      nlohmann::ordered_json params = nlohmann::ordered_json::array();
      for (auto& p : s.params)
        params.push_back({{"name", p.name}, {"type", p.type}, {"default", p.default_value}, {"range", p.range},
                          {"unit", p.unit}, {"doc", p.doc}});
      j["params"] = params;
      j["problems"] = s.problems;
      out.push_back(j);
    }
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::string plugin;
    for (const auto& s : stages) {
      if (s.plugin != plugin) {
        plugin = s.plugin;
        std::printf("plugin %s  (%s)\n", s.plugin.c_str(), s.plugin_path.c_str());
      }
      std::printf("\n  %s: %s\n", s.type.c_str(), s.doc.c_str());
      for (const auto& p : s.inputs)
        std::printf("    in   %-14s %-22s %s%s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str(),
                    p.optional ? " (optional)" : "");
      for (const auto& p : s.outputs)
        std::printf("    out  %-14s %-22s %s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str());
      for (const auto& p : s.params) {
        std::string meta = p.type + " = " + p.default_value;
        if (!p.unit.empty()) meta += " " + p.unit;
        if (!p.range.empty()) meta += ", " + p.range;
        std::printf("    param %-13s %-28s %s\n", p.name.c_str(), meta.c_str(), p.doc.c_str());
      }
      for (const auto& p : s.problems) std::printf("    PROBLEM: %s\n", p.c_str());
    }
    if (stages.empty()) std::printf("no stage types found\n");
  }
  for (const std::string& e : errors) std::fprintf(stderr, "alight: %s\n", e.c_str());
  return errors.empty() ? 0 : 1;
}

}  // namespace alight::app
