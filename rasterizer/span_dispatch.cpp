// span_dispatch.cpp — which span kernel runs (span_kernel.hpp): the widest instruction set the CPU
// and the OS support, chosen once.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "rasterizer/span_kernel.hpp"

namespace softvs::span {

// The kernels of each instruction set, defined in span_kernel.cpp compiled with its -m flags.
#define SOFTVS_SPAN_DECLARE(ns)                                                                              \
    namespace ns {                                                                                           \
    std::uint64_t rgba8(const GouraudTriangle&, const SpanStart&, int, float*, std::uint8_t*);               \
    BoxCounts rgba8_box(const GouraudTriangle&, const BoxStart&, int, int, int, int, float*, std::uint8_t*); \
    std::uint64_t rgba8_rows(const GouraudTriangle&, const double*, const RowSpan*, int, int, float*,        \
                             std::uint8_t*);                                                                 \
    std::uint64_t rgba32f(const GouraudTriangle&, const SpanStart&, int, float*, float*);                    \
    std::uint64_t depth_only(const GouraudTriangle&, const SpanStart&, int, float*, std::uint32_t*,          \
                             std::uint32_t);                                                                 \
    void color_rgba8(const GouraudTriangle&, const SpanStart&, int, std::uint8_t*);                          \
    void color_rgba32f(const GouraudTriangle&, const SpanStart&, int, float*);                               \
    void window_lanes(const float*, const float*, const float*, const float*, int, const WindowParams&,      \
                      WindowVertex*);                                                                        \
    }
SOFTVS_SPAN_DECLARE(sse2)
SOFTVS_SPAN_DECLARE(avx2)
SOFTVS_SPAN_DECLARE(avx512)
#undef SOFTVS_SPAN_DECLARE
// Setup's triage kernel: AVX2's and AVX-512's (SSE2 has no 32 x 32 -> 64-bit multiply of its own).
namespace avx2 {
void triage(const TriageParams&, std::size_t, std::size_t, Triage*);
}
namespace avx512 {
void triage(const TriageParams&, std::size_t, std::size_t, Triage*);
}
namespace avx512_8 {  // the span kernels with 8 lanes a step, in AVX-512's 256-bit registers
BoxCounts rgba8_box(const GouraudTriangle&, const BoxStart&, int, int, int, int, float*, std::uint8_t*);
}
namespace avx512 {
// A box at most 8 px wide takes steps of 8 lanes: a 16-lane step would spend half its lanes on
// pixels past the box. Measured faster on the AMD EPYC this was tuned on (docs/performance.md), whose
// 512-bit operations may cost more than two 256-bit ones; why, this VM's lack of counters hides.
BoxCounts rgba8_box_by_width(const GouraudTriangle& t, const BoxStart& b, int first, int count, int rows,
                             int width, float* depth, std::uint8_t* color) {
    return count <= 8 ? avx512_8::rgba8_box(t, b, first, count, rows, width, depth, color)
                      : avx512::rgba8_box(t, b, first, count, rows, width, depth, color);
}
}  // namespace avx512

std::string_view to_string(Isa isa) {
    switch (isa) {
        case Isa::sse2:
            return "sse2";
        case Isa::avx2:
            return "avx2";
        case Isa::avx512:
            return "avx512";
    }
    return "?";
}

bool supported(Isa isa) {
    // __builtin_cpu_supports also checks that the OS saves the YMM/ZMM registers (XCR0).
    switch (isa) {
        case Isa::sse2:
            return true;  // x86-64's baseline
        case Isa::avx2:
            return __builtin_cpu_supports("avx2");
        case Isa::avx512:
            return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                   __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
    }
    return false;
}

// SSE2's box side: with 4 lanes a step, the 4K sphere measured slower with boxes of up to 96 px
// than with the walk above 32 (docs/performance.md, item 24).
constexpr int kSse2BoxSide = 32;
static_assert(kSse2BoxSide <= kMaxBoxSide);

// The same members in the same order for each instruction set's namespace.
#define SOFTVS_SPAN_KERNELS(ns, box, box_side, triage, vertex_lanes)                       \
    Kernels {                                                                              \
        isa, ns::rgba8, box, ns::rgba8_rows, ns::rgba32f, ns::depth_only, ns::color_rgba8, \
            ns::color_rgba32f, ns::window_lanes, triage, box_side, vertex_lanes            \
    }
Kernels kernels_for(Isa isa) {
    switch (isa) {
        case Isa::sse2:
            return SOFTVS_SPAN_KERNELS(sse2, sse2::rgba8_box, kSse2BoxSide, nullptr, 4);
        case Isa::avx2:
            return SOFTVS_SPAN_KERNELS(avx2, avx2::rgba8_box, kMaxBoxSide, avx2::triage, 8);
        case Isa::avx512:
            return SOFTVS_SPAN_KERNELS(avx512, avx512::rgba8_box_by_width, kMaxBoxSide, avx512::triage, 8);
    }
#undef SOFTVS_SPAN_KERNELS
    throw std::logic_error("unknown instruction set");
}

namespace {
Kernels choose() {
    if (const char* name = std::getenv("SOFTVS_SPAN_ISA"); name && *name) {
        for (Isa isa : {Isa::sse2, Isa::avx2, Isa::avx512})
            if (to_string(isa) == name) {
                if (!supported(isa))
                    throw std::runtime_error(std::string("SOFTVS_SPAN_ISA=") + name +
                                             ": this CPU does not support it");
                return kernels_for(isa);
            }
        throw std::runtime_error(std::string("SOFTVS_SPAN_ISA=") + name +
                                 ": not an instruction set (sse2, avx2, avx512)");
    }
    for (Isa isa : {Isa::avx512, Isa::avx2})
        if (supported(isa)) return kernels_for(isa);
    return kernels_for(Isa::sse2);
}
}  // namespace

const Kernels& kernels() {
    static const Kernels chosen = choose();  // a property of the machine, fixed for the process
    return chosen;
}

}  // namespace softvs::span

namespace softvs {

namespace {
int checked_vertex_lanes(long lanes, const std::string& what) {
    if (lanes != 4 && lanes != 8) throw std::runtime_error(what + ": the vertex stage runs in 4 or 8 lanes");
    if (lanes == 8 && !span::supported(span::Isa::avx2))
        throw std::runtime_error(what + ": 8 lanes need avx2, which this CPU does not have");
    return int(lanes);
}
// SOFTVS_VERTEX_LANES's lanes, or 0 when it is not set.
int environment_vertex_lanes() {
    const char* lanes = std::getenv("SOFTVS_VERTEX_LANES");
    if (!lanes || !*lanes) return 0;
    const std::string what = std::string("SOFTVS_VERTEX_LANES=") + lanes;
    char* end = nullptr;
    const long n = std::strtol(lanes, &end, 10);
    if (*end != '\0') throw std::runtime_error(what + ": not a number of lanes (4 or 8)");
    return checked_vertex_lanes(n, what);
}
}  // namespace

int vertex_lanes(int requested, int widest) {
    if (requested != 0)
        return checked_vertex_lanes(requested, "vertex_lanes(" + std::to_string(requested) + ")");
    static const int from_environment = environment_vertex_lanes();  // as kernels(): read once
    if (from_environment != 0) return from_environment;
    return widest < 8 ? 4 : span::kernels().vertex_lanes;
}

}  // namespace softvs
