#pragma once
// All particles of a scene, structure-of-arrays: one vector per field, one
// entry per particle, so that every loop streams only the fields it needs.

#include "dictionary/Vector2.H"

#include <cstdint>
#include <string>
#include <vector>

namespace gearSPH
{

// What a particle is. Fluid particles move by the SPH equations; wall and
// gear particles are solids (dummy particles of Adami et al. 2012) that carry
// mass, density, temperature and a prescribed motion.
enum class Kind : std::uint8_t { fluid = 0, wall = 1, gear = 2 };

const char* kindName(Kind kind);  // "fluid", "wall", "gear"

struct ParticleSet
{
    // Written to and read from every time folder (see FieldIO.H).
    std::vector<Vector2> x;          // position [m]
    std::vector<Vector2> v;          // velocity [m/s] (leap-frog: half a step behind x)
    std::vector<double> rho;         // density [kg/m^3] (leap-frog: half step)
    std::vector<double> p;           // pressure [Pa] (derived from rho; the solids' extrapolated)
    std::vector<double> T;           // temperature [K] (leap-frog: half step)
    std::vector<double> mass;        // mass per unit depth [kg/m]
    std::vector<Kind> kind;
    std::vector<std::int32_t> body;  // gear index for gears, -1 otherwise
    // Position at t = 0 relative to nothing (absolute): rigid bodies are
    // placed by rotating it about their centre by the current angle, so that
    // positions never drift.
    std::vector<Vector2> x0;         // [m]

    std::size_t size() const { return x.size(); }
    // Appends one particle (p = 0, x0 = x).
    void add(const Vector2& position, const Vector2& velocity, double density,
             double temperature, double particleMass, Kind particleKind,
             std::int32_t bodyId);
    // Reorders every field: new index i holds old particle order[i].
    void permute(const std::vector<std::size_t>& order);
    // Removes the particles whose remove[i] is true, keeping the order.
    void removeIf(const std::vector<char>& remove);

    std::size_t count(Kind k) const;
    // The farthest any coordinate of x or x0 lies from 0 [m]: what an
    // ascii write must hold to writePrecision digits.
    double largestCoordinate() const;
};

// Every gear particle's body id names one of gearNames (system/gearDict's
// gears, counted from 0), and every gear has particles; else a FatalError
// naming bodyIdSource (the field read, e.g. "0.1/bodyId"), as when the
// particles were made (particleGen) with another gearDict:
//   particle body id 2 in 0.1/bodyId has no gear in system/gearDict
//   (gears: wheel, pinion)
void checkGearBodies(const ParticleSet& particles, const std::vector<std::string>& gearNames,
                     const std::string& bodyIdSource);

// Fluid at rest: what settling moves, hydrostaticStart sets, the pool's
// surface is measured from and particleGen packs against the gears.
inline bool atRest(const ParticleSet& particles, std::size_t i)
{
    return particles.kind[i] == Kind::fluid && particles.v[i].squaredNorm() == 0;
}

// Walls never move: each wall particle stands where it was laid (x == x0,
// written as positions and referencePositions alike); else a FatalError
// naming the particle and timeName's files, as after a hand edit of
// positions that put a wall particle into the oil.
void checkWallsInPlace(const ParticleSet& particles, const std::string& timeName);

}  // namespace gearSPH
