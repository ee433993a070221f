// stage4_bin.hpp — binning: which set-up triangles touch which band of rows.
//
// The screen is cut into bands of kBandRows rows. A band is the unit of ownership: exactly one
// thread rasterizes it, and it replays its triangles in submission order. That alone makes every
// pixel's result independent of the thread count.
//
// Setup runs in parallel over chunks of consecutive triangles; each chunk keeps its own triangles
// and its own per-band lists, so binning needs no locks, and reading the chunks in chunk order
// restores submission order exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "stage3_setup.hpp"

namespace softvs {

inline constexpr int kBandRows = 32;

inline int band_count(int height) { return (height + kBandRows - 1) / kBandRows; }

// Aligned to a cache line: two threads setting up neighbouring chunks push to their own vectors,
// and with the vectors' ends on one line every push would move that line between the cores (this
// alone took setup of workload (b) from about 1.1x to about 1.5x faster on two threads than on one).
template <std::size_t V>
struct alignas(64) BinnedChunk {
    std::vector<SetupTriangle<V>> triangles;        // in submission order (clipped fans in order)
    std::vector<std::vector<std::uint32_t>> bands;  // bands[b] = indices into `triangles`
    std::vector<std::uint32_t> sources;             // each one's index-buffer triangle, when traced

    // Empties the chunk for reuse, keeping its memory: a frame drawn again allocates nothing (and
    // takes no page faults, which two threads would serialise on in the kernel).
    void reset(int band_count) {
        triangles.clear(), sources.clear();
        bands.resize(std::size_t(band_count));
        for (auto& b : bands) b.clear();
    }

    // Returns whether it was kept (it covers a pixel row of the viewport).
    bool add(const SetupTriangle<V>& t) {
        if (t.row_begin >= t.row_end) return false;
        const auto index = std::uint32_t(triangles.size());
        triangles.push_back(t);
        // Setup clamps the rows to the viewport's, so they are not negative: a shift divides them.
        const unsigned last = unsigned(t.row_end - 1) / kBandRows;
        for (unsigned b = unsigned(t.row_begin) / kBandRows; b <= last; ++b) bands[b].push_back(index);
        return true;
    }
};

}  // namespace softvs
