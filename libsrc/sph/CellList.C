#include "sph/CellList.H"

#include "dictionary/FatalError.H"
#include "particles/Buffers.H"

#include <algorithm>
#include <string>

namespace gearSPH
{

CellList::CellList(double reach, Periodicity periodicity)
:
    cellSize_(reach/reachInCells), periodicity_(periodicity)
{}

const std::vector<std::size_t>& CellList::build(const std::vector<Vector2>& x)
{
    x_ = &x;
    const std::size_t n = x.size();
    Vector2 lo = Vector2::Constant(0), hi = Vector2::Constant(0);
    if (n > 0)
    {
        // The bounding box and each particle's cell in parallel (the rest of
        // the sort is a sequential pass): the sort every step was a sixth of
        // the step on two threads.
        double loX = x[0][0], loY = x[0][1], hiX = loX, hiY = loY;
        #pragma omp parallel for schedule(static) reduction(min: loX, loY) reduction(max: hiX, hiY)
        for (std::size_t i = 0; i < n; ++i)
        {
            loX = std::min(loX, x[i][0]);
            loY = std::min(loY, x[i][1]);
            hiX = std::max(hiX, x[i][0]);
            hiY = std::max(hiY, x[i][1]);
        }
        lo = Vector2(loX, loY);
        hi = Vector2(hiX, hiY);
    }
    lo = lo.cwiseMax(limitMin_);
    hi = hi.cwiseMin(limitMax_).cwiseMax(lo);
    origin_ = lo;
    nx_ = static_cast<int>((hi[0] - lo[0])/cellSize_) + 1;
    ny_ = static_cast<int>((hi[1] - lo[1])/cellSize_) + 1;
    for (int d = 0; d < 2; ++d)
    {
        if (!periodicity_.periodic[d]) continue;
        // floor(L/width) cells span the period; clamping makes the last one
        // wider, never narrower, so every neighbour stays in the 5x5 block
        // (which must not wrap onto itself).
        const double L = periodicity_.length()[d];
        const int cells = static_cast<int>(L/cellSize_);
        if (cells < 3*reachInCells)
        {
            throw FatalError("the periodic length " + std::to_string(L)
                + " m holds fewer than 3 kernel supports",
                {}, "enlarge the periodic box or reduce dx");
        }
        origin_[d] = periodicity_.min[d];
        (d == 0 ? nx_ : ny_) = cells;
    }

    const std::size_t cells = static_cast<std::size_t>(nx_)*ny_;
    refill(start_, cells + 1, 0);
    cell_.resize(n);
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) cell_[i] = static_cast<std::uint32_t>(cellOf(x[i]));
    for (std::size_t i = 0; i < n; ++i) ++start_[cell_[i] + 1];
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    // Stable counting sort: equal cells keep their relative order, so the
    // order depends only on the particles, never on threads or history.
    order_.resize(n);
    reserveGrowing(fill_, cells);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_[i]]++] = i;
    return order_;
}

}  // namespace gearSPH
