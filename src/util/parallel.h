// Internal to shadediff (core, compare): a fixed partition of the rows into chunks
// and a small pool of std::threads that takes chunks in any order. Results
// are kept per chunk and merged in chunk order by the callers, so they do
// not depend on the number of threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace shadediff::parallel {

inline constexpr int kChunkRows = 16;  // rows per chunk: 256 chunks for a 4096-row image

inline int chunkCount(int height) { return (height + kChunkRows - 1) / kChunkRows; }

// Workers to use for `chunks` chunks: `requested` (0 = hardware threads), at
// least 1, at most one per chunk.
inline int workerCount(int requested, int chunks) {
    int n = requested > 0 ? requested : int(std::thread::hardware_concurrency());
    return std::max(1, std::min(n, chunks));
}

// Calls fn(chunk, worker) for every chunk in [0, chunks), on `workers`
// threads (the caller's thread is worker 0). The first exception thrown by
// fn is rethrown here after every thread has stopped.
template <typename Fn>
void forEachChunk(int chunks, int workers, Fn&& fn) {
    std::atomic<int> next{0};
    std::exception_ptr failure;
    std::mutex failureMutex;
    auto work = [&](int worker) {
        try {
            for (int c = next++; c < chunks; c = next++) fn(c, worker);
        } catch (...) {
            std::lock_guard<std::mutex> lock(failureMutex);
            if (!failure) failure = std::current_exception();
            next = chunks;
        }
    };
    std::vector<std::thread> threads;
    for (int w = 1; w < workers; ++w) threads.emplace_back(work, w);
    work(0);
    for (std::thread& t : threads) t.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace shadediff::parallel
