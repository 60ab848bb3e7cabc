#pragma once
#include "engine.hpp"
#include "graph_file.hpp"

namespace alight::detail {

/// Creates the stages, applies parameters and connections and validates the
/// whole graph. Returns nullptr when any problem was found (all are appended).
std::unique_ptr<Engine> build_engine(const GraphDoc& doc, const LoadOptions& options, std::vector<Problem>& problems);

}  // namespace alight::detail
