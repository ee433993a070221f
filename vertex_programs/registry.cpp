#include "registry.hpp"

namespace softvs::programs {

// One translation unit each (entry_*.cpp): the pipeline instantiated per program.
ProgramEntry ambient_emissive_entry();
ProgramEntry lambert_world_entry();
ProgramEntry lambert_wit_entry();
ProgramEntry half_lambert_entry();
ProgramEntry normals_entry();

const std::vector<ProgramEntry>& all() {
    static const std::vector<ProgramEntry> list = {ambient_emissive_entry(), lambert_world_entry(),
                                                   lambert_wit_entry(), half_lambert_entry(),
                                                   normals_entry()};
    return list;
}

const ProgramEntry* find(std::string_view name) {
    for (const ProgramEntry& e : all())
        if (e.name == name) return &e;
    return nullptr;
}

std::string names() {
    std::string s;
    for (const ProgramEntry& e : all()) s += (s.empty() ? "" : ", ") + e.name;
    return s;
}

}  // namespace softvs::programs
