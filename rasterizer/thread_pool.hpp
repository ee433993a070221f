// thread_pool.hpp — a fixed set of worker threads that run indexed jobs.
//
// parallel_for(n, job) runs job(i, worker) for every i in [0, n), each exactly once, on the caller
// plus the pool's workers, and returns when all are done. Each worker starts with the same share of
// the indices every call (for the caches), but which thread runs which index is not fixed — a worker
// that finishes takes from another's share — so a job must write only what index i owns (a vertex chunk, a
// triangle chunk, a row band): that is what makes the pipeline's output independent of the thread count.
// `worker` (0..size()-1) indexes per-thread scratch such as statistics counters.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "float_env.hpp"

namespace softvs {

class ThreadPool {
  public:
    // threads = total threads that run jobs, the caller included; 0 means all hardware threads.
    explicit ThreadPool(unsigned threads = 0, Denormals denormals = Denormals::flush);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    unsigned size() const { return static_cast<unsigned>(workers_.size()) + 1; }
    Denormals denormals() const { return denormals_; }

    using Job = std::function<void(std::size_t index, unsigned worker)>;
    void parallel_for(std::size_t n, const Job& job);

  private:
    void worker_loop(unsigned worker);
    void run_indices(unsigned worker);

    Denormals denormals_;
    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    // Worker w's share, ranges_[w]: indices [next, end) not yet handed out; w takes from next, a
    // worker whose own share is done from end. (With fewer indices than threads some shares are empty.)
    struct Range {
        std::size_t next = 0, end = 0;
    };
    bool take(unsigned worker, std::size_t& index);

    const Job* job_ = nullptr;
    std::vector<Range> ranges_;
    std::size_t left_ = 0;  // indices not yet handed out
    unsigned busy_ = 0;
    unsigned long generation_ = 0;
    bool stopping_ = false;
    // Copies of generation_ and busy_ (written under the lock) that threads poll for a short while
    // before they sleep on the condition variables: a frame is a few dozen parallel_for calls
    // microseconds apart, and a wake-up through the kernel costs about as much as a small job.
    std::atomic<unsigned long> posted_{0};
    std::atomic<unsigned> running_{0};
};

}  // namespace softvs
