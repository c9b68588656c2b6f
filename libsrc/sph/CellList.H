#pragma once
// Cell-linked neighbour search. Cells are half the reach wide (the kernel
// support, plus LeapFrog's skin), so the neighbours of a particle lie in the
// 5 x 5 cells around its own: 6.25 reaches squared of candidates instead of
// the 9 of one-reach cells (a third fewer pairs to test; the circle of reach
// covers 3.14).
// build() also returns the order that sorts particles by cell: after the
// caller applies it, each cell's particles are contiguous in memory and the
// five cells of a row are one contiguous range.

#include "dictionary/Vector2.H"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gearSPH
{

// A periodic box: positions are wrapped into [min, max) in the periodic
// directions and distances use the nearest image.
struct Periodicity
{
    std::array<bool, 2> periodic{false, false};
    Vector2 min = Vector2::Zero();
    Vector2 max = Vector2::Zero();

    bool any() const { return periodic[0] || periodic[1]; }
    Vector2 length() const { return max - min; }
    void wrap(Vector2& x) const;
    Vector2 nearestImage(Vector2 r) const;
};

class CellList
{
public:
    // Neighbours are the particles within reach (the kernel support, plus
    // a skin where the bins are kept while particles move: LeapFrog).
    explicit CellList(double reach, Periodicity periodicity = {});

    // Bins x and returns the stable order that sorts it by cell; the cell
    // ranges refer to the particles in that order.
    const std::vector<std::size_t>& build(const std::vector<Vector2>& x);
    // The positions the searches measure from (build's, or the same
    // particles moved since: the bins are then kept, so they must not have
    // moved farther than the caller's skin allows).
    void measureFrom(const std::vector<Vector2>& x) { x_ = &x; }
    // The grid never extends beyond this box (particles outside it share
    // the edge cells), so that one runaway particle cannot make it huge.
    void limitTo(const Vector2& min, const Vector2& max) { limitMin_ = min; limitMax_ = max; }

    // Calls f(j, x_i - x_j) for every particle j in the 5x5 cells around xi
    // (i itself included; the caller checks the distance). Deterministic:
    // always the same order for the same particles.
    template<class F>
    void forEachNeighbour(const Vector2& xi, F&& f) const;
    // Calls f(begin, end) for each range of sorted particles in the 5x5
    // cells around xi (one range per row, five at a periodic seam).
    template<class F>
    void forEachNeighbourRange(const Vector2& xi, F&& f) const { forEachRangeAround(cellOf(xi), f); }
    // The same around a cell: everything binned within reach of any point
    // of it.
    template<class F>
    void forEachRangeAround(int cell, F&& f) const;

    // Cell index of a point (clamped to the grid).
    int cellOf(const Vector2& x) const;
    std::size_t cellCount() const { return nx_*ny_; }
    int rows() const { return ny_; }
    // The first sorted particle of cell row j.
    std::size_t rowBegin(int j) const { return start_[j*nx_]; }
    std::size_t begin(int cell) const { return start_[cell]; }
    std::size_t end(int cell) const { return start_[cell + 1]; }
    const Periodicity& periodicity() const { return periodicity_; }
    // The function (xi, xj) -> xi - xj, the nearest image in a periodic
    // box: made once for a loop of pairs, which then reads the periodicity
    // no more.
    auto separation() const
    {
        return [&periodicity = periodicity_, wrapped = periodicity_.any()](const Vector2& xi, const Vector2& xj)
        {
            const Vector2 r = xi - xj;
            return wrapped ? periodicity.nearestImage(r) : r;
        };
    }

    static constexpr int reachInCells = 2;  // cells are reach/2 wide

private:
    double cellSize_;
    Periodicity periodicity_;
    Vector2 origin_ = Vector2::Zero();
    Vector2 limitMin_ = Vector2::Constant(-1e300), limitMax_ = Vector2::Constant(1e300);
    int nx_ = 0, ny_ = 0;
    std::vector<std::uint32_t> start_;   // size nx*ny + 1
    std::vector<std::size_t> order_;
    std::vector<std::uint32_t> cell_;    // scratch: cell of each particle
    std::vector<std::uint32_t> fill_;    // scratch: next free place per cell
    std::vector<Vector2> const* x_ = nullptr;
};

inline void Periodicity::wrap(Vector2& x) const
{
    for (int d = 0; d < 2; ++d)
    {
        if (!periodic[d]) continue;
        const double L = max[d] - min[d];
        x[d] -= L*std::floor((x[d] - min[d])/L);
        if (x[d] >= max[d]) x[d] -= L;  // floor round-off at the top edge
    }
}

inline Vector2 Periodicity::nearestImage(Vector2 r) const
{
    for (int d = 0; d < 2; ++d)
    {
        if (!periodic[d]) continue;
        const double L = max[d] - min[d];
        if (r[d] > 0.5*L) r[d] -= L;
        else if (r[d] < -0.5*L) r[d] += L;
    }
    return r;
}

inline int CellList::cellOf(const Vector2& x) const
{
    int i = static_cast<int>((x[0] - origin_[0])/cellSize_);
    int j = static_cast<int>((x[1] - origin_[1])/cellSize_);
    i = i < 0 ? 0 : (i >= nx_ ? nx_ - 1 : i);
    j = j < 0 ? 0 : (j >= ny_ ? ny_ - 1 : j);
    return j*nx_ + i;
}

template<class F>
void CellList::forEachRangeAround(int c, F&& f) const
{
    const int ci = c % nx_, cj = c / nx_;
    constexpr int k = reachInCells;
    for (int dj = -k; dj <= k; ++dj)
    {
        int j = cj + dj;
        if (j < 0 || j >= ny_)
        {
            if (!periodicity_.periodic[1]) continue;
            j = (j + ny_) % ny_;
        }
        if (!periodicity_.periodic[0] || (ci >= k && ci < nx_ - k))
        {
            // The cells of this row are one contiguous range.
            const int i0 = ci >= k ? ci - k : 0;
            const int i1 = ci < nx_ - k ? ci + k : nx_ - 1;
            f(std::size_t(start_[j*nx_ + i0]), std::size_t(start_[j*nx_ + i1 + 1]));
            continue;
        }
        for (int di = -k; di <= k; ++di)
        {
            const int i = (ci + di + nx_) % nx_;
            f(std::size_t(start_[j*nx_ + i]), std::size_t(start_[j*nx_ + i + 1]));
        }
    }
}

template<class F>
void CellList::forEachNeighbour(const Vector2& xi, F&& f) const
{
    const std::vector<Vector2>& x = *x_;
    const auto separation = this->separation();
    forEachNeighbourRange(xi, [&](std::size_t b, std::size_t e)
    {
        for (std::size_t k = b; k < e; ++k) f(k, separation(xi, x[k]));
    });
}

}  // namespace gearSPH
