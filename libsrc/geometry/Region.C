#include "geometry/Region.H"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace gearSPH
{

namespace
{

// Sizes that are a whole number of dx to this relative tolerance count as one.
constexpr double wholeTolerance = 1e-9;

// Region sizes and positions to 10 digits: a box a whole number of dx
// within round-off must show it.
std::string precise(double v, int precision = 10) { return str(v, precision); }

std::string vec(const Vector2& v)
{
    return "(" + precise(v[0]) + " " + precise(v[1]) + " 0)";
}

// Cells of dx in length: 0 if less than half a cell, -1 if not a whole
// number of cells (to the tolerance), tooManyCells past what a lattice
// side counts (an int).
constexpr long tooManyCells = -2;
long cellsOf(double length, double dx)
{
    if (!(length/dx < std::numeric_limits<int>::max())) return tooManyCells;
    const long n = std::lround(length/dx);
    if (n < 1) return 0;
    if (std::abs(n*dx - length) > wholeTolerance*length) return -1;
    return n;
}

RegionVelocity readVelocity(const Dictionary& r)
{
    RegionVelocity v;
    if (!r.isDict("velocity"))
    {
        v.value = r.getOrDefault<Vector2>("velocity", Vector2::Zero());   // [m/s]
        return v;
    }
    const Dictionary d = r.subDict("velocity");
    const std::string type = d.getWord("type", {"uniform", "taylorGreen", "rotation"});
    if (type == "uniform")
    {
        v.value = d.get<Vector2>("value");                                // [m/s]
    }
    else if (type == "taylorGreen")
    {
        v.type = RegionVelocity::Type::taylorGreen;
        v.U = d.get<double>("U");                                         // [m/s]
        v.L = d.getPositive("L");                                         // [m]
    }
    else
    {
        v.type = RegionVelocity::Type::rotation;
        v.centre = d.get<Vector2>("centre");                              // [m]
        v.omega = d.get<double>("omega");                                 // [rad/s], + ccw
    }
    d.rejectUnknownKeys();
    return v;
}

RegionPressure readPressure(const Dictionary& r)
{
    const Dictionary d = r.subDict("pressure");
    d.getWord("type", {"taylorGreen"});
    RegionPressure p;
    p.U = d.get<double>("U");                                             // [m/s]
    p.L = d.getPositive("L");                                             // [m]
    d.rejectUnknownKeys();
    return p;
}

void readBox(const Dictionary& d, Region& r, double dx)
{
    r.min = d.get<Vector2>("min");                                        // [m]
    r.max = d.get<Vector2>("max");                                        // [m]
    for (int a = 0; a < 2; ++a)
    {
        if (!(r.max[a] > r.min[a]))
        {
            d.fail("max", std::string("max is not above min in ") + (a ? "y" : "x") + ": min "
                   + vec(r.min) + ", max " + vec(r.max),
                   "a box spans min < x < max in both x and y");
        }
    }
    long n[2];
    for (int a = 0; a < 2; ++a) n[a] = cellsOf(r.max[a] - r.min[a], dx);
    const Vector2 nearest = r.min + dx*Vector2(std::max(1.0, std::round((r.max[0] - r.min[0])/dx)),
                                               std::max(1.0, std::round((r.max[1] - r.min[1])/dx)));
    for (int a = 0; a < 2; ++a)
    {
        const char* axis = a ? "y" : "x";
        const double size = r.max[a] - r.min[a];
        if (n[a] == 0)
        {
            d.fail("max", "the box holds no particle: it is " + str(size) + " m in " + axis
                   + " (max - min), less than dx = " + str(dx) + " m",
                   "make each side a whole number of dx, e.g. max " + vec(nearest));
        }
        if (n[a] == tooManyCells)
        {
            d.fail("max", "the box is " + precise(size/dx, 3) + " dx in " + axis + " (max - min), more "
                   "particles than a lattice side holds (2^31)", "raise dx in system/particleGenDict");
        }
        if (n[a] < 0)
        {
            const double cells = std::round(size/dx);
            d.fail("max", "the box is " + precise(size) + " m in " + axis + " (max - min), not a whole "
                   "number of dx = " + precise(dx) + " m (" + precise(size/dx, 8) + " dx)",
                   "the nearest multiple is " + precise(cells, 12) + " dx = " + precise(cells*dx)
                   + " m: max " + vec(nearest) + " (particles sit at min + (i + 1/2) dx)");
        }
    }
    r.nx = static_cast<int>(n[0]);
    r.ny = static_cast<int>(n[1]);
}

void readAnnulus(const Dictionary& d, Region& r, double dx)
{
    r.centre = d.get<Vector2>("centre");                                  // [m]
    r.innerRadius = d.getOrDefault<double>("innerRadius", 0.0);           // [m], 0: a disc
    r.outerRadius = d.get<double>("outerRadius");                         // [m]
    for (const char* key : {"innerRadius", "outerRadius"})
    {
        const double value = std::string(key) == "innerRadius" ? r.innerRadius : r.outerRadius;
        if (!(value >= 0))
        {
            d.fail(key, std::string("'") + key + "' must not be negative, got " + precise(value),
                   "innerRadius 0 makes a disc");
        }
    }
    if (!(r.innerRadius < r.outerRadius))
    {
        d.fail("outerRadius", "outerRadius " + precise(r.outerRadius) + " m is not above innerRadius "
               + precise(r.innerRadius) + " m", "an annulus spans innerRadius < r < outerRadius");
    }
    const double thickness = r.outerRadius - r.innerRadius;
    const long n = cellsOf(thickness, dx);
    const double cells = std::max(1.0, std::round(thickness/dx));
    if (n == 0)
    {
        d.fail("outerRadius", "the annulus holds no particle: it is " + str(thickness)
               + " m thick (outerRadius - innerRadius), less than dx = " + str(dx) + " m",
               "make it a whole number of dx thick, e.g. outerRadius " + precise(r.innerRadius + dx));
    }
    if (n == tooManyCells)
    {
        d.fail("outerRadius", "the annulus is " + precise(thickness/dx, 3) + " dx thick (outerRadius - "
               "innerRadius), more rings than a lattice holds (2^31)", "raise dx in system/particleGenDict");
    }
    if (n < 0)
    {
        d.fail("outerRadius", "the annulus is " + precise(thickness) + " m thick (outerRadius - "
               "innerRadius), not a whole number of dx = " + precise(dx) + " m ("
               + precise(thickness/dx, 8) + " dx)",
               "the nearest multiple is " + precise(cells, 12) + " dx: outerRadius "
               + precise(r.innerRadius + cells*dx) + " (rings sit at innerRadius + (k + 1/2) dx)");
    }
    r.rings = static_cast<int>(n);
}

}  // namespace

const char* regionKindName(RegionKind kind)
{
    return kind == RegionKind::fluid ? "fluid" : "wall";
}

const char* regionShapeName(RegionShape shape)
{
    return shape == RegionShape::box ? "box" : "annulus";
}

Vector2 RegionVelocity::at(const Vector2& x) const
{
    switch (type)
    {
        case Type::uniform:
            return value;
        case Type::taylorGreen:
        {
            const double k = 2*pi/L;
            return U*Vector2(-std::cos(k*x[0])*std::sin(k*x[1]), std::sin(k*x[0])*std::cos(k*x[1]));
        }
        case Type::rotation:
        {
            const Vector2 r = x - centre;
            return omega*perpendicular(r);
        }
    }
    return value;
}

std::string RegionVelocity::describe() const
{
    switch (type)
    {
        case Type::uniform:
            return "velocity " + str(value) + " m/s";
        case Type::taylorGreen:
            return "Taylor-Green velocity U " + str(U) + " m/s, L " + str(L) + " m";
        case Type::rotation:
            return "rotation " + str(omega) + " rad/s about " + str(centre);
    }
    return {};
}

double RegionPressure::at(const Vector2& x, double rho0) const
{
    const double k = 4*pi/L;
    return -0.25*rho0*U*U*(std::cos(k*x[0]) + std::cos(k*x[1]));
}

std::string RegionPressure::describe() const
{
    return "Taylor-Green pressure U " + str(U) + " m/s, L " + str(L) + " m";
}

std::string Region::describe() const
{
    std::string text = std::string(regionKindName(kind)) + " " + regionShapeName(shape);
    if (shape == RegionShape::box)
    {
        text += " " + str(min) + " to " + str(max) + " m, " + std::to_string(nx) + " x " + std::to_string(ny);
    }
    else
    {
        text += " about " + str(centre) + ", r " + str(innerRadius)
              + " to " + str(outerRadius) + " m, " + std::to_string(rings) + " rings";
    }
    return text;
}

Region readRegion(const Dictionary& regions, const std::string& name, double dx)
{
    const std::string tag = "region '" + name + "'";
    try
    {
        if (!regions.isDict(name))
        {
            regions.fail(name, tag + " must be a sub-dictionary",
                         "write " + name + " { kind fluid; shape box; min (...); max (...); }");
        }
        const Dictionary d = regions.subDict(name);
        Region r;
        r.name = name;
        r.kind = d.getWord("kind", {"fluid", "wall"}) == "fluid" ? RegionKind::fluid : RegionKind::wall;
        r.shape = d.getWord("shape", {"box", "annulus"}) == "box" ? RegionShape::box : RegionShape::annulus;
        if (r.shape == RegionShape::box) readBox(d, r, dx);
        else readAnnulus(d, r, dx);
        r.velocity = readVelocity(d);
        if (d.found("pressure"))
        {
            if (r.kind == RegionKind::wall)
            {
                d.fail("pressure", "a wall region takes no pressure: the solver gives wall "
                       "particles theirs from the fluid next to them",
                       "leave pressure out, or make the region kind fluid");
            }
            r.pressure = readPressure(d);
        }
        if (d.found("temperature")) r.temperature = d.getTemperature("temperature");   // [K]
        d.rejectUnknownKeys();
        return r;
    }
    catch (const FatalError& e)
    {
        // Name the region in every error (those that do not already).
        if (e.message().find(tag) != std::string::npos
            || e.message().find("regions/" + name) != std::string::npos)
        {
            throw;
        }
        throw FatalError(tag + ": " + e.message(), e.where(), e.hint());
    }
}

std::vector<Region> readRegions(const Dictionary& parent, double dx)
{
    const Dictionary regions = parent.subDict("regions");
    std::vector<Region> list;
    for (const std::string& name : regions.keys()) list.push_back(readRegion(regions, name, dx));
    if (list.empty())
    {
        parent.fail("regions", "'regions' holds no region",
                     "add one, e.g. water { kind fluid; shape box; min (0 0 0); max (0.1 0.2 0); }, "
                     "or leave regions out");
    }
    return list;
}

std::vector<RegionSite> regionLattice(const Region& r, double dx)
{
    std::vector<RegionSite> sites;
    if (r.shape == RegionShape::box)
    {
        sites.reserve(static_cast<std::size_t>(r.nx)*r.ny);
        for (int j = 0; j < r.ny; ++j)
        {
            for (int i = 0; i < r.nx; ++i)
            {
                sites.push_back({r.min + Vector2((i + 0.5)*dx, (j + 0.5)*dx), dx*dx});
            }
        }
        return sites;
    }
    for (int k = 0; k < r.rings; ++k)
    {
        const double radius = r.innerRadius + (k + 0.5)*dx;
        const int m = std::max(1, static_cast<int>(std::lround(2*pi*radius/dx)));
        const double area = 2*pi*radius*dx/m;
        for (int j = 0; j < m; ++j)
        {
            const double angle = 2*pi*j/m;
            sites.push_back({r.centre + radius*Vector2(std::cos(angle), std::sin(angle)), area});
        }
    }
    return sites;
}

}  // namespace gearSPH
