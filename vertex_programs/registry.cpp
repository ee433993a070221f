#include "registry.hpp"

#include "ambient_emissive.hpp"
#include "half_lambert.hpp"
#include "lambert_wit.hpp"
#include "lambert_world.hpp"
#include "normals.hpp"
#include "vertex_color.hpp"

namespace softvs::programs {
namespace {

template <typename Out>
std::vector<std::string> describe_outputs() {
    std::vector<std::string> d{"float4 SV_Position"};
    Out o{};
    int index = 0;
    reflect::for_each_member(o, [&](auto& m) {
        using M = std::remove_cvref_t<decltype(m)>;
        if (index++ == 0) return;
        using T = softvs::detail::member_traits<M>;
        const char* q = T::interp == Interpolation::perspective     ? "perspective"
                        : T::interp == Interpolation::noperspective ? "noperspective"
                                                                    : "nointerpolation";
        d.push_back("float" + (T::floats > 1 ? std::to_string(T::floats) : std::string()) + " varying " +
                    std::to_string(index - 1) + " (" + q + ")");
    });
    return d;
}

template <VertexProgram P>
ProgramEntry entry() {
    return {P::name,
            P::summary,
            declared_inputs<typename P::In>(),
            declared_globals<typename P::Globals>(),
            describe_outputs<typename P::Out>(),
            [](Frame& frame, const ObjectState& s, const Mesh& m, const RasterState& r) {
                const auto globals = make_globals<typename P::Globals>(s);
                if constexpr (!requires(typename P::In in) { in.COLOR0; })
                    if (!m.colors.empty()) return frame.draw(WithVertexColor<P>{}, globals, m, r);
                frame.draw(P{}, globals, m, r);
            }};
}

}  // namespace

const std::vector<ProgramEntry>& all() {
    static const std::vector<ProgramEntry> list = {entry<AmbientEmissive>(), entry<LambertWorld>(),
                                                   entry<LambertWit>(), entry<HalfLambert>(),
                                                   entry<Normals>()};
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
