#pragma once
// Per-particle buffers kept between time steps. assign() and copy
// assignment allocate exactly n whenever n passes the capacity; these grow
// it at least twofold, so that a jet, whose particle count grows a row at
// a time, allocates again only when the particles have doubled rather
// than at every row.

#include <algorithm>
#include <cstddef>
#include <vector>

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

// buffer = source.
template<class T>
void copyInto(std::vector<T>& buffer, const std::vector<T>& source)
{
    reserveGrowing(buffer, source.size());
    buffer.assign(source.begin(), source.end());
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

}  // namespace gearSPH
