#pragma once
// Regions of system/particleGenDict (the `regions` sub-dictionary): boxes
// and annuli of fluid or wall particles with an initial velocity, pressure
// and temperature, for scenes that are not gears, tank, pool or jet
// (validation cases: dam break, Poiseuille, Couette, Taylor-Green, ...).
//
//   regions
//   {
//       water                              // any name; laid out in file order
//       {
//           kind        fluid;             // fluid | wall
//           shape       box;               // box | annulus
//           min (0 0 0); max (0.1 0.2 0);  // box [m]
//           centre (0 0 0); innerRadius 0; outerRadius 0.05;   // annulus [m]
//           velocity    (0 0 0);           // or { type uniform; value (u v 0); }
//                                          //    { type taylorGreen; U 1; L 1; }
//                                          //    { type rotation; centre (0 0 0); omega 1; }
//           pressure    { type taylorGreen; U 1; L 1; }   // fluid only, optional
//           temperature 293;               // [K] optional, default the oil's T
//       }
//   }
//
// Lattices (each particle stands for the area it is given):
//   box      cells min + ((i + 1/2) dx, (j + 1/2) dx), i < nx, j < ny, where
//            nx dx, ny dx are the box's sides (they must be whole multiples
//            of dx to 1e-9 relative); area dx^2
//   annulus  rings k = 0 .. n-1 at r_k = innerRadius + (k + 1/2) dx,
//            n dx = outerRadius - innerRadius (a whole multiple of dx), each
//            with m_k = max(1, round(2 pi r_k/dx)) particles at angles
//            2 pi j/m_k; area 2 pi r_k dx/m_k, so the areas add up to
//            pi (outerRadius^2 - innerRadius^2) exactly

#include "dictionary/Dictionary.H"

#include <optional>
#include <string>
#include <vector>

namespace gearSPH
{

enum class RegionKind { fluid, wall };
enum class RegionShape { box, annulus };

// The initial velocity of a region's particles.
struct RegionVelocity
{
    enum class Type { uniform, taylorGreen, rotation };
    Type type = Type::uniform;
    Vector2 value = Vector2::Zero();     // uniform [m/s]
    double U = 0, L = 1;                 // taylorGreen [m/s], [m]
    Vector2 centre = Vector2::Zero();    // rotation [m]
    double omega = 0;                    // rotation [rad/s], > 0 counterclockwise

    // uniform      value
    // taylorGreen  (-U cos(2 pi x/L) sin(2 pi y/L), U sin(2 pi x/L) cos(2 pi y/L))
    // rotation     omega e_z x (x - centre)
    Vector2 at(const Vector2& x) const;
    std::string describe() const;
};

// The initial pressure of a fluid region (none: p = 0, rho = rho0).
struct RegionPressure
{
    enum class Type { taylorGreen };
    Type type = Type::taylorGreen;
    double U = 0, L = 1;                 // taylorGreen [m/s], [m]

    // taylorGreen  -rho0 U^2/4 (cos(4 pi x/L) + cos(4 pi y/L))  [Pa]
    double at(const Vector2& x, double rho0) const;
    std::string describe() const;
};

struct Region
{
    std::string name;
    RegionKind kind = RegionKind::fluid;
    RegionShape shape = RegionShape::box;
    Vector2 min = Vector2::Zero(), max = Vector2::Zero();   // box [m]
    int nx = 0, ny = 0;                                     // box cells
    Vector2 centre = Vector2::Zero();                       // annulus [m]
    double innerRadius = 0, outerRadius = 0;                // annulus [m]
    int rings = 0;                                          // annulus
    RegionVelocity velocity;
    std::optional<RegionPressure> pressure;
    std::optional<double> temperature;                      // [K]; none: the oil's

    std::string describe() const;  // "fluid box (0 0) to (0.1 0.2) m"
};

// One lattice site: where, and the area [m^2 per unit depth] it stands for.
struct RegionSite
{
    Vector2 x;
    double area;
};

// Reads every region of parent's `regions` sub-dictionary (parent:
// particleGenDict) in file order, checking each against the lattice
// spacing dx. Errors name the region and the keyword; unknown keywords are
// errors; an empty `regions` is one.
std::vector<Region> readRegions(const Dictionary& parent, double dx);
// One region, `name` in the `regions` dictionary.
Region readRegion(const Dictionary& regions, const std::string& name, double dx);

// The lattice above (box: rows j, each i = 0 .. nx-1; annulus: rings from
// the inside out).
std::vector<RegionSite> regionLattice(const Region& region, double dx);

const char* regionKindName(RegionKind kind);    // "fluid", "wall"
const char* regionShapeName(RegionShape shape); // "box", "annulus"

}  // namespace gearSPH
