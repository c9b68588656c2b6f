#pragma once
// Points binned in square cells, for "is any point within r of x?" queries
// while a scene is laid out (clearances between particles of different
// kinds). Not the solver's neighbour search: built once, queried a few
// hundred thousand times.

#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace gearSPH
{

using Vector2 = Eigen::Vector2d;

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
    std::int64_t key(std::int64_t i, std::int64_t j) const { return (i << 32) ^ (j & 0xffffffff); }
    std::int64_t cellOf(double c) const;
    double nearest(const Vector2& x, bool skipSelf) const;

    double cellSize_;
    std::unordered_map<std::int64_t, std::vector<Vector2>> cells_;
    std::size_t size_ = 0;
};

}  // namespace gearSPH
