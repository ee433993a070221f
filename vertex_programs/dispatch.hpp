// dispatch.hpp — the one place where a draw's state becomes template arguments, and a program
// becomes a Program (registry.hpp): a name, what it reads and writes, and one type-erased draw.
//
// A draw of program P with DrawState s instantiates, chosen here once per draw:
//   s.arithmetic   P in hlsl::Float, Double or FastRsqrt (a program written over an arithmetic,
//                  `template <typename A> struct ...Of`; a plain struct runs in its own types)
//   s.shading      P itself (Gouraud), or PerPixel<P> (P run on the interpolated inputs)
//   mesh colours   WithVertexColor<P> / PerPixel<P, true> when the mesh has COLOR0 and P does not read it
// and Frame::draw then picks the pixel state (stage6_output_merger.hpp). Subpixel bits, float edges,
// affine interpolation, depth test and blend are runtime values below that, so every combination
// of knobs is compiled: 3 arithmetics x 2 shadings x 2 colour modes x 4 raster paths per program.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "per_pixel.hpp"
#include "rasterizer/draw.hpp"
#include "rasterizer/observe.hpp"
#include "textured.hpp"
#include "two_sided.hpp"
#include "vertex_color.hpp"

namespace softvs {

// What one draw of a type-erased program reads besides the frame.
struct DrawInput {
    const ObjectState& object;
    const GlobalSources& globals;
    const Mesh& mesh;
    const DrawState& state;
};

// One vertex through a program as a draw runs it (the same variant, arithmetic and globals), for
// `softvs explain`: its inputs, the globals it was given, the values the program observed on the way
// (observe.hpp; none for a plain struct), its outputs by name, and the floats the vertex stage stores
// for it (clip position, then the varyings).
struct VertexTrace {
    std::vector<NamedValue> inputs, globals, observed, outputs;
    std::vector<float> shaded;
};

// A vertex program, type-erased: what it declares, and a function that adds a draw of it to a frame.
struct Program {
    std::string name, summary;
    std::vector<std::string> inputs;        // the In semantics it reads
    std::vector<std::string> globals;       // every global it declares, with its type ("float4x4 g_WVP")
    std::vector<std::string> user_globals;  // the ones softvs does not compute: given by name
    std::vector<std::string> outputs;       // SV_Position and its varyings, with interpolation
    bool any_arithmetic = false;            // written over an arithmetic: runs in all three
    // What one shaded vertex and one set-up triangle of a draw take, by shading and by whether the
    // mesh has vertex colours (bytes[per_pixel][colours]), and of a textured draw by shading (at most:
    // with colours, two-sided): what memory estimates multiply the mesh by.
    struct DrawBytes {
        std::size_t shaded_vertex = 0, set_up_triangle = 0;
    };
    DrawBytes bytes[2][2] = {};
    DrawBytes textured_bytes[2] = {};
    const DrawBytes& bytes_for(Shading shading, bool colours, bool textured = false) const {
        const bool per_pixel = shading == Shading::per_pixel;
        return textured && textured_bytes[per_pixel].shaded_vertex ? textured_bytes[per_pixel]
                                                                   : bytes[per_pixel][colours];
    }
    // Stages 1-4 of a draw (5 at Frame::finish). Throws GlobalsError for a user global missing or
    // misshapen, std::invalid_argument for a mesh it cannot read or an arithmetic it is not written for.
    void (*add_to)(Frame&, const DrawInput&) = nullptr;
    // Binds the globals without drawing: throws what add_to would for them.
    void (*check_globals)(const ObjectState&, const GlobalSources&) = nullptr;
    // Vertex `index` of the draw, traced (per-vertex shading only: std::invalid_argument otherwise).
    VertexTrace (*trace_vertex)(const DrawInput&, std::size_t index) = nullptr;
    const void* type = nullptr;  // identifies the C++ type it was made from

