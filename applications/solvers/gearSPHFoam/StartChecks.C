#include "StartChecks.H"

#include "particles/FieldIO.H"
#include "sph/LeapFrog.H"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace gearSPH::solver
{

namespace
{

// A time folder holds the state of the time it names: one copied or renamed
// would start the run at another time than its name (a negative first
// step, or a later folder taken for the start).
void requireStateOfItsTime(const TimeDirectory& start, const TimeState& state)
{
    if (namesTime(start.name, state.value)) return;
    const std::filesystem::path file = start.path/"uniform"/"time";
    char text[300];
    std::snprintf(text, sizeof text, "time folder %s holds the state of t = %.17g (value in "
                  "uniform/time), not of the time its name says", start.name.c_str(), state.value);
    throw FatalError(text, Dictionary::read(file).where("value"),
                     "was the folder copied or renamed? Name it after its value, or start from "
                     "another time (startFrom, startTime in system/controlDict)");
}

// A flank striking the oil at `speed` compresses it (strikeCompression):
// where past maxDensityVariation, by how much and the c0 that would hold
// it within (soundSpeedHolding).
struct Strike
{
    double compression;
    double c0Holding;  // [m/s]
};
std::optional<Strike> strikePastTheBound(const Scene& scene, double speed, double c0)
{
    const double compression = strikeCompression(speed, c0);
    if (compression <= scene.sph.maxDensityVariation) return std::nullopt;
    return Strike{compression, soundSpeedHolding(speed, scene.sph.maxDensityVariation)};
}

// A gear at full speed from t = 0 strikes the oil with its flanks; on an
// involute flank the normal velocity is Omega r_b everywhere, and a strike
// at that speed compresses the oil by about 1.25 Omega r_b/c0
// (strikeCompression). Beyond maxDensityVariation the run would stop in its first steps:
// say so up front, with what would do. (A plain cylinder's surface moves
// tangentially and strikes nothing; a gear with no oil within reach of
// its teeth at the start strikes none either.)
void refuseSuddenStartBeyondBound(const Case& run, const Scene& scene, const ParticleSet& particles,
                                  double c0)
{
    for (const Gear& gear : scene.gears)
    {
        if (gear.rampTime > 0 || gear.shape.isCylinder()) continue;
        const double reach = gear.shape.tipRadius() + 2*scene.h();
        bool oilNear = false;
        for (std::size_t i = 0; i < particles.size() && !oilNear; ++i)
        {
            oilNear = particles.kind[i] == Kind::fluid && (particles.x[i] - gear.centre).norm() < reach;
        }
        if (!oilNear) continue;
        const double normal = gear.flankNormalSpeed();
        const std::optional<Strike> strike = strikePastTheBound(scene, normal, c0);
        if (!strike) continue;
        const Dictionary gearDict = Dictionary::read(run.system("gearDict"));
        char text[400], hint[300];
        std::snprintf(text, sizeof text, "gear '%s' starts at full speed (rampTime 0): its flanks "
                      "strike the oil at Omega r_b = %.3g m/s, which compresses it by about "
                      "%.3g Omega r_b/c0 = %.3g, beyond maxDensityVariation %.3g (c0 = %.4g m/s)",
                      gear.name.c_str(), normal, strikeOvershoot, strike->compression,
                      scene.sph.maxDensityVariation, c0);
        std::snprintf(hint, sizeof hint, "ramp the speed up (rampTime in gears/%s; a few ms does), "
                      "or raise c0 to at least %.3g m/s (sphDict c0 or c0Factor)",
                      gear.name.c_str(), strike->c0Holding);
        throw FatalError(text, gearDict.subDict("gears").where(gear.name), hint);
    }
}

// A speed changed at a restart is taken at once (a ramp runs from t = 0):
// the flanks strike the oil faster by the jump, as a sudden start does
// (refuseSuddenStartBeyondBound), but what the run may do about it is a
// larger c0, so it is warned of, not refused.
void warnOfSuddenSpeedChanges(const Scene& scene, const std::vector<SpeedChange>& changes, double c0)
{
    for (const SpeedChange& change : changes)
    {
        const std::optional<Strike> strike = strikePastTheBound(scene, change.flankSpeedJump, c0);
        if (!strike) continue;
        std::printf("\nWarning: gear '%s' changes speed at once at this restart: its flanks strike the oil "
                    "%.3g m/s faster, which compresses it by about %.3g, beyond maxDensityVariation %.3g "
                    "(c0 = %.4g m/s); the run may stop on compression: give c0 %.3g m/s or more in "
                    "system/sphDict\n\n", scene.gears[change.body].name.c_str(), change.flankSpeedJump,
                    strike->compression, scene.sph.maxDensityVariation, c0, strike->c0Holding);
    }
}

}  // namespace

StartState readStart(const Case& run, Scene& scene, RunTime& runTime, TimeState& state)
{
    StartState start{readTimeFolder(runTime.startDirectory().path, &state), {}};
    ParticleSet& particles = start.particles;
    requireStateOfItsTime(runTime.startDirectory(), state);
    runTime.holdPositions(particles.largestCoordinate(), scene.dx);
    start.speedChanges = continueGearRotations(scene, state);
    std::cout << "Starting from time " << runTime.startDirectory().name
              << " (step " << state.index << ", " << particles.size() << " particles: "
              << particles.count(Kind::fluid) << " fluid, " << particles.count(Kind::wall)
              << " wall, " << particles.count(Kind::gear) << " gear)\n";
    const std::string& name = runTime.startDirectory().name;
    std::vector<std::string> warnings = checkTankWalls(run, scene, particles, state, name);
    checkGearBodies(particles, gearNames(scene.gears), name + "/bodyId");
    checkWallsInPlace(particles, name);
    if (state.index == 0) refuseParticlesWrappedOntoOthers(run, scene.sph.periodicity, scene.dx, particles);
    keepPeriodicDomain(run, scene.sph.periodicity, state, name);
    checkGearDensities(scene, particles, name);
    for (auto check : {checkGearParticles, checkJetParticles})
    {
        for (std::string& warning : check(run, scene, particles, state, name)) warnings.push_back(std::move(warning));
    }
    for (const std::string& warning : warnings) std::cout << "\nWarning: " << warning << "\n\n";
    for (const SpeedChange& change : start.speedChanges) std::cout << change.note << "\n";
    for (const std::string& note : continueJet(scene, state)) std::cout << note << "\n";
    return start;
}

void checkFlankStrikes(const Case& run, const Scene& scene, const ParticleSet& particles,
                       const TimeState& state, const std::vector<SpeedChange>& speedChanges, double c0)
{
    warnOfSuddenSpeedChanges(scene, speedChanges, c0);
    if (state.index == 0) refuseSuddenStartBeyondBound(run, scene, particles, c0);
}

}  // namespace gearSPH::solver
