#include "describe.hpp"

#include "engine.hpp"

namespace alight::detail {

StageDescription describe(const StageTypeEntry& entry) {
  StageDescription d;
  d.type = entry.type->type_name;
  d.doc = entry.type->doc ? entry.type->doc : "";
  d.plugin = entry.plugin->name;
  d.plugin_path = entry.plugin->path;
  Engine engine;
  StageRuntime s(&engine, 0, "describe");
  s.type_entry = entry.type;
  char error[256] = {};
  s.stage = entry.type->create(error, sizeof error);
  if (!s.stage) {
    d.problems.push_back(std::string("failed to construct: ") + error);
    return d;
  }
  try {
    StageSpec spec(&s.spec);
    s.stage->declare(spec);
  } catch (const std::exception& ex) {
    d.problems.push_back(std::string("declare() threw: ") + ex.what());
  }
  d.problems.insert(d.problems.end(), s.spec.problems.begin(), s.spec.problems.end());
  for (auto& p : s.spec.params)
    if (auto err = p->check_default()) d.problems.push_back("parameter '" + p->name + "': default " + *err);
  for (auto& in : s.spec.inputs) d.inputs.push_back({in->name, in->type_name, in->doc, in->optional});
  for (auto& out : s.spec.outputs) d.outputs.push_back({out->name, out->type_name, out->doc, false});
  for (auto& p : s.spec.params)
    d.params.push_back({p->name, std::string(p->type_name()), p->default_string(), p->range_string(), p->unit, p->doc});
  return d;
}

}  // namespace alight::detail
