#include "band_target.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include <emmintrin.h>

#include "sanitizers.hpp"

namespace softvs {

namespace {
// The target's rows are written by the CPU's string instructions (`rep movsb`, `rep stosd`): for
// runs of a few KiB they write whole cache lines without reading them first, as non-temporal stores
// do, but into the cache: faster on frames that fit the L3, about 4 % slower on a 4K frame on one
// thread (docs/performance.md, item 22). A string instruction's stores may be reordered among
// themselves but not with later stores: the lock with which the pool learns that a band is done
// orders them before it, with no fence of their own. AddressSanitizer does not see inside asm: under
// it the same writes go through memcpy, whose ranges it checks.
void copy_bytes(void* dst, const void* src, std::size_t bytes) {
    if constexpr (kUnderAddressSanitizer)
        std::memcpy(dst, src, bytes);
    else
        asm volatile("rep movsb" : "+D"(dst), "+S"(src), "+c"(bytes) : : "memory");
}

// `count` copies of a 4-byte value.
void fill_u32(void* dst, std::uint32_t value, std::size_t count) {
    if constexpr (kUnderAddressSanitizer)
        for (auto* d = static_cast<std::uint8_t*>(dst); count > 0; --count, d += 4) std::memcpy(d, &value, 4);
    else
        asm volatile("rep stosl" : "+D"(dst), "+c"(count) : "a"(value) : "memory");
}

// The end of the run of `id` that starts at x, at most hi: eight ids a step.
int run_end(const std::uint32_t* ids, int x, int hi, std::uint32_t id) {
    const __m128i v = _mm_set1_epi32(int(id));
    for (; x + 8 <= hi; x += 8) {
        const __m128i a = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(ids + x)), v);
        const __m128i b = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(ids + x + 4)), v);
        const unsigned same = unsigned(_mm_movemask_ps(_mm_castsi128_ps(a))) |
                              unsigned(_mm_movemask_ps(_mm_castsi128_ps(b))) << 4;
        if (same != 0xFF) return x + std::countr_one(same);
    }
    while (x < hi && ids[x] == id) ++x;
    return x;
}

// COLOR0 at one pixel in scalar code, for runs too short for a kernel: the scalar fragment code's
// operations in its order (stage5_scanline.hpp), which the kernels reproduce lane by lane.
hlsl::float4 gouraud_color(const span::GouraudTriangle& g, float e0, float e1, float e2) {
    const float p0 = e0 * g.kw[0], p1 = e1 * g.kw[1], p2 = e2 * g.kw[2];
    const float inv_p = 1.0f / (p0 + p1 + p2);
    const float q1 = p1 * inv_p, q2 = p2 * inv_p;
    hlsl::float4 c;
    for (int ch = 0; ch < 4; ++ch) c[ch] = g.c0[ch] + q1 * g.dc1[ch] + q2 * g.dc2[ch];
    return c;
}

}  // namespace

std::uint32_t BandTarget::defer(const DeferredTriangle& t) {
    deferred_.push_back(t);
    return std::uint32_t(deferred_.size() - 1);
}

std::uint64_t BandTarget::resolve() {
    if (deferred_.empty()) return 0;
    std::uint64_t colored = 0;
    for (int row = y0_; row < y1_; ++row) {
        Range& r = marked_[std::size_t(row - y0_)];
        std::uint32_t* ids = id_row(row);
        for (int x = r.lo; x < r.hi;) {
            const std::uint32_t id = ids[x];
            const int end = run_end(ids, x + 1, r.hi, id);
            if (id != kNoTriangle) resolve_run(deferred_[id], row, x, end), colored += std::uint64_t(end - x);
            x = end;
        }
        if (r.lo < r.hi) std::fill(ids + r.lo, ids + r.hi, kNoTriangle);
        r = Range{};
    }
    deferred_.clear();
    return colored;
}

