#pragma once
// The particles of a gear solid that follow its outline (particleGen), so
// that the gear's surface is smooth to the fluid and its dummy particles
// fill the kernel support evenly (Adami et al. 2012 walls):
//
//   surface layers  L curves at depths (k + 1/2) dx inside the outline,
//                   k = 0 .. L-1 (inward offsets of the outline polygon),
//                   each resampled at equal arc-length spacing as close to dx
//                   as its length allows, the same on every tooth; a particle
//                   stands for its arc share x dx. The outer layer's points
//                   start at the phase (of 16 tried) that brings them closest
//                   to every point of the outline (tooth tip corners).
//   bore rings      with a bore (or a rim), L rings at radii
//                   R + (k + 1/2) dx, round(2 pi r/dx) particles each, area
//                   2 pi r dx/n
//   interior        the square lattice (i, j) dx of the gear frame (one point
//                   on the centre) at least L dx inside outline and bore,
//                   area dx^2
//
// Where the solid is narrower than twice a layer's depth (tooth tips) its
// offset folds over: what lies less than (k + 1/2) dx - 0.02 dx deep below
// outline or bore is cut away, and the parts on either side of a cut loop
// are joined at their crossing (which keeps a particle where the layer
// turns back in a tooth). A particle closer than 0.8 dx to one placed
// before it (outer layers first, outline before bore, lattice last) is
// dropped and its area shared among the kept ones of its layer within
// 1.5 dx (a lattice point's: the innermost layer's, beyond the fluid's
// reach), so that the areas add up to the solid's. Everything is laid out
// in the gear frame (centre at the origin, tooth 0 on +x) and turned by
// the phase into the world at t = 0.

#include "geometry/GearTrain.H"
#include "geometry/PointGrid.H"

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace gearSPH
{

// Distance to the edges of a closed polygon, the edges binned in square
// cells of side `reach`: exact up to reach, reach beyond.
class PolygonDistance
{
public:
    PolygonDistance(const std::vector<Vector2>& closedPolygon, double reach);

    // min(distance from x to the polygon's edges, reach).
    double operator()(const Vector2& x) const;
    // The point of the edges nearest to x, if one is within reach.
    std::optional<Vector2> closestPoint(const Vector2& x) const;
    // That point and which side of the polygon x is on, if within reach.
    struct Nearest
    {
        Vector2 point;
        bool inside;
    };
    std::optional<Nearest> nearest(const Vector2& x) const;
    double reach() const { return reach_; }

private:
    std::int64_t cellOf(double c) const;
    // The nearest edge within reach (-1 if none) and its squared distance.
    std::pair<int, double> nearestEdge(const Vector2& x) const;

    double reach_;
    std::vector<Vector2> vertices_;
    double orientation_;  // +1 counter-clockwise, -1 clockwise
    std::unordered_map<std::uint64_t, std::vector<int>> cells_;  // edge i: vertex i to i + 1
};

// Signed area of a closed polygon (> 0 counter-clockwise).
double polygonArea(const std::vector<Vector2>& closedPolygon);

// Surface layers of a gear: one more than the wall layers of the kernel
// support, ceil(2 h/dx) + 1.
int gearSurfaceLayers(double hOverDx);

enum class GearParticleSource { surface, bore, interior };

struct GearParticles
{
    std::vector<Vector2> x;                  // [m] world, t = 0
    std::vector<double> area;                // [m^2 per m depth] each particle's share
    std::vector<GearParticleSource> source;
    std::vector<int> layer;                  // surface, bore: k (depth (k + 1/2) dx); interior: -1
    int surfaceLayers = 0;                   // L
    // The area the particles stand for, exactly: outline polygon less the
    // bore (or the rim's inside) [m^2 per m depth].
    double solidArea = 0;

    std::size_t size() const { return x.size(); }
    std::size_t count(GearParticleSource s) const;
    double totalArea() const;                // sum of the shares
};

GearParticles gearParticles(const Gear& gear, double dx, int surfaceLayers);

// Where fluid may start next to a gear at t = 0 (world points).
class GearOutlineDistance
{
public:
    // Distances are exact up to reach.
    GearOutlineDistance(const Gear& gear, double reach);

    // 0 inside the outline (bore included), else min(distance to it, reach).
    double operator()(const Vector2& x) const;
    // The outline's point nearest to x (world, t = 0), if within reach.
    std::optional<Vector2> closestPoint(const Vector2& x) const;
    const Gear& gear() const { return gear_; }

private:
    Gear gear_;
    PolygonDistance distance_;
};

// A gear's solid as its particles stand for it: the outline polygon they
// are laid along (not the exact involute, a few um away on the flanks:
// fluid put back just outside the polygon must not count as inside), less
// the bore or the rim's inside.
class GearSolid
{
public:
    // Depths and nearest points exact up to reach.
    GearSolid(const Gear& gear, double reach);

    // How deep a point (gear frame) inside the solid is, and the outline's
    // nearest point to it (none deeper than reach).
    struct Intrusion
    {
        double depth;
        std::optional<Vector2> surface;
    };
    std::optional<Intrusion> intrusion(const Vector2& xInGearFrame) const;
    // A world point inside the solid at time t.
    bool contains(const Vector2& x, double t) const;

private:
    Gear gear_;
    PolygonDistance outline_;
};

}  // namespace gearSPH
