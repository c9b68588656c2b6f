#pragma once
// Everything a run needs to know about its case, read and validated once:
// numerics (system/sphDict), materials (constant/*Properties), gravity
// (constant/g), gears (system/gearDict), jet (system/jetDict), the lattice
// spacing and tank (system/particleGenDict).

#include "case/Case.H"
#include "geometry/GearTrain.H"
#include "geometry/Jet.H"
#include "geometry/PointGrid.H"
#include "sph/Material.H"
#include "sph/SphParameters.H"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace gearSPH
{

struct ParticleSet;
struct TimeState;

// The tank's inner box [0, width] x [0, height], open at the top.
struct Tank
{
    double width = 0;
    double height = 0;
    double wallThickness = 0;  // the wall layers' depth outside the inner box [m]
    bool ownWallTemperature = false;  // particleGenDict's wallTemperature, not the oil's T, at t = 0
    // Inside a wall: below the top of the walls, outside the inner box, and
    // within the walls' thickness. Farther out is outside the tank: oil
    // splashed over the top of a wall falls there until it leaves the domain.
    bool behindWall(const Vector2& x) const
    {
        return x[1] < height && (x[0] < 0 || x[0] > width || x[1] < 0)
            && x[0] >= -wallThickness && x[0] <= width + wallThickness && x[1] >= -wallThickness;
    }
    // Fluid found behind a wall, at `from` before the step, leaves it back
    // to that side (into the tank, out beyond the wall, or up over its top;
    // from within the wall, through its nearest face), placed `clearance`
    // past the face with its velocity into the wall removed. Returns how
    // deep behind that face it was [m].
    double putOutOfWall(Vector2& x, Vector2& v, const Vector2& from, double clearance) const;
    // How deep behind the wall's nearest face a point behindWall is [m].
    double depthBehindWall(const Vector2& x) const;
    // Oil at x moving along direction that falls past the tank, open at the
    // top only: beside its sides, unless above the walls and aimed in over
    // them. "" if none, else where (for a message).
    std::string besideIt(const Vector2& x, const Vector2& direction) const;
};

// constant/g's value [m/s^2], its dimensions and magnitude checked (the
// solver's, and particleGen's before it lays a particle).
Vector2 readGravity(const Case& run);

struct Scene
{
    SphParameters sph;
    Material oil;
    // constant/gearProperties (readSolidMaterials): each gear's, by body id,
    // and the walls' when wallHeat is conducting.
    std::vector<Material> gearMaterials;
    std::optional<Material> wallMaterial;
    Vector2 g = Vector2::Zero();   // [m/s^2]
    double dx = 0;                 // lattice spacing [m]
    std::vector<Gear> gears;
    std::optional<Jet> jet;
    std::optional<Tank> tank;
    // "file: key value" for every entry of sphDict, gearDict and jetDict not
    // given (its default taken), for the log.
    std::vector<std::string> defaultsUsed;

    static Scene read(const Case& run);

    double h() const { return sph.hOverDx*dx; }
    // Gravity less its periodic components: along a periodic direction the
    // oil has no height, so no hydrostatic pressure gradient and no fall (a
    // body-force-driven channel).
    Vector2 hydrostaticGravity() const
    {
        Vector2 gh = g;
        for (int d = 0; d < 2; ++d)
        {
            if (sph.periodicity.periodic[d]) gh[d] = 0;
        }
        return gh;
    }
    // hydrostaticGravity() as its magnitude g and the direction against it,
    // up, which heights and depths are measured along ((0, 1) where g is
    // 0: no fall, no depth).
    struct Vertical
    {
        Vector2 up;
        double g;
    };
    Vertical vertical() const
    {
        const Vector2 gh = hydrostaticGravity();
        const double g = gh.norm();
        return {g > 0 ? Vector2(-gh/g) : Vector2(0, 1), g};
    }
};

// The speed of sound, c0 = c0Factor x V_max unless the case gives c0; V_max
// covers every velocity scale of the scene (model.md §2): gear tip speeds,
// the jet, free fall over the fluid's height, and referenceVelocity. A jet
// also strikes what it lands on: c0 is at least the c0 that holds that
// strike (soundSpeedHolding below; the jet after its fall plus the fastest
// flank's normal speed).
struct SoundSpeed
{
    double c0;
    std::string reason;  // for the log
};
// withFreeFall false leaves the free fall out (and a jet's speed-up in it):
// what a restart sets against the c0 it keeps, where the oil's height has
// moved since but its speeds are what a user edits.
SoundSpeed soundSpeed(const Scene& scene, const ParticleSet& particles, bool withFreeFall = true);

// Oil struck at v (a flank, a wall, other oil) is compressed by about v/c0
// once stopped (the acoustic jump), and by SPH somewhat more: the tank's
// oil dropped onto its floor at 1.5 m/s stays within 5 % from c0 = 34-38
// m/s, where v/c0 says 30 (SolverRunTest): 1.25 v/c0, with a margin.
constexpr double strikeOvershoot = 1.25;
inline double strikeCompression(double v, double c0) { return strikeOvershoot*v/c0; }
// The c0 that holds a strike at v within a compression bound.
inline double soundSpeedHolding(double v, double bound) { return strikeOvershoot*v/bound; }

// A start value in a folder at step 0 (a temperature, the jet's speed) is
// not the one its dictionary gives: beyond what a coarse writePrecision
// rounds, so 0/T or 0/U edited, or made for another dictionary (the start
// checks' warnings).
inline bool offStartValue(double value, double given) { return std::abs(value - given) > 1e-4*given; }

// particleGen lays the tank walls wallLayers(hOverDx) deep at dx, and the
// solver takes that depth for the walls' (farther out is outside the
// tank): a FatalError at particleGenDict's dx or sphDict's hOverDx if the
// floor in particles (the time folder timeName) has another number of
// layers, laid for another dx or hOverDx; and at the oil's rho if the
// floor's particles do not have its rho0 dx^2, the mass particleGen gives
// the oil's particles too. Returns a warning where, in a folder at step 0,
// t = 0, the floor is not at the oil's T, at which particleGen lays the
// walls and the pool (unless particleGenDict gives the tank a
// wallTemperature): an oil T edited since, no error (0/T is an initial
// condition).
std::vector<std::string> checkTankWalls(const Case& run, const Scene& scene, const ParticleSet& particles,
                                        const TimeState& state, const std::string& timeName);

// A particle laid beyond a periodic side of sphDict's domain is moved to
// where it wraps to at the start (LeapFrog::prepare), and the domain's two
// ends meet across that side: a FatalError at sphDict's domain/min or
// domain/max where a particle wrapped there, or one across the side from
// it, lies within dx/2 of another (a periodic domain that cuts a tank
// wraps its walls into the oil). For the particles as laid: particleGen's,
// and a start from step 0.
void refuseParticlesWrappedOntoOthers(const Case& run, const Periodicity& periodicity, double dx,
                                      const ParticleSet& particles);

// The periodic sides are part of the scene the particles were laid for:
// kept in the time state, and a FatalError at sphDict's domain where a
// restart from the time folder timeName finds others (particles laid for
// one period land on others under another). A state written before they
// were kept is taken as it is.
void keepPeriodicDomain(const Case& run, const Periodicity& periodicity, TimeState& state,
                        const std::string& timeName);

// particleGen gives each gear's particles its material's density, and the
// solver takes their mass and volume from the particles: a FatalError at
// the material's rho in constant/gearProperties if a gear's particles in
// the time folder timeName hold another (beyond the 0.1 % a coarse
// writePrecision may round it by). Call after checkGearBodies.
void checkGearDensities(const Scene& scene, const ParticleSet& particles, const std::string& timeName);

// particleGen lays each gear's particles from gearDict at dx, and the
// solver moves them as they are (x0, where they stood at t = 0): a
// FatalError at the gear in system/gearDict if they are not what
// particleGen makes of it now (its teeth, module, profile, centre, phase or
// bore, or dx or hOverDx, changed since). Returns a warning for each gear
// whose particles in a folder at step 0, t = 0, are not all at its
// gearDict temperature (0/T may be edited as an initial condition, so it
// is no error). Call after checkGearBodies.
std::vector<std::string> checkGearParticles(const Case& run, const Scene& scene, const ParticleSet& particles,
                                            const TimeState& state, const std::string& timeName);
// The same against gears laid once (madeGears), for a tool that checks
// many time folders: laying the gears is most of the check's cost.
struct MadeGears
{
    std::vector<PointGrid> sites;  // by gear: where particleGen lays its particles
};
MadeGears madeGears(const Scene& scene);
std::vector<std::string> checkGearParticles(const Case& run, const Scene& scene, const MadeGears& made,
                                            const ParticleSet& particles, const TimeState& state,
                                            const std::string& timeName);

// A gear turns by its speed and rampTime from rest at t = 0 (Gear::angle).
// Both may change between runs: the time state keeps the ones each gear ran
// with and its angleOffset (by body id), and where gearDict's differ, the
// gear's angleOffset is set so that it turns on from the angle it had
// reached (not from where the new speed would have put it since t = 0, a
// jump of its teeth through the oil). Returns each such change: a note for
// the log, and by how much its flanks' speed along their normal jumps at
// the restart (Omega r_b, 0 for a cylinder). A state written before these
// were kept is taken to have run at gearDict's.
struct SpeedChange
{
    std::string note;
    int body;
    double flankSpeedJump;  // [m/s]
};
std::vector<SpeedChange> continueGearRotations(Scene& scene, TimeState& state);

// The jet's speed and temperature may change between runs too: the time
// state keeps the ones it ran with. Returns a note for the log for each
// that jetDict now gives otherwise (the inlet zone feeds at jetDict's from
// the restart on); none for a state written before they were kept.
std::vector<std::string> continueJet(const Scene& scene, TimeState& state);

}  // namespace gearSPH
