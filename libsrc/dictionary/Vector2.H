#pragma once
// The plane's vector: the type the dictionaries read `(x y)` into, and
// every library's, with the two products of the plane that Eigen's 2D
// vectors do not have.

#include "dictionary/FatalError.H"

#include <Eigen/Core>

#include <string>

namespace gearSPH
{

using Vector2 = Eigen::Vector2d;

// The plane's angles are in radians; M_PI is POSIX's, not C++17's.
constexpr double pi = 3.14159265358979323846;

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

// A point or vector as a message shows it, "(x y)", as the dictionaries
// write it; each component as str gives a number.
inline std::string str(const Vector2& a, int precision = 6)
{
    return "(" + str(a[0], precision) + " " + str(a[1], precision) + ")";
}

}  // namespace gearSPH
