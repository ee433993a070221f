#include "thread_pool.hpp"

#include <algorithm>

#include <immintrin.h>

namespace softvs {

ThreadPool::ThreadPool(unsigned threads, Denormals denormals) : denormals_(denormals) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    ranges_.resize(threads);
    for (unsigned w = 1; w < threads; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
}

// The next index for `worker`, under the lock: the front of its own share, else the back of the
// largest share left. Each worker starts with the same contiguous share every call, so the vertices,
// triangles and rows a worker writes in a frame are mostly the ones it wrote the frame before (and
// the triangles of its share of a mesh mostly read the vertices of its share): a cache line written
// last by the other core costs a round trip between the cores: 100-500 ns on the 2-vCPU VM of
// docs/performance.md.
bool ThreadPool::take(unsigned worker, std::size_t& index) {
    if (left_ == 0) return false;
    Range& own = ranges_[worker];
    if (own.next < own.end) {
        index = own.next++;
    } else {
        Range* largest = &own;
        for (Range& r : ranges_)
            if (r.end - r.next > largest->end - largest->next) largest = &r;
        index = --largest->end;
    }
    --left_;
    return true;
}

// Hands out indices one at a time under the lock. Jobs are coarse (thousands of vertices or
// triangles, or a band of rows), so the lock is not contended enough to matter.
void ThreadPool::run_indices(unsigned worker) {
    ScopedFloatEnvironment env(denormals_);  // every job, every thread: MXCSR is per thread
    std::unique_lock lock(mutex_);
    for (std::size_t i = 0; take(worker, i);) {
        lock.unlock();
        (*job_)(i, worker);
        lock.lock();
    }
}

namespace {
// About 50 us of polling (a pause is 40-140 cycles), then sleep. Polling only shortens the wait: the
// decisions are all taken under the lock, as without it.
constexpr int kPollIterations = 1000;
template <typename Ready>
void poll(Ready&& ready) {
    for (int i = 0; i < kPollIterations && !ready(); ++i) _mm_pause();
}
}  // namespace

void ThreadPool::worker_loop(unsigned worker) {
    unsigned long seen = 0;
    for (;;) {
        poll([&] { return posted_.load(std::memory_order_acquire) != seen; });
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
            running_.store(++busy_, std::memory_order_release);
        }
        run_indices(worker);
        {
            std::lock_guard lock(mutex_);
            running_.store(--busy_, std::memory_order_release);
            if (busy_ == 0) done_.notify_all();
        }
    }
}

void ThreadPool::parallel_for(std::size_t n, const Job& job) {
    if (n == 0) return;
    if (workers_.empty() || n == 1) {
        ScopedFloatEnvironment env(denormals_);
        for (std::size_t i = 0; i < n; ++i) job(i, 0);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        job_ = &job;
        for (unsigned w = 0; w < size(); ++w) ranges_[w] = {n * w / size(), n * (w + 1) / size()};
        left_ = n;
        ++generation_;
        posted_.store(generation_, std::memory_order_release);
    }
    wake_.notify_all();
    run_indices(0);
    poll([&] { return running_.load(std::memory_order_acquire) == 0; });
    std::unique_lock lock(mutex_);
    // Wait until every index is handed out and every worker that joined this job has finished.
    done_.wait(lock, [&] { return left_ == 0 && busy_ == 0; });
    job_ = nullptr;
}

}  // namespace softvs
