#pragma once
// Per-particle buffers kept between time steps, and the parallel passes
// that fill them at a sort. assign() and copy assignment allocate exactly
// n whenever n passes the capacity; these grow it at least twofold, so
// that a jet, whose particle count grows a row at a time, allocates again
// only when the particles have doubled rather than at every row.

#include <algorithm>
#include <array>
#include <cstddef>
#include <exception>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace gearSPH
{

// Room for n, at least twice the present room when it grows.
template<class T>
void reserveGrowing(std::vector<T>& buffer, std::size_t n)
{
    if (n > buffer.capacity()) buffer.reserve(std::max(n, 2*buffer.capacity()));
}

// buffer = n copies of value.
template<class T, class V>
void refill(std::vector<T>& buffer, std::size_t n, const V& value)
{
    reserveGrowing(buffer, n);
    buffer.assign(n, value);
}

// Room for n as reserveGrowing gives it, and n entries (those kept keep
// their values).
template<class T>
void resizeGrowing(std::vector<T>& buffer, std::size_t n)
{
    reserveGrowing(buffer, n);
    buffer.resize(n);
}

// field[i] = field[order[i]] for every i, gathered in parallel into a
// buffer kept between calls: the solver sorts every few steps, and
// allocates nothing for it once the buffers have grown.
template<class T>
void permuteField(std::vector<T>& field, const std::vector<std::size_t>& order)
{
    thread_local std::vector<T> buffer;
    // The calling thread's buffer: inside the parallel loop the name
    // `buffer` would be each worker thread's own.
    std::vector<T>& gathered = buffer;
    gathered.resize(order.size());
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(order.size());
    #pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) gathered[i] = field[order[i]];
    field.swap(gathered);
}

// A sequential pass that appends to lists, made on every thread: each
// thread calls count(lo, hi) on its chunk [lo, hi) of [0, n), which returns
// how many entries the chunk adds to each of K lists; one thread calls
// sized(totals) to size the lists; then each calls fill(lo, hi, at) with
// `at` the entries before its chunk. count and fill run once per chunk,
// the chunks at once (count may note what fill needs, per item). The lists
// are those of the sequential pass on any number of threads, and each
// thread reads about the chunk that a static loop over [0, n)
// (permuteField's) gave it: a pass on one thread read what the other
// threads had just written. Returns the totals; what sized throws (memory
// for the lists) is thrown here, after the threads.
template<std::size_t K, class Count, class Sized, class Fill>
std::array<std::size_t, K> scanInChunks(std::size_t n, Count&& count, Sized&& sized, Fill&& fill)
{
    using Counts = std::array<std::size_t, K>;
    thread_local std::vector<Counts> chunkCounts;
    std::vector<Counts>& before = chunkCounts;  // the calling thread's, as in permuteField
    int most = 1;  // threads: no team is larger
#ifdef _OPENMP
    most = omp_get_max_threads();
#endif
    before.assign(most + 1, Counts{});
    Counts totals{};
    std::exception_ptr failed;
    #pragma omp parallel num_threads(most)
    {
        int thread = 0, team = 1;
#ifdef _OPENMP
        thread = omp_get_thread_num();
        team = omp_get_num_threads();
#endif
        const std::size_t lo = n*thread/team, hi = n*(thread + 1)/team;
        before[thread + 1] = count(lo, hi);
        #pragma omp barrier
        #pragma omp single
        {
            for (int t = 0; t < team; ++t)
            {
                for (std::size_t k = 0; k < K; ++k) before[t + 1][k] += before[t][k];
            }
            totals = before[team];
            try
            {
                sized(totals);
            }
            catch (...)
            {
                failed = std::current_exception();  // an exception may not leave the region
            }
        }
        if (!failed) fill(lo, hi, before[thread]);
    }
    if (failed) std::rethrow_exception(failed);
    return totals;
}
}  // namespace gearSPH
