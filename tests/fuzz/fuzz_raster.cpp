// fuzz_raster — the pipeline from clip space on: clipping, setup, binning and scanline conversion of
// a few triangles whose clip-space coordinates and attributes are arbitrary floats (NaN, Inf, huge,
// denormal), into a small target with arbitrary raster state, through a pass-through program.
//
// Besides what the sanitizers catch, it checks what must hold for any input: every fragment writes
// red = 1 (the pixel stage's constant), so a pixel whose red is still 0 was never written and must
// keep the clear colour and depth exactly (no NaN leaking into untouched pixels); with Blend::add
// red counts the writes, so it sums to fragments_written and no pixel is written more often than
// there are set-up triangles.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

#include "rasterizer/draw.hpp"

namespace {

using namespace softvs;
using namespace softvs::hlsl;

// SV_Position is (POSITION, TEXCOORD0.x): the mesh streams carry the whole clip-space position,
// w included. One varying of each interpolation mode.
struct Probe {
    static constexpr const char* name = "fuzz_probe";
    struct In {
        float3 POSITION;
        float2 TEXCOORD0;
        float4 COLOR0;
    };
    struct Globals {};
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
        noperspective<float2> TEXCOORD0;
        nointerpolation<float4> COLOR1;
    };
    Out operator()(const In& in, const Globals&) const {
        return {float4(in.POSITION, in.TEXCOORD0.x), in.COLOR0, float2(in.TEXCOORD0.y, in.COLOR0.x),
                float4(in.COLOR0.w, in.TEXCOORD0.y, in.COLOR0.z, in.COLOR0.y)};
    }
    float4 pixel(const Out& o, const Globals&) const {
        return float4(1.0f, o.COLOR0.y + o.COLOR0.w, o.TEXCOORD0.x * o.TEXCOORD0.y, o.COLOR1.x);
    }
};

// The input as a stream of decisions; past its end every read is 0.
class Reader {
  public:
    Reader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
    std::uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
    float number() {
        // clang-format off
        static constexpr float kSpecial[] = {
            0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 2.0f,
            std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN(),
            std::numeric_limits<float>::signaling_NaN(), std::numeric_limits<float>::infinity(),
            -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::max(),
            -std::numeric_limits<float>::max(), std::numeric_limits<float>::min(),
            std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
            1e-30f, 1e30f, 1e20f, -1e20f, 1e-7f, 0.99999994f, 1.0000001f, 65536.0f,
            2097152.0f, 2147483648.0f, 1e-38f, 3e38f, -1e-45f, 0.25f, -0.5f, 1e6f};
        // clang-format on
        const std::uint8_t tag = byte();
        if (tag < 0x40) return kSpecial[tag % std::size(kSpecial)];
        if (tag < 0x80) return float(int(tag) - 0x60) / 16.0f;  // -2 .. 1.94: on screen
        std::uint32_t bits = 0;
        for (int i = 0; i < 4; ++i) bits = bits << 8 | byte();
        return std::bit_cast<float>(bits);
    }

  private:
    const std::uint8_t* p_;
    const std::uint8_t* end_;
};

ThreadPool& pool(bool two_threads, bool keep_denormals) {
    static ThreadPool pools[4] = {ThreadPool(1, Denormals::flush), ThreadPool(1, Denormals::keep),
                                  ThreadPool(2, Denormals::flush), ThreadPool(2, Denormals::keep)};
    return pools[2 * two_threads + keep_denormals];
}

