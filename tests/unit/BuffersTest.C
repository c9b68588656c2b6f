// The solver's parallel passes over per-particle buffers (particles/Buffers.H):
// the same result on any number of threads as a sequential pass.

#include "particles/Buffers.H"

#include "TestSupport.H"

#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cstddef>
#include <new>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace gearSPH;
using gearSPH::test::RestoreThreads;

namespace
{

// The lists of the 1s and of the 2s and the running count of the 1s, as
// sortByCell makes the fluid's and the gears' lists and fluidBefore, by
// scanInChunks.
struct Scanned
{
    std::vector<std::size_t> ones, twos, onesBefore;
    std::array<std::size_t, 2> totals{};
    int sizings = 0;
};

Scanned scanned(const std::vector<int>& kind)
{
    const std::size_t n = kind.size();
    Scanned s;
    s.ones.assign(5, 99);  // the sizing must drop what was there
    s.onesBefore.assign(n + 1, 0);
    s.totals = scanInChunks<2>(n,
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
            ++s.sizings;
            s.ones.resize(sizes[0]);
            s.twos.resize(sizes[1]);
        },
        [&](std::size_t lo, std::size_t hi, std::array<std::size_t, 2> at)
        {
            for (std::size_t i = lo; i < hi; ++i)
            {
                if (kind[i] == 1) s.ones[at[0]++] = i;
                if (kind[i] == 2) s.twos[at[1]++] = i;
                s.onesBefore[i + 1] = at[0];
            }
        });
    return s;
}

Scanned sequential(const std::vector<int>& kind)
{
    Scanned s;
    s.onesBefore.assign(kind.size() + 1, 0);
    for (std::size_t i = 0; i < kind.size(); ++i)
    {
        if (kind[i] == 1) s.ones.push_back(i);
        if (kind[i] == 2) s.twos.push_back(i);
        s.onesBefore[i + 1] = s.ones.size();
    }
    s.totals = {s.ones.size(), s.twos.size()};
    s.sizings = 1;
    return s;
}

void expectSame(const Scanned& got, const Scanned& expected, const std::string& where)
{
    EXPECT_EQ(got.sizings, 1) << where;
    EXPECT_EQ(got.totals, expected.totals) << where;
    EXPECT_EQ(got.ones, expected.ones) << where;
    EXPECT_EQ(got.twos, expected.twos) << where;
    EXPECT_EQ(got.onesBefore, expected.onesBefore) << where;
}

}  // namespace

// Those of the sequential pass for 1 to 7 threads, with dynamic teams too,
// also where a thread's chunk is empty (fewer items than threads) and where
// there is nothing at all.
TEST(Buffers, scanInChunksMakesTheSequentialPassListsOnAnyNumberOfThreads)
{
    RestoreThreads restore;
    std::mt19937 random(5);
    for (const std::size_t n : {std::size_t(0), std::size_t(2), std::size_t(10007)})
    {
        std::vector<int> kind(n);
        for (int& k : kind) k = static_cast<int>(random() % 3);
        const Scanned expected = sequential(kind);
        for (const int dynamic : {0, 1})
        {
            omp_set_dynamic(dynamic);
            for (int threads : {1, 2, 3, 7})
            {
                omp_set_num_threads(threads);
                expectSame(scanned(kind), expected, std::to_string(n) + " items, " + std::to_string(threads)
                           + " threads" + (dynamic ? ", dynamic" : ""));
            }
        }
    }
}

// Called by each thread of a parallel region, each gets its own lists.
TEST(Buffers, scanInChunksInsideAParallelRegionGivesEachCallerItsOwnLists)
{
    RestoreThreads restore;
    omp_set_num_threads(3);
    std::vector<std::vector<int>> kinds(3);
    for (std::size_t t = 0; t < kinds.size(); ++t)
    {
        for (std::size_t i = 0; i < 1000 + 7*t; ++i) kinds[t].push_back(static_cast<int>((i*(t + 2)) % 3));
    }
    std::vector<Scanned> got(kinds.size());
    #pragma omp parallel num_threads(3)
    {
        const int t = omp_get_thread_num();
        got[t] = scanned(kinds[t]);
    }
    for (std::size_t t = 0; t < kinds.size(); ++t)
    {
        expectSame(got[t], sequential(kinds[t]), "caller " + std::to_string(t));
    }
}

// What the sizing throws (no memory for the lists) reaches the caller.
TEST(Buffers, scanInChunksPassesOnWhatTheSizingThrows)
{
    RestoreThreads restore;
    omp_set_num_threads(2);
    bool filled = false;
    EXPECT_THROW(scanInChunks<1>(100, [](std::size_t lo, std::size_t hi) { return std::array<std::size_t, 1>{hi - lo}; },
                                 [](const std::array<std::size_t, 1>&) { throw std::bad_alloc(); },
                                 [&](std::size_t, std::size_t, std::array<std::size_t, 1>) { filled = true; }),
                 std::bad_alloc);
    EXPECT_FALSE(filled);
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
