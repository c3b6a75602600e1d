#pragma once
/**
 * ChunkQueue: chunks 0 … n−1 of a parallel loop, handed out so that each thread works
 * through its own contiguous share first and then helps the others finish.
 *
 * Thread t owns the share [n t / T, n (t+1) / T), as `schedule(static)` would give it, and
 * takes its chunks from the front. A thread whose share is empty takes chunks from the back
 * of the other shares (t+1, t+2, … in turn), one at a time, until every share is empty. So
 * the threads' cached data stays with their own chunks, and no thread idles at the loop's end
 * while another has a long tail: the contact phase's chunks differ in cost with what lies in
 * them, and a thread of a shared machine can be slowed for a while.
 *
 * Which thread runs a chunk then changes from run to run; a loop may use the queue only if
 * each chunk writes its own outputs, so that the results do not depend on it. Every chunk is
 * taken exactly once, also if the team is smaller than the thread count given to reset()
 * (the missing threads' shares are taken by the others). Each share's front and back are one
 * atomic word, so a take is one compare-and-swap.
 */

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "engine/core/even_share.hpp"

namespace dem {

class ChunkQueue {
public:
    /// Hands out chunks 0 … n_chunks−1 to `threads` (≥ 1) threads. Not thread-safe: call it
    /// outside the parallel region that takes the chunks.
    void reset(std::size_t n_chunks, int threads) {
        const auto t_count = static_cast<std::size_t>(threads < 1 ? 1 : threads);
        if (t_count != threads_) {
            shares_ = std::make_unique<Share[]>(t_count);
            threads_ = t_count;
        }
        for (std::size_t t = 0; t < threads_; ++t) {
            const auto [front, back] = even_share(n_chunks, t, threads_);
            shares_[t].range.store(pack(front, back), std::memory_order_relaxed);
        }
    }

    /// The next chunk for thread t (0 ≤ t), or nullopt when every chunk has been taken.
    std::optional<std::size_t> take(int thread) {
        const auto t = static_cast<std::size_t>(thread);
        if (t < threads_) {
            if (auto c = take_front(shares_[t])) return c;
        }
        for (std::size_t k = 1; k <= threads_; ++k) {
            if (auto c = take_back(shares_[(t + k) % threads_])) return c;
        }
        return std::nullopt;
    }

private:
    /// One thread's remaining chunks [front, back), packed front << 32 | back. Chunk counts
    /// stay far below 2^32 (one chunk per 256 particles).
    struct alignas(64) Share {
        std::atomic<std::uint64_t> range{0};
    };
    static std::uint64_t pack(std::uint64_t front, std::uint64_t back) { return front << 32 | back; }
    static std::uint64_t front_of(std::uint64_t r) { return r >> 32; }
    static std::uint64_t back_of(std::uint64_t r) { return r & 0xffffffffULL; }

    // Relaxed order suffices: the word only decides who runs a chunk, and the barrier that
    // ends the parallel loop publishes the chunks' outputs.
    static std::optional<std::size_t> take_front(Share& s) {
        std::uint64_t r = s.range.load(std::memory_order_relaxed);
        while (front_of(r) < back_of(r)) {
            if (s.range.compare_exchange_weak(r, pack(front_of(r) + 1, back_of(r)),
                                              std::memory_order_relaxed)) {
                return static_cast<std::size_t>(front_of(r));
            }
        }
        return std::nullopt;
    }
    static std::optional<std::size_t> take_back(Share& s) {
        std::uint64_t r = s.range.load(std::memory_order_relaxed);
        while (front_of(r) < back_of(r)) {
            if (s.range.compare_exchange_weak(r, pack(front_of(r), back_of(r) - 1),
                                              std::memory_order_relaxed)) {
                return static_cast<std::size_t>(back_of(r) - 1);
            }
        }
        return std::nullopt;
    }

    std::unique_ptr<Share[]> shares_;
    std::size_t threads_ = 0;
};

}  // namespace dem