    // One draw on its own, rasterized at once.
    PipelineStats draw(const ObjectState& object, const Mesh& mesh, const DrawState& state,
                       RenderTarget& target, ThreadPool& pool, const GlobalSources& sources = {}) const {
        Frame frame(target, pool);
        add_to(frame, {object, sources, mesh, state});
        return frame.finish();
    }
};

namespace detail {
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

// The draw's state with the object's bone palette (skinning.hpp) made into `palette` and used by the
// input assembler, when the object is skinned and the state has none of its own.
inline DrawState with_palette(const DrawInput& in, BonePalette& palette) {
    DrawState state = in.state;
    state.deform = with_bones(state.deform, in.object.bones, in.object.normal_method, palette);
    return state;
}

// V per vertex, textured when the state has texture stages and V can be (Textured), lit from both
// sides when the state asks for it and V can be (TwoSided), else from the front only.
template <VertexProgram V>
void draw_per_vertex(Frame& frame, const typename V::Globals& globals, const Mesh& mesh,
                     const DrawState& state) {
    if (state.textures) {
        if constexpr (programs::Texturable<V>) {
            if constexpr (requires(typename V::In in) { in.NORMAL; })
                if (state.back_faces != CullMode::none)
                    return frame.draw(programs::Textured<V, true>{V{}, state.textures}, globals, mesh, state);
            DrawState one_sided = state;
            one_sided.back_faces = CullMode::none;
            return frame.draw(programs::Textured<V>{V{}, state.textures}, globals, mesh, one_sided);
        }
    }
    if (state.back_faces != CullMode::none) {
        if constexpr (programs::TwoSidedLightable<V>) {
            frame.draw(programs::TwoSided<V>{}, globals, mesh, state);
            return;
        }
    }
    DrawState one_sided = state;
    one_sided.back_faces = CullMode::none;
    frame.draw(V{}, globals, mesh, one_sided);
}

// P drawn with the mesh's colours or without, per vertex or per pixel.
template <VertexProgram P>
void add_variant(Frame& frame, const DrawInput& in) {
    constexpr bool reads_color = requires(typename P::In i) { i.COLOR0; };
    const bool modulate = !reads_color && !in.mesh.colors.empty();
    const auto globals = make_globals<typename P::Globals>(in.object, in.globals);
    BonePalette palette;
    const DrawState state = with_palette(in, palette);
    if constexpr (skins_itself<typename P::In>)  // g_Bones past the object's bones is zero: refused
        if (std::string e = validate_skin(in.mesh, in.object.bones.size()); !e.empty())
            throw std::invalid_argument(e);
    using programs::PerPixel, programs::WithVertexColor;
    if (state.shading == Shading::per_pixel) {
        if constexpr (skins_itself<typename P::In>)
            throw std::invalid_argument(std::string("the program ") + P::name +
                                        " skins the vertex itself (it reads BLENDINDICES), so its inputs "
                                        "cannot be interpolated for per-pixel shading");
        else {
            if constexpr (programs::Texturable<P>)
                if (state.textures) {
                    if (modulate)
                        return frame.draw(programs::TexturedPerPixel<P, true>{state.textures}, globals,
                                          in.mesh, state);
                    return frame.draw(programs::TexturedPerPixel<P>{state.textures}, globals, in.mesh, state);
                }
            if (modulate)
                frame.draw(PerPixel<P, true>{}, globals, in.mesh, state);
            else
                frame.draw(PerPixel<P>{}, globals, in.mesh, state);
        }
    } else {
        if (modulate)
            draw_per_vertex<WithVertexColor<P>>(frame, globals, in.mesh, state);
        else
            draw_per_vertex<P>(frame, globals, in.mesh, state);
    }
}

// The outputs of a program's Out, by member name, from the floats the vertex stage stores.
template <typename Out>
std::vector<NamedValue> named_outputs(const std::vector<float>& floats) {
    std::vector<NamedValue> out;
    std::size_t at = 0;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        auto one = [&]<std::size_t K>() {
            using T = softvs::detail::member_traits<reflect::member_type<Out, K>>;
            NamedValue v{std::string(reflect::member_name<Out, K>),
                         "float" + (T::floats > 1 ? std::to_string(T::floats) : std::string()),
                         T::floats > 1 ? std::vector<std::size_t>{T::floats} : std::vector<std::size_t>{},
                         {}};
            for (std::size_t k = 0; k < T::floats; ++k) v.numbers.push_back(floats[at + k]);
            at += T::floats;
            out.push_back(std::move(v));
        };
        (one.template operator()<I>(), ...);
    }
    (std::make_index_sequence<reflect::member_count<Out>>());
    return out;
}

// Traces vertex `index` with program variant V, whose observer (if it has one) writes to `log`;
// inputs_of names V's inputs.
template <VertexProgram V, typename InputsOf>
VertexTrace trace_with(const V& program, const DrawInput& in, std::size_t index, std::vector<NamedValue>& log,
                       InputsOf&& inputs_of) {
    if (index >= in.mesh.vertex_count())
        throw std::invalid_argument("vertex " + std::to_string(index) + " is past the mesh's last (" +
                                    std::to_string(in.mesh.vertex_count()) + " vertices)");
    BonePalette palette;
    const DrawState state = with_palette(in, palette);
    // The bones the mesh's indices name: g_Bones's (the object's) or the input assembler's palette.
    const bool skinned = skins_itself<typename V::In> || state.deform.bones;
    const std::size_t bones = skins_itself<typename V::In> ? in.object.bones.size()
                              : skinned                    ? state.deform.bones->bones.size()
                                                           : 0;
    for (const std::string& e :
         {validate_streams(in.mesh), validate_morph_weights(in.mesh, state.deform.morph_weights),
          skinned ? validate_skin(in.mesh, bones) : std::string()})
        if (!e.empty()) throw std::invalid_argument(e);
    check_inputs<typename V::In>(in.mesh);
    const auto globals = make_globals<typename V::Globals>(in.object, in.globals);
    const auto input = fetch_vertex<typename V::In>(in.mesh, index, state.deform);
    const auto floats = OutputLayout<typename V::Out>::to_floats(program(input, globals));
    VertexTrace t{inputs_of(input), named_members(globals), log, {}, {floats.begin(), floats.end()}};
    t.outputs = named_outputs<typename V::Out>(t.shaded);
    return t;
}

// P traced as add_variant draws it: itself, or with the mesh's colours (WithVertexColor).
template <VertexProgram P>
VertexTrace trace_variant(const DrawInput& in, std::size_t index) {
    if (in.state.shading == Shading::per_pixel)
        throw std::invalid_argument(
            "explain traces per-vertex shading; the per-pixel knob runs the program "
            "at every pixel");
    std::vector<NamedValue> log;
    P program{};
    if constexpr (requires { program.observe.log; }) program.observe.log = &log;
    constexpr bool reads_color = requires(typename P::In i) { i.COLOR0; };
    if (!reads_color && !in.mesh.colors.empty()) {
        const programs::WithVertexColor<P> wrapped{program};
        return trace_with(wrapped, in, index, log, [](const auto& input) {
            std::vector<NamedValue> v = named_members(static_cast<const typename P::In&>(input));
            v.push_back(named_value("COLOR0", input.COLOR0));
            return v;
        });
    }
    return trace_with(program, in, index, log, [](const auto& input) { return named_members(input); });
}

// The bytes one vertex and one triangle of a draw of program variant V take.
template <VertexProgram V>
constexpr Program::DrawBytes draw_bytes() {
    return {
        sizeof(ClipVertex<OutputLayout<typename V::Out>::floats>) + sizeof(WindowVertex) + 1,  // + outcode
        sizeof(SetupTriangle<OutputLayout<typename V::Out>::varying_floats>)};
}

template <typename T>
inline constexpr char type_tag = 0;  // one address per type, the same in every translation unit

template <VertexProgram P>
Program describe() {
    Program p;
    p.name = P::name;
    p.check_globals = [](const ObjectState& s, const GlobalSources& g) {
        (void)make_globals<typename P::Globals>(s, g);
    };
    if constexpr (requires { P::summary; }) p.summary = P::summary;
    p.inputs = declared_inputs<typename P::In>();
    p.globals = describe_globals<typename P::Globals>();
    p.user_globals = user_globals<typename P::Globals>();
    p.outputs = describe_outputs<typename P::Out>();
    using programs::PerPixel, programs::WithVertexColor;
    constexpr bool reads_color = requires(typename P::In i) { i.COLOR0; };
    p.bytes[0][0] = draw_bytes<P>();
    p.bytes[0][1] = reads_color ? draw_bytes<P>() : draw_bytes<WithVertexColor<P>>();
    if constexpr (!skins_itself<typename P::In>) {  // per-pixel shading interpolates the inputs
        p.bytes[1][0] = draw_bytes<PerPixel<P>>();
        p.bytes[1][1] = reads_color ? draw_bytes<PerPixel<P>>() : draw_bytes<PerPixel<P, true>>();
    }
    if constexpr (programs::Texturable<P> && !skins_itself<typename P::In>) {
        p.textured_bytes[0] = draw_bytes<programs::Textured<P, true>>();
        p.textured_bytes[1] = draw_bytes<programs::TexturedPerPixel<P, true>>();
    }
    return p;
}
}  // namespace detail

