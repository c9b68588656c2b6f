#pragma once
// What particleGen lays the particles from: the case's dictionaries, read
// and checked before any particle is made, so that a mistake stops here
// and not after the particles are laid.

#include "case/Case.H"
#include "case/ControlDict.H"
#include "dictionary/Dictionary.H"
#include "geometry/GearTrain.H"
#include "geometry/Jet.H"
#include "geometry/Region.H"
#include "particles/FieldIO.H"
#include "sph/Equations.H"
#include "sph/Material.H"
#include "sph/SphParameters.H"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gearSPH::particleGen
{

// What particleGenDict asks for.
struct Layout
{
    double dx = 0;                  // [m] lattice spacing
    bool tank = false;              // a tank is given
    double width = 0, height = 0;   // [m] tank inside
    std::optional<double> wallTemperature;  // [K] of the tank walls; default the oil's
    std::optional<double> depth;    // [m] pool
    double clearance = 0;           // [m] fluid to wall, jet (and region) particles
    double gearClearance = 0;       // [m] fluid to gear particles
    std::vector<Region> regions;    // in file order
};

struct ParticleGenInputs
{
    explicit ParticleGenInputs(Dictionary particleGenDict) : genDict(std::move(particleGenDict)) {}

    Dictionary genDict;             // system/particleGenDict
    Layout layout;
    // hOverDx (the walls' depth) and c0 (a region's pressure) are
    // particleGen's; the rest of sphDict is the solver's, but read and
    // checked as it reads it, so that a misspelt kernel or wallHeat stops
    // here.
    std::optional<Dictionary> sphDict;
    double hOverDx = SphParameters{}.hOverDx;
    int wallLayers = 0;
    Periodicity periodicity;
    Material oil;
    // A region's pressure field sets its density by the solver's Tait
    // equation of state, whose c0 particleGen cannot guess.
    std::optional<TaitEquationOfState> eos;
    std::optional<Dictionary> gearDict;
    std::vector<Gear> gears;
    std::vector<Material> gearMaterials;  // by body id
    std::optional<Dictionary> jetDict;
    std::optional<Jet> jet;
    std::optional<ControlDict> control;
    WriteOptions writeOptions;      // controlDict's, where it has one
};

// The inputs of the case, each file as its reader checks it, and then
// together: the gears within the tank and resolved by dx, the jet laid
// wide and long enough, and the particles no more than the memory holds.
ParticleGenInputs readParticleGenInputs(const Case& run);

}  // namespace gearSPH::particleGen