[[noreturn]] void violated(const char* what, int x, int y, float4 c, float depth) {
    std::fprintf(stderr, "fuzz_raster: %s at pixel (%d, %d): colour (%g, %g, %g, %g), depth %g\n", what, x, y,
                 double(c.r), double(c.g), double(c.b), double(c.a), double(depth));
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // Bytes: width-1, height-1, config index, flags f (cull, depth test, blend, format, depth write,
    // threads), flags g (denormals, index kind, second draw, sample offset [+2 bytes]), triangles-1,
    // [vertices-1 when indexed], 9 numbers per vertex (position, w and a texcoord, colour), indices.
    Reader in(data, size);
    const int width = 1 + in.byte() % 64, height = 1 + in.byte() % 64;
    DrawState state;
    {  // the raster knobs: subpixel bits, affine, float edges, every combination
        const std::uint8_t c = in.byte();
        constexpr int kBits[] = {8, 4, 12, 16};
        state.raster = {kBits[c % 4], (c & 4) != 0, (c & 8) != 0};
    }
    const std::uint8_t f = in.byte(), g = in.byte();
    state.cull = CullMode(f % 3);
    state.depth_test = DepthTest((f >> 2) % 3);
    state.blend = (f & 0x10) ? Blend::add : Blend::replace;
    ColorFormat format = (f & 0x20) ? ColorFormat::rgba8 : ColorFormat::rgba32f;
    state.depth_write = (f & 0x40) != 0;
    const bool two_threads = (f & 0x80) != 0, keep_denormals = (g & 1) != 0, second_draw = (g & 8) != 0;
    if (g & 16) state.sample_dx = in.byte() / 255.0 - 0.5, state.sample_dy = in.byte() / 255.0 - 0.5;

    const int triangles = 1 + in.byte() % 8;
    const int index_kind = ((g >> 1) & 3) % 3;  // none, 16-bit, 32-bit
    const int vertices = index_kind == 0 ? 3 * triangles : 1 + in.byte() % 8;
    Mesh mesh;
    for (int v = 0; v < vertices; ++v) {
        float n[9];
        for (float& x : n) x = in.number();
        mesh.positions.emplace_back(n[0], n[1], n[2]);
        mesh.texcoords.emplace_back(n[3], n[4]);
        mesh.colors.emplace_back(n[5], n[6], n[7], n[8]);
    }
    if (index_kind != 0) {
        std::vector<std::uint32_t> idx;
        // 255 names the vertex one past the end: the draw must refuse it.
        for (int i = 0; i < 3 * triangles; ++i) {
            const std::uint8_t b = in.byte();
            idx.push_back(b == 255 ? std::uint32_t(vertices) : b % std::uint32_t(vertices));
        }
        if (index_kind == 1)
            mesh.indices = std::vector<std::uint16_t>(idx.begin(), idx.end());
        else
            mesh.indices = std::move(idx);
    }

    const float clear_depth = state.depth_test == DepthTest::greater ? 0.0f : 1.0f;
    RenderTarget target(width, height, format);
    target.clear({0, 0, 0, 0}, clear_depth);
    PipelineStats st;
    try {
        Frame frame(target, pool(two_threads, keep_denormals));
        frame.draw(Probe{}, {}, mesh, state);
        if (second_draw) {
            DrawState other = state;
            other.cull = CullMode((int(state.cull) + 1) % 3);
            frame.draw(Probe{}, {}, mesh, other);
        }
        st = frame.finish();
    } catch (const std::invalid_argument&) {
        return 0;  // an index out of range: refused before anything is drawn
    }

    if (st.fragments_written > st.fragments_tested) {
        std::fprintf(stderr, "fuzz_raster: more fragments written than tested\n");
        std::abort();
    }
    double red_sum = 0;
    long long touched = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float4 c = target.pixel(x, y);
            const float depth = target.depth()[std::size_t(y) * std::size_t(width) + std::size_t(x)];
            if (c.r == 0.0f) {
                if (!(c.g == 0.0f && c.b == 0.0f && c.a == 0.0f))
                    violated("an unwritten pixel changed colour", x, y, c, depth);
                if (depth != clear_depth) violated("an unwritten pixel changed depth", x, y, c, depth);
                continue;
            }
            ++touched;
            red_sum += c.r;
            if (state.blend == Blend::add && format == ColorFormat::rgba32f) {
                if (!(c.r == std::floor(c.r) && c.r >= 1.0f && double(c.r) <= double(st.triangles_drawn)))
                    violated("a pixel was written more often than there are triangles", x, y, c, depth);
            } else if (c.r != 1.0f) {
                violated("a written pixel's red is not the pixel stage's 1", x, y, c, depth);
            }
        }
    if (std::uint64_t(touched) > st.fragments_written) {
        std::fprintf(stderr, "fuzz_raster: %lld pixels written, %llu fragments counted\n", touched,
                     static_cast<unsigned long long>(st.fragments_written));
        std::abort();
    }
    if (state.blend == Blend::add && format == ColorFormat::rgba32f &&
        red_sum != double(st.fragments_written)) {
        std::fprintf(stderr, "fuzz_raster: red sums to %g, %llu fragments counted\n", red_sum,
                     static_cast<unsigned long long>(st.fragments_written));
        std::abort();
    }
    return 0;
}
