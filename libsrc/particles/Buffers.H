#pragma once
// Per-particle buffers kept between time steps. assign() and copy
// assignment allocate exactly n whenever n passes the capacity; these grow
// it at least twofold, so that a jet, whose particle count grows a row at
// a time, allocates again only when the particles have doubled rather
// than at every row.

#include <algorithm>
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

}  // namespace gearSPH
