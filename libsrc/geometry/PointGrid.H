#pragma once
// Points binned in square cells, for "is any point within r of x?" queries
// while a scene is laid out (clearances between particles of different
// kinds). Not the solver's neighbour search: built once, queried a few
// hundred thousand times.

#include "dictionary/Vector2.H"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace gearSPH
{

// The hash key of cell (i, j) of a grid: i's low 32 bits above j's. In
// unsigned arithmetic, as a negative cell's shift is undefined in signed.
inline std::uint64_t cellKey(std::int64_t i, std::int64_t j)
{
    return (static_cast<std::uint64_t>(i) << 32) ^ static_cast<std::uint32_t>(j);
}

class PointGrid
{
public:
    // Queries look at the 3 x 3 cells around a point: radius <= cellSize.
    explicit PointGrid(double cellSize);

    void insert(const Vector2& x);
    void insert(const std::vector<Vector2>& points);

    // Is there a point closer than radius (<= cellSize) to x?
    bool anyCloserThan(const Vector2& x, double radius) const;
    // Distance to the nearest point within cellSize of x (cellSize if none).
    double nearestDistance(const Vector2& x) const;

    // The same, not counting one point at exactly x (x's own entry).
    double nearestDistanceExcludingSelf(const Vector2& x) const;

    std::size_t size() const { return size_; }

private:
    std::int64_t cellOf(double c) const;
    double nearest(const Vector2& x, bool skipSelf) const;

    double cellSize_;
    std::unordered_map<std::uint64_t, std::vector<Vector2>> cells_;
    std::size_t size_ = 0;
};

}  // namespace gearSPH
