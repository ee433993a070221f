// registry.hpp — the programs softvs ships, by name, behind one type-erased draw function each.
// This is the only place where the pipeline templates are instantiated for the shipped programs.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rasterizer/draw.hpp"

namespace softvs::programs {

struct ProgramEntry {
    std::string name, summary;
    std::vector<std::string> inputs;   // the In semantics it reads
    std::vector<std::string> globals;  // the globals it declares (the only ones computed for it)
    std::vector<std::string> outputs;  // SV_Position and its varyings, with interpolation
    PipelineStats (*draw)(const ObjectState&, const Mesh&, const RasterState&, RenderTarget&, ThreadPool&);
};

const std::vector<ProgramEntry>& all();
const ProgramEntry* find(std::string_view name);  // nullptr when unknown
std::string names();                              // "a, b, c" for messages

}  // namespace softvs::programs