// The colours of pixels [x0, x1) of `row`, all kept by t: by the kernel for runs long enough to pay
// its set-up, else by the scalar fragment code's operations (gouraud_color).
void BandTarget::resolve_run(const DeferredTriangle& t, int row, int x0, int x1) {
    std::int64_t e[3];
    for (int i = 0; i < 3; ++i) e[i] = t.c[i] + t.rx[i] * x0 + t.ry[i] * row;
    const int count = x1 - x0;
    if (t.exact && count >= span::kMinKernelSpan) {
        const span::SpanStart start{{double(e[0]), double(e[1]), double(e[2])},
                                    {double(t.rx[0]), double(t.rx[1]), double(t.rx[2])}};
        if (format_ == ColorFormat::rgba8)
            span::kernels().color_rgba8(t.g, start, count, color_u8_row(row) + 4 * x0);
        else
            span::kernels().color_rgba32f(t.g, start, count, color_f32_row(row) + 4 * x0);
        return;
    }
    for (int x = x0; x < x1; ++x, e[0] += t.rx[0], e[1] += t.rx[1], e[2] += t.rx[2]) {
        const hlsl::float4 c = gouraud_color(t.g, float(e[0]), float(e[1]), float(e[2]));
        if (format_ == ColorFormat::rgba8) {
            std::uint8_t* dst = color_u8_row(row) + 4 * x;
            for (int ch = 0; ch < 4; ++ch) dst[ch] = to_unorm8(c[ch]);
        } else {
            std::copy_n(&c[0], 4, color_f32_row(row) + 4 * x);
        }
    }
}

void BandTarget::begin(const RenderTarget& target, int y0, int y1, const std::optional<ClearValues>& clear) {
    width_ = target.width(), y0_ = y0, y1_ = y1, format_ = target.format();
    deferred_.clear(), written_ = 0;
    const std::size_t first = std::size_t(y0) * std::size_t(width_),
                      n = std::size_t(y1 - y0) * std::size_t(width_);
    depth_.resize(n);  // the capacity stays: the same band size again allocates nothing
    // Every id is kNoTriangle between bands (resolve() resets those it used), so a smaller band
    // (an image's last) keeps the buffer as it is, and the next full one does not refill it.
    if (ids_.size() < n) ids_.resize(n, kNoTriangle);
    marked_.assign(std::size_t(y1 - y0), Range{});
    (format_ == ColorFormat::rgba8 ? color_u8_.resize(4 * n) : color_f32_.resize(4 * n));
    clear_ = clear;
    if (clear) {  // nothing is cleared yet: touch() does it where the draws go, end() elsewhere
        const hlsl::float4& c = clear->color;
        const std::uint8_t u8[4] = {to_unorm8(c.r), to_unorm8(c.g), to_unorm8(c.b), to_unorm8(c.a)};
        const void* pixel = format_ == ColorFormat::rgba8 ? static_cast<const void*>(u8) : &c[0];
        const std::size_t size = format_ == ColorFormat::rgba8 ? 4 : 16;
        clear_row_.resize(std::size_t(width_) * size);
        std::memcpy(clear_row_.data(), pixel, size);  // then doubled: a few copies, not one a pixel
        for (std::size_t done = size; done < clear_row_.size(); done *= 2)
            std::memcpy(&clear_row_[done], clear_row_.data(), std::min(done, clear_row_.size() - done));
        ready_.assign(std::size_t(y1 - y0), Range{});
        return;
    }
    ready_.assign(std::size_t(y1 - y0), Range{0, width_});
    if (target.keeps_depth())
        std::copy_n(target.depth().begin() + std::ptrdiff_t(first), n, depth_.begin());
    else
        std::fill(depth_.begin(), depth_.end(), 1.0f);
    if (format_ == ColorFormat::rgba8)
        std::copy_n(target.color_u8().begin() + std::ptrdiff_t(4 * first), 4 * n, color_u8_.begin());
    else
        std::copy_n(target.color_f32().begin() + std::ptrdiff_t(4 * first), 4 * n, color_f32_.begin());
}

