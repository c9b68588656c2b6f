// The solver's parallel passes over per-particle buffers (particles/Buffers.H):
// the same result on any number of threads as a sequential pass.

#include "particles/Buffers.H"

#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cstddef>
#include <numeric>
#include <random>
#include <vector>

using namespace gearSPH;

namespace
{

struct RestoreThreads
{
    int threads = omp_get_max_threads();
    ~RestoreThreads() { omp_set_num_threads(threads); }
};

}  // namespace

// Two lists (the indices of the 1s and of the 2s) and a running count, as
// sortByCell makes the fluid's and the gears' lists and fluidBefore: those
// of the sequential pass for 1 to 7 threads, also where a thread's chunk is
// empty (fewer items than threads) and where there is nothing at all.
TEST(Buffers, scanInChunksMakesTheSequentialPassesListsOnAnyNumberOfThreads)
{
    RestoreThreads restore;
    std::mt19937 random(5);
    for (const std::size_t n : {std::size_t(0), std::size_t(2), std::size_t(10007)})
    {
        std::vector<int> kind(n);
        for (int& k : kind) k = static_cast<int>(random() % 3);
        std::vector<std::size_t> ones, twos, onesBefore(n + 1, 0);
        for (std::size_t i = 0; i < n; ++i)
        {
            if (kind[i] == 1) ones.push_back(i);
            if (kind[i] == 2) twos.push_back(i);
            onesBefore[i + 1] = ones.size();
        }
        for (int threads : {1, 2, 3, 7})
        {
            omp_set_num_threads(threads);
            std::vector<std::size_t> gotOnes(5, 99), gotTwos, gotBefore(n + 1, 0);
            int sizings = 0;
            const std::array<std::size_t, 2> totals = scanInChunks<2>(n,
                [&](std::size_t lo, std::size_t hi)
                {
                    std::array<std::size_t, 2> count{};
                    for (std::size_t i = lo; i < hi; ++i)
                    {
                        count[0] += kind[i] == 1;
                        count[1] += kind[i] == 2;
                    }
                    return count;
                },
                [&](const std::array<std::size_t, 2>& sizes)
                {
                    ++sizings;
                    gotOnes.resize(sizes[0]);
                    gotTwos.resize(sizes[1]);
                },
                [&](std::size_t lo, std::size_t hi, std::array<std::size_t, 2> at)
                {
                    for (std::size_t i = lo; i < hi; ++i)
                    {
                        if (kind[i] == 1) gotOnes[at[0]++] = i;
                        if (kind[i] == 2) gotTwos[at[1]++] = i;
                        gotBefore[i + 1] = at[0];
                    }
                });
            EXPECT_EQ(sizings, 1) << n << " items, " << threads << " threads";
            EXPECT_EQ(totals[0], ones.size()) << n << " items, " << threads << " threads";
            EXPECT_EQ(totals[1], twos.size()) << n << " items, " << threads << " threads";
            EXPECT_EQ(gotOnes, ones) << n << " items, " << threads << " threads";
            EXPECT_EQ(gotTwos, twos) << n << " items, " << threads << " threads";
            EXPECT_EQ(gotBefore, onesBefore) << n << " items, " << threads << " threads";
        }
    }
}

// field[i] = field[order[i]], on any number of threads.
TEST(Buffers, permuteFieldGathersByTheOrder)
{
    RestoreThreads restore;
    std::mt19937 random(3);
    std::vector<std::size_t> order(4099);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::shuffle(order.begin(), order.end(), random);
    for (int threads : {1, 2, 3})
    {
        omp_set_num_threads(threads);
        std::vector<double> field(order.size());
        for (std::size_t i = 0; i < field.size(); ++i) field[i] = 0.5*i;
        permuteField(field, order);
        for (std::size_t i = 0; i < field.size(); ++i)
        {
            ASSERT_EQ(field[i], 0.5*order[i]) << threads << " threads, item " << i;
        }
    }
}
