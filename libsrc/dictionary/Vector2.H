#pragma once
// The plane's vector: the type the dictionaries read `(x y)` into, and
// every library's, with the two products of the plane that Eigen's 2D
// vectors do not have.

#include <Eigen/Core>

namespace gearSPH
{

using Vector2 = Eigen::Vector2d;

// The z component of a x b.
inline double cross(const Vector2& a, const Vector2& b)
{
    return a[0]*b[1] - a[1]*b[0];
}

// a turned a quarter turn counter-clockwise, z x a: a body turning at
// omega about c moves at omega perpendicular(x - c).
inline Vector2 perpendicular(const Vector2& a)
{
    return Vector2(-a[1], a[0]);
}

}  // namespace gearSPH