// The range grows in blocks of 64 pixels: spans arrive a few pixels apart, and one call per span
// would cost more than clearing the whole row at once.
void BandTarget::widen(int y, int x0, int x1) {
    constexpr int kBlock = 64;
    x0 = x0 / kBlock * kBlock, x1 = std::min(width_, (x1 + kBlock - 1) / kBlock * kBlock);
    Range& r = ready_[std::size_t(y - y0_)];
    if (r.lo >= r.hi) {
        clear_pixels(y, x0, x1), r = Range{x0, x1};
        return;
    }
    if (x0 < r.lo) clear_pixels(y, x0, r.lo), r.lo = x0;
    if (x1 > r.hi) clear_pixels(y, r.hi, x1), r.hi = x1;
}

void BandTarget::clear_pixels(int y, int x0, int x1) {
    std::fill(depth_row(y) + x0, depth_row(y) + x1, clear_->depth);
    if (format_ == ColorFormat::rgba8)
        std::memcpy(color_u8_row(y) + 4 * x0, &clear_row_[4 * std::size_t(x0)], 4 * std::size_t(x1 - x0));
    else
        std::memcpy(color_f32_row(y) + 4 * x0, &clear_row_[16 * std::size_t(x0)], 16 * std::size_t(x1 - x0));
}

// Each row: the touched range from the buffer, the rest of it the clear values (when cleared). The
// target's rows are contiguous, so a row's untouched right part and the next row's untouched left part
// are one run of memory, written by one string instruction instead of two (each costs about 35
// cycles to start: docs/performance.md, item 22).
void BandTarget::end(RenderTarget& target) const {
    const bool f32 = format_ == ColorFormat::rgba32f;
    const std::size_t pixel = f32 ? 16 : 4, width = std::size_t(width_);
    std::uint32_t clear_u32 = 0, clear_depth = 0;  // the clear colour's rgba8 pixel and depth's bits
    if (clear_) std::memcpy(&clear_u32, clear_row_.data(), 4), std::memcpy(&clear_depth, &clear_->depth, 4);
    // The band's pixel i is the target's pixel y0 * width + i.
    auto* const colour = f32 ? static_cast<std::uint8_t*>(static_cast<void*>(target.color_f32_row(y0_)))
                             : target.color_u8_row(y0_);
    float* const depth = target.keeps_depth() ? target.depth_row(y0_) : nullptr;
    const auto* const band_colour =
        f32 ? static_cast<const std::uint8_t*>(static_cast<const void*>(color_f32_.data()))
            : color_u8_.data();
    // Pixels [from, to) as the clear values: rgba8 as one value repeated, rgba32f a row at a time from
    // the clear row (a 16-byte pixel has no string instruction of its own).
    const auto fill_clear = [&](std::size_t from, std::size_t to) {
        if (from >= to) return;
        if (depth) fill_u32(depth + from, clear_depth, to - from);
        if (!f32) return fill_u32(colour + from * pixel, clear_u32, to - from);
        for (std::size_t n = 0; from < to; from += n) {
            n = std::min(to - from, width);
            copy_bytes(colour + from * pixel, clear_row_.data(), n * pixel);
        }
    };
    std::size_t fill_from = 0;  // where the run of untouched pixels not yet written began
    for (int y = y0_; y < y1_; ++y) {
        const std::size_t row = std::size_t(y - y0_) * width;
        const Range r = ready_[std::size_t(y - y0_)];
        const std::size_t lo = std::size_t(std::min(r.lo, width_)), hi = std::max(lo, std::size_t(r.hi));
        if (lo == hi) continue;  // untouched (only a cleared band has such rows): all of it in the run
        fill_clear(fill_from, row + lo);
        copy_bytes(colour + (row + lo) * pixel, band_colour + (row + lo) * pixel, (hi - lo) * pixel);
        if (depth) copy_bytes(depth + row + lo, depth_.data() + row + lo, (hi - lo) * 4);
        fill_from = row + hi;
    }
    fill_clear(fill_from, std::size_t(y1_ - y0_) * width);
}

}  // namespace softvs
