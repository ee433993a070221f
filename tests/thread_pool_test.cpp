// thread_pool_test.cpp — parallel_for runs every index exactly once, on threads whose worker numbers
// are within the pool's size, and returns only when every index has finished: over thousands of
// calls back to back (the pipeline's pattern: a few dozen calls a frame, microseconds apart), with
// jobs of every length from nothing to a few microseconds, at 1 to 4 threads.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <vector>

#include "rasterizer/thread_pool.hpp"

namespace {

using softvs::ThreadPool;

// `calls` parallel_for calls of n indices each (n cycling through `sizes`); each index spins for
// about i % 4 microseconds so that threads finish out of order. Returns the calls where some index
// ran other than once or a worker number was out of range.
int bad_calls(ThreadPool& pool, const std::vector<std::size_t>& sizes, int calls) {
    int bad = 0;
    for (int call = 0; call < calls; ++call) {
        const std::size_t n = sizes[std::size_t(call) % sizes.size()];
        std::vector<std::atomic<int>> runs(n);
        std::atomic<bool> worker_in_range{true};
        pool.parallel_for(n, [&](std::size_t i, unsigned worker) {
            if (worker >= pool.size()) worker_in_range = false;
            const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(i % 4);
            while (std::chrono::steady_clock::now() < until) {
            }
            runs[i].fetch_add(1, std::memory_order_relaxed);
        });
        // parallel_for has returned: every index must have run, and run once, by now.
        bool once = true;
        for (const std::atomic<int>& r : runs) once = once && r.load(std::memory_order_relaxed) == 1;
        bad += !(once && worker_in_range);
    }
    return bad;
}

TEST(ThreadPool, RunsEveryIndexExactlyOnce) {
    const std::vector<std::size_t> sizes = {1, 2, 3, 5, 8, 15, 16, 17, 64, 129};
    for (unsigned threads : {1u, 2u, 3u, 4u}) {
        ThreadPool pool(threads);
        ASSERT_EQ(pool.size(), threads);
        EXPECT_EQ(bad_calls(pool, sizes, 3000), 0) << threads << " threads";
    }
}

TEST(ThreadPool, EveryThreadTakesPart) {
    // With jobs long enough, the worker joins the caller: calls of 16 jobs of 200 us each until it
    // has run one (on a machine busy with other tests it may not be scheduled for a while).
    ThreadPool pool(2);
    ASSERT_EQ(pool.size(), 2u);
    std::vector<std::atomic<int>> by_worker(pool.size());
    int calls = 0;
    for (; calls < 2000 && by_worker[1] == 0; ++calls)
        pool.parallel_for(16, [&](std::size_t, unsigned worker) {
            const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
            while (std::chrono::steady_clock::now() < until) {
            }
            by_worker[worker].fetch_add(1);
        });
    EXPECT_EQ(by_worker[0] + by_worker[1], calls * 16);
    EXPECT_GT(by_worker[1], 0) << "the worker never ran a job in " << calls << " calls";
}

TEST(ThreadPool, SetsTheFloatEnvironmentInEveryThread) {
    // A product below FLT_MIN is flushed to zero (FTZ) under Denormals::flush, and kept under
    // Denormals::keep, in whichever thread computes it.
    for (softvs::Denormals mode : {softvs::Denormals::flush, softvs::Denormals::keep}) {
        ThreadPool pool(3, mode);
        std::vector<float> out(256);
        volatile float tiny = 1e-30f;
        for (int call = 0; call < 20; ++call)
            pool.parallel_for(out.size(), [&](std::size_t i, unsigned) { out[i] = tiny * 1e-10f; });
        for (float v : out) EXPECT_EQ(v == 0.0f, mode == softvs::Denormals::flush);
    }
}

TEST(ThreadPool, EachWorkerStartsWithItsOwnShare) {
    // Worker w's share of n indices is [n*w/size, n*(w+1)/size): what it runs of its share is a
    // prefix, in order, all before it takes from another's, and what it takes from another share
    // comes from that share's end, in decreasing order. So in every call the same indices go to the
    // same worker, but for what is stolen from it. Jobs of 100 us, so that the workers join; at least
    // one call where each ran its share's first.
    for (unsigned threads : {2u, 3u}) {
        ThreadPool pool(threads);
        const std::size_t n = 12;
        std::vector<unsigned> joined_at_front(threads, 0);
        for (int call = 0; call < 2000; ++call) {
            std::vector<std::vector<std::size_t>> ran(threads);  // by worker, in the order run
            pool.parallel_for(n, [&](std::size_t i, unsigned worker) {
                const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(100);
                while (std::chrono::steady_clock::now() < until) {
                }
                ran[worker].push_back(i);  // each worker's own vector
            });
            for (unsigned w = 0; w < threads; ++w) {
                const std::size_t begin = n * w / threads;
                std::size_t own = begin;  // the next of its share it may run
                std::vector<std::size_t> last_stolen(threads, n);
                bool stole = false;
                for (std::size_t i : ran[w]) {
                    unsigned s = 0;
                    while (n * (s + 1) / threads <= i) ++s;  // the share index i is in
                    if (s == w) {
                        ASSERT_EQ(i, own) << "worker " << w << " ran " << i << " out of order, call " << call;
                        ASSERT_FALSE(stole) << "worker " << w << " ran " << i << " of its own after stealing";
                        ++own;
                    } else {
                        stole = true;
                        ASSERT_LT(i, last_stolen[s])
                            << "worker " << w << " stole " << i << " not from the end";
                        last_stolen[s] = i;
                    }
                }
                if (!ran[w].empty() && ran[w].front() == begin) ++joined_at_front[w];
            }
            bool all = true;
            for (unsigned c : joined_at_front) all = all && c > 0;
            if (all) break;
        }
        for (unsigned w = 0; w < threads; ++w)
            EXPECT_GT(joined_at_front[w], 0u)
                << "worker " << w << " of " << threads << " never ran its share's first";
    }
}

}  // namespace
