#include "texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace softvs {

std::size_t Texture::bytes() const {
    std::size_t n = 0;
    for (const TextureLevel& l : levels) n += l.texels.size() * sizeof(hlsl::float4);
    return n;
}

namespace {
// The next level: each texel the mean of the 2x2 above it, clamped to the finer level's edge (so a
// dimension of 1 repeats its texel).
TextureLevel half_level(const TextureLevel& a) {
    TextureLevel b;
    b.width = std::max(1, a.width / 2), b.height = std::max(1, a.height / 2);
    b.texels.resize(std::size_t(b.width) * std::size_t(b.height));
    for (int j = 0; j < b.height; ++j)
        for (int i = 0; i < b.width; ++i) {
            const int i0 = std::min(2 * i, a.width - 1), i1 = std::min(2 * i + 1, a.width - 1);
            const int j0 = std::min(2 * j, a.height - 1), j1 = std::min(2 * j + 1, a.height - 1);
            b.texels[std::size_t(j) * std::size_t(b.width) + std::size_t(i)] =
                ((a.at(i0, j0) + a.at(i1, j0)) + (a.at(i0, j1) + a.at(i1, j1))) * 0.25f;
        }
    return b;
}

const char* filter_name(Filter f) { return f == Filter::nearest ? "NEAREST" : "LINEAR"; }
const char* wrap_name(Wrap w) {
    return w == Wrap::repeat ? "REPEAT" : w == Wrap::clamp_to_edge ? "CLAMP_TO_EDGE" : "MIRRORED_REPEAT";
}

// floor(x) as an int for any float: huge coordinates are clamped (they have no fraction left), NaN is 0.
int floor_index(float x) {
    if (!(x == x)) return 0;
    return int(std::floor(std::clamp(x, -1073741824.0f, 1073741824.0f)));
}
}  // namespace

Texture make_texture(std::string name, int width, int height, std::vector<hlsl::float4> texels) {
    if (width <= 0 || height <= 0)
        throw std::invalid_argument(name + ": an image of " + std::to_string(width) + " x " +
                                    std::to_string(height) + " texels");
    if (texels.size() != std::size_t(width) * std::size_t(height))
        throw std::invalid_argument(name + ": " + std::to_string(texels.size()) + " texels for " +
                                    std::to_string(width) + " x " + std::to_string(height));
    Texture t;
    t.name = std::move(name);
    t.levels.push_back({width, height, std::move(texels)});
    while (t.levels.back().width > 1 || t.levels.back().height > 1)
        t.levels.push_back(half_level(t.levels.back()));
    return t;
}

std::string to_string(const Sampler& s) {
    std::string min = filter_name(s.min);
    if (s.mip != MipFilter::none) min += s.mip == MipFilter::nearest ? "_MIPMAP_NEAREST" : "_MIPMAP_LINEAR";
    return min + " / " + filter_name(s.mag) + ", " + wrap_name(s.wrap_s) + " x " + wrap_name(s.wrap_t);
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linear_to_srgb(float c) {
    return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

int wrap_index(Wrap wrap, int i, int size) {
    switch (wrap) {
        case Wrap::clamp_to_edge:
            return std::clamp(i, 0, size - 1);
        case Wrap::repeat:
            return ((i % size) + size) % size;
        case Wrap::mirrored_repeat: {
            const int period = 2 * size;
            const int a = ((i % period) + period) % period - size;
            return (size - 1) - (a >= 0 ? a : -(1 + a));
        }
    }
    return 0;
}

float texture_lod(int width, int height, hlsl::float2 ddx, hlsl::float2 ddy) {
    const float ux = ddx.x * float(width), vx = ddx.y * float(height);
    const float uy = ddy.x * float(width), vy = ddy.y * float(height);
    const float rho = std::max(std::sqrt(ux * ux + vx * vx), std::sqrt(uy * uy + vy * vy));
    return std::log2(rho);
}

hlsl::float4 sample_level(const TextureLevel& level, const Sampler& s, Filter filter, hlsl::float2 st) {
    const auto fetch = [&](int i, int j) {
        hlsl::float4 t =
            level.at(wrap_index(s.wrap_s, i, level.width), wrap_index(s.wrap_t, j, level.height));
        if (s.srgb)
            for (int c = 0; c < 3; ++c) t[c] = srgb_to_linear(t[c]);
        return t;
    };
    // A coordinate that is not finite (a degenerate transform, a helper pixel past the horizon) reads
    // as 0: a texel, not a NaN colour.
    const float u = std::isfinite(st.x) ? st.x * float(level.width) : 0.0f;
    const float v = std::isfinite(st.y) ? st.y * float(level.height) : 0.0f;
    if (filter == Filter::nearest) return fetch(floor_index(u), floor_index(v));
    const float x = u - 0.5f, y = v - 0.5f;
    const int i = floor_index(x), j = floor_index(y);
    const float a = x - std::floor(x), b = y - std::floor(y);  // the fractions
    return (((1 - a) * (1 - b)) * fetch(i, j) + (a * (1 - b)) * fetch(i + 1, j)) +
           (((1 - a) * b) * fetch(i, j + 1) + (a * b) * fetch(i + 1, j + 1));
}

hlsl::float4 sample(const Texture& texture, const Sampler& s, hlsl::float2 st, hlsl::float2 ddx,
                    hlsl::float2 ddy) {
    const TextureLevel& base = texture.levels.front();
    const float lambda = texture_lod(base.width, base.height, ddx, ddy);
    const float c =
        s.mag == Filter::linear && s.min == Filter::nearest && s.mip != MipFilter::none ? 0.5f : 0.0f;
    if (!(lambda > c) || s.mip == MipFilter::none)  // magnified (or rho 0 or NaN), or no mips
        return sample_level(base, s, !(lambda > c) ? s.mag : s.min, st);
    const int q = int(texture.levels.size()) - 1;
    const float l = std::min(lambda, 1000.0f);  // GL's default TEXTURE_MAX_LOD
    if (s.mip == MipFilter::nearest) {
        const int d = l <= 0.5f ? 0 : std::min(q, int(std::ceil(l + 0.5f)) - 1);
        return sample_level(texture.levels[std::size_t(d)], s, s.min, st);
    }
    const int d1 = std::min(q, int(std::floor(l))), d2 = std::min(q, d1 + 1);
    const float f = l - std::floor(l);
    const hlsl::float4 t1 = sample_level(texture.levels[std::size_t(d1)], s, s.min, st);
    if (d1 == d2) return t1;
    const hlsl::float4 t2 = sample_level(texture.levels[std::size_t(d2)], s, s.min, st);
    return (1 - f) * t1 + f * t2;
}

}  // namespace softvs
