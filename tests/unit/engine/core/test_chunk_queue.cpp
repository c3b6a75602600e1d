// Unit tests of engine/core/chunk_queue: each thread's share comes first and in order, idle
// threads take from the back of the others' shares, and every chunk is handed out exactly
// once, also under concurrent takes and with a team smaller than the queue was set up for.

#include <cstddef>
#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "engine/core/chunk_queue.hpp"

namespace dem {
namespace {

std::vector<std::size_t> take_all(ChunkQueue& q, int thread) {
    std::vector<std::size_t> out;
    while (const std::optional<std::size_t> c = q.take(thread)) out.push_back(*c);
    return out;
}

TEST(ChunkQueue, OneThreadTakesEveryChunkInOrder) {
    ChunkQueue q;
    q.reset(7, 1);
    EXPECT_EQ(take_all(q, 0), (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6}));
    EXPECT_FALSE(q.take(0).has_value());
}

TEST(ChunkQueue, NoChunksGivesNothing) {
    ChunkQueue q;
    q.reset(0, 2);
    EXPECT_FALSE(q.take(0).has_value());
    EXPECT_FALSE(q.take(1).has_value());
}

TEST(ChunkQueue, SharesAreThoseOfAStaticScheduleAndAnIdleThreadStealsFromTheirBack) {
    ChunkQueue q;
    q.reset(10, 2);  // thread 0: 0 … 4, thread 1: 5 … 9
    for (std::size_t c = 5; c < 10; ++c) EXPECT_EQ(q.take(1), c);
    EXPECT_EQ(q.take(1), 4u);  // thread 1 is done: it takes thread 0's last chunk
    EXPECT_EQ(q.take(1), 3u);
    EXPECT_EQ(q.take(0), 0u);  // the owner still works from the front
    EXPECT_EQ(q.take(0), 1u);
    EXPECT_EQ(q.take(0), 2u);
    EXPECT_FALSE(q.take(0).has_value());
    EXPECT_FALSE(q.take(1).has_value());
}

TEST(ChunkQueue, SharesOfThreadsThatNeverRunAreTakenByTheOthers) {
    ChunkQueue q;
    q.reset(9, 3);  // shares 0 … 2, 3 … 5, 6 … 8; only thread 0 runs
    EXPECT_EQ(take_all(q, 0), (std::vector<std::size_t>{0, 1, 2, 5, 4, 3, 8, 7, 6}));
}

TEST(ChunkQueue, ResetHandsEverythingOutAgain) {
    ChunkQueue q;
    q.reset(4, 2);
    take_all(q, 0);
    q.reset(3, 2);
    EXPECT_EQ(take_all(q, 1), (std::vector<std::size_t>{1, 2, 0}));
}

TEST(ChunkQueue, ConcurrentTakesHandOutEveryChunkExactlyOnce) {
    // Small chunks of work, so the threads run out at different times and steal from each
    // other; the team of 4 is oversubscribed on a 2-core machine, which only adds
    // interleavings. Repeated, and with teams smaller than the queue's thread count.
    constexpr std::size_t n = 20'000;
    for (const int team : {4, 3, 1}) {
        for (int round = 0; round < 5; ++round) {
            ChunkQueue q;
            q.reset(n, 4);
            std::vector<int> taken(n, 0);  // each slot is written by the chunk's one taker
            std::vector<std::size_t> per_thread(static_cast<std::size_t>(team), 0);
#pragma omp parallel num_threads(team)
            {
                const int t = omp_get_thread_num();
                while (const std::optional<std::size_t> c = q.take(t)) {
                    ++taken[*c];
                    ++per_thread[static_cast<std::size_t>(t)];
                }
            }
            std::size_t total = 0;
            for (const std::size_t k : per_thread) total += k;
            EXPECT_EQ(total, n) << "team " << team;
            for (std::size_t c = 0; c < n; ++c) {
                ASSERT_EQ(taken[c], 1) << "chunk " << c << ", team " << team << ", round " << round;
            }
        }
    }
}

}  // namespace
}  // namespace dem