// A plain program struct: it runs in the arithmetic its own types say.
template <VertexProgram P>
Program make_program() {
    Program p = detail::describe<P>();
    p.type = &detail::type_tag<P>;
    p.add_to = [](Frame& frame, const DrawInput& in) {
        if (in.state.arithmetic != Arithmetic::float32)
            throw std::invalid_argument(std::string("the program ") + P::name +
                                        " is a plain struct, so it runs in its own arithmetic only: write it "
                                        "as template <typename A> struct ...Of with SOFTVS_ARITHMETIC(A) for "
                                        "the others");
        detail::add_variant<P>(frame, in);
    };
    p.trace_vertex = [](const DrawInput& in, std::size_t index) {
        return detail::trace_variant<P>(in, index);
    };
    return p;
}

// A program written over an arithmetic (template <typename A> struct ...Of): all three.
template <template <typename> typename POf>
Program make_program() {
    using P = POf<hlsl::Float>;
    Program p = detail::describe<P>();
    p.any_arithmetic = true;
    p.type = &detail::type_tag<P>;
    p.add_to = [](Frame& frame, const DrawInput& in) {
        switch (in.state.arithmetic) {
            case Arithmetic::float32:
                return detail::add_variant<POf<hlsl::Float>>(frame, in);
            case Arithmetic::float64:
                return detail::add_variant<POf<hlsl::Double>>(frame, in);
            case Arithmetic::fast_rsqrt:
                return detail::add_variant<POf<hlsl::FastRsqrt>>(frame, in);
        }
    };
    // In Observed<A>: A's scalar and operations, with the program's observe() calls recorded.
    p.trace_vertex = [](const DrawInput& in, std::size_t index) {
        switch (in.state.arithmetic) {
            case Arithmetic::float32:
                return detail::trace_variant<POf<hlsl::Observed<hlsl::Float>>>(in, index);
            case Arithmetic::float64:
                return detail::trace_variant<POf<hlsl::Observed<hlsl::Double>>>(in, index);
            case Arithmetic::fast_rsqrt:
                return detail::trace_variant<POf<hlsl::Observed<hlsl::FastRsqrt>>>(in, index);
        }
        return VertexTrace{};
    };
    return p;
}

}  // namespace softvs
