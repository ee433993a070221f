#include "band_target.hpp"

#include <algorithm>
#include <cstring>

#include <emmintrin.h>

namespace softvs {

namespace {
// memcpy with non-temporal stores: the destination's cache lines are written without being read
// first (a plain store reads each line for ownership: twice the memory traffic). The caller fences.
void stream_copy(void* dst, const void* src, std::size_t bytes) {
    auto* d = static_cast<std::uint8_t*>(dst);
    const auto* s = static_cast<const std::uint8_t*>(src);
    const std::size_t head = std::min(bytes, (16 - reinterpret_cast<std::uintptr_t>(d) % 16) % 16);
    std::memcpy(d, s, head);
    d += head, s += head, bytes -= head;
    for (; bytes >= 16; d += 16, s += 16, bytes -= 16)
        _mm_stream_si128(reinterpret_cast<__m128i*>(d), _mm_loadu_si128(reinterpret_cast<const __m128i*>(s)));
    std::memcpy(d, s, bytes);
}

template <typename T>
void fill_pixels(std::vector<T>& data, const T (&px)[4]) {
    for (std::size_t i = 0; i < data.size(); i += 4) std::copy(px, px + 4, data.begin() + std::ptrdiff_t(i));
}
}  // namespace

void BandTarget::begin(const RenderTarget& target, int y0, int y1, const std::optional<ClearValues>& clear) {
    width_ = target.width(), y0_ = y0, y1_ = y1, format_ = target.format();
    const std::size_t first = std::size_t(y0) * std::size_t(width_),
                      n = std::size_t(y1 - y0) * std::size_t(width_);
    depth_.resize(n);  // the capacity stays: the same band size again allocates nothing
    (format_ == ColorFormat::rgba8 ? color_u8_.resize(4 * n) : color_f32_.resize(4 * n));
    if (clear) {
        std::fill(depth_.begin(), depth_.end(), clear->depth);
        const hlsl::float4& c = clear->color;
        if (format_ == ColorFormat::rgba8)
            fill_pixels(color_u8_, {to_unorm8(c.r), to_unorm8(c.g), to_unorm8(c.b), to_unorm8(c.a)});
        else
            fill_pixels(color_f32_, {c.r, c.g, c.b, c.a});
        return;
    }
    if (target.keeps_depth())
        std::copy_n(target.depth().begin() + std::ptrdiff_t(first), n, depth_.begin());
    else
        std::fill(depth_.begin(), depth_.end(), 1.0f);
    if (format_ == ColorFormat::rgba8)
        std::copy_n(target.color_u8().begin() + std::ptrdiff_t(4 * first), 4 * n, color_u8_.begin());
    else
        std::copy_n(target.color_f32().begin() + std::ptrdiff_t(4 * first), 4 * n, color_f32_.begin());
}

void BandTarget::end(RenderTarget& target) const {
    const std::size_t n = std::size_t(y1_ - y0_) * std::size_t(width_);
    if (format_ == ColorFormat::rgba8)
        stream_copy(target.color_u8_row(y0_), color_u8_.data(), 4 * n);
    else
        stream_copy(target.color_f32_row(y0_), color_f32_.data(), 4 * n * sizeof(float));
    if (target.keeps_depth()) stream_copy(target.depth_row(y0_), depth_.data(), n * sizeof(float));
    _mm_sfence();  // non-temporal stores are weakly ordered: visible before the band is reported done
}

}  // namespace softvs
