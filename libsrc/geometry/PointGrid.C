#include "geometry/PointGrid.H"

#include <algorithm>
#include <cmath>

namespace gearSPH
{

PointGrid::PointGrid(double cellSize)
    : cellSize_(cellSize)
{}

std::int64_t PointGrid::cellOf(double c) const
{
    return static_cast<std::int64_t>(std::floor(c/cellSize_));
}

void PointGrid::insert(const Vector2& x)
{
    cells_[cellKey(cellOf(x[0]), cellOf(x[1]))].push_back(x);
    ++size_;
}

void PointGrid::insert(const std::vector<Vector2>& points)
{
    for (const Vector2& x : points) insert(x);
}

bool PointGrid::anyCloserThan(const Vector2& x, double radius) const
{
    const std::int64_t ci = cellOf(x[0]), cj = cellOf(x[1]);
    const double r2 = radius*radius;
    for (std::int64_t i = ci - 1; i <= ci + 1; ++i)
    {
        for (std::int64_t j = cj - 1; j <= cj + 1; ++j)
        {
            const auto cell = cells_.find(cellKey(i, j));
            if (cell == cells_.end()) continue;
            for (const Vector2& p : cell->second)
            {
                if ((p - x).squaredNorm() < r2) return true;
            }
        }
    }
    return false;
}

double PointGrid::nearestDistance(const Vector2& x) const
{
    return nearest(x, false);
}

double PointGrid::nearestDistanceExcludingSelf(const Vector2& x) const
{
    return nearest(x, true);
}

double PointGrid::nearest(const Vector2& x, bool skipSelf) const
{
    const std::int64_t ci = cellOf(x[0]), cj = cellOf(x[1]);
    double d2 = cellSize_*cellSize_;
    for (std::int64_t i = ci - 1; i <= ci + 1; ++i)
    {
        for (std::int64_t j = cj - 1; j <= cj + 1; ++j)
        {
            const auto cell = cells_.find(cellKey(i, j));
            if (cell == cells_.end()) continue;
            for (const Vector2& p : cell->second)
            {
                if (skipSelf && p == x) { skipSelf = false; continue; }
                d2 = std::min(d2, (p - x).squaredNorm());
            }
        }
    }
    return std::sqrt(d2);
}

}  // namespace gearSPH
