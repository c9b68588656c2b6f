// gearSPHFoam: weakly-compressible SPH of meshing gears churning oil, with
// heat conduction from the gears into the oil (model.md). Reads the case's
// dictionaries and the start time folder, advances with the leap-frog and
// writes time folders as OpenFOAM does.

#include "case/Case.H"
#include "case/RunTime.H"
#include "functionObjects/FunctionObjects.H"
#include "particles/FieldIO.H"
#include "sph/LeapFrog.H"
#include "sph/Scene.H"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace gearSPH;

namespace
{

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start)
{
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// OpenFOAM's two clocks, both from the application's start: ExecutionTime
// the process's CPU time (every thread's: what a run costs), ClockTime the
// wall time (what it takes).
class RunClocks
{
public:
    double executionTime() const { return static_cast<double>(std::clock() - cpuStart_)/CLOCKS_PER_SEC; }
    double clockTime() const { return secondsSince(wallStart_); }

private:
    std::clock_t cpuStart_ = std::clock();
    Clock::time_point wallStart_ = Clock::now();
};

std::string duration(double seconds)
{
    char text[64];
    const long s = std::lround(seconds);
    if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s/3600, (s/60)%60);
    else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s/60, s%60);
    else std::snprintf(text, sizeof text, "%lds", s);
    return text;
}

// "(40.0 %, about 6s left)": done of the work in wall seconds so far.
std::string progress(double done, double wall)
{
    char text[96];
    const double left = done > 0 ? wall*(1 - done)/done : 0;
    // An estimate past about three years says no more (and at endTime 1e300
    // its seconds would not fit the long duration rounds to).
    if (!(left < 1e8)) std::snprintf(text, sizeof text, "(%.1f %%, more than 3 years left)", 100*done);
    else std::snprintf(text, sizeof text, "(%.1f %%, about %s left)", 100*done, duration(left).c_str());
    return text;
}

// How a state is written: at a write time (heat advanced only every
// heatInterval steps brought up to the time written, older times purged as
// purgeWrite says); where a stop asked for (a signal, stopAt writeNow, a
// lowered endTime) falls between write times (heat as it stands, the
// state keeping the time it lags by: brought up to date, it would be at a
// time the run never takes it to, and a restart would not go on as the
// run would have; purged as at a write time); where a run stops on
// compression (no purge: the times before are where to go on from); where
// it stops on rates that are not finite (heat as it stands too: bringing
// it up to date would take those rates).
enum class StateWrite { regular, askedStop, compressionStop, stopAsFound };

// RunTime refused at the start to overwrite later folders unless -overwrite
// was given, so what exists by now is this run's to replace.
void writeState(const Case& run, RunTime& runTime, ParticleSet& particles,
                TimeState& state, LeapFrog& integrator, StateWrite how = StateWrite::regular)
{
    // A scheduled write's heat the time loop brought up to date already,
    // before the outputs saw it; a compression stop may fall between.
    if (how == StateWrite::compressionStop) integrator.catchUpHeat(particles, state);
    integrator.placeGears(particles);
    const std::string name = runTime.timeName(state.value);
    WriteOptions options{runTime.control().writeFormat, runTime.control().writePrecision};
    writeTimeFolder(run.dir(), name, particles, state, options, true);
    integrator.rebuildNeighboursNextStep();
    const LeapFrog::SolidIntrusion intrusion = integrator.fluidInsideSolids(particles, state.value);
    std::cout << "Writing time " << name << "    fluid inside solids " << intrusion.count;
    if (intrusion.count > 0)
    {
        std::cout << " (deepest " << intrusion.deepest/integrator.dx() << " dx into "
                  << intrusion.solid << ")";
    }
    for (const FluidReturn& r : fluidReturns(state))
    {
        std::cout << "; put back out of " << r.solids << " since t = 0: " << r.count
                  << " (deepest " << r.deepest/integrator.dx() << " dx)";
    }
    for (const FluidRemoval& r : fluidRemovals(state))
    {
        std::cout << "; " << r.reason << " since t = 0: " << r.count;
    }
    std::cout << "\n";
    if (how == StateWrite::askedStop && LeapFrog::heatLag(state) > 0)
    {
        std::printf("    heat as it stands, %.4g s behind the time written (heatInterval): the state keeps by how "
                    "much, and a restart goes on from there\n", LeapFrog::heatLag(state));
    }
    if (const std::optional<DensityExtremes> d = densityExtremes(state))
    {
        std::printf("    density at the steps since t = 0: largest max |rho/rho0 - 1| %.3g (compressed %.3g)\n",
                    d->variation, d->compression);
    }
    if (const std::optional<FluidBalance> b = fluidBalance(particles, state))
    {
        std::printf("    fluid balance: %.0f at t = 0 + %.0f inserted - %.0f removed - %.0f present = %.0f\n",
                    b->atStart, b->inserted, b->removed, b->present, b->imbalance());
    }
    if (const std::optional<AxialLeak> leak = axialLeak(state))
    {
        std::printf("    axial leak since t = 0 (out less in): %.6g kg/m", leak->mass);
        if (leak->massAtStart > 0) std::printf(" (%.3g %% of the fluid at t = 0)", 100*leak->mass/leak->massAtStart);
        std::printf(", with %.6g J/m of heat content\n", leak->heat);
    }
    if (how == StateWrite::regular || how == StateWrite::askedStop) runTime.purge(name);
}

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

// The run's set-up as the log states it: the defaults taken, the domain,
// the kernel, the continuity form, shifting, the oil, heat, and what the
// solids' pressure and the removals do.
void logSetUp(const Scene& scene, const LeapFrog& integrator, const RunTime& runTime)
{
    std::vector<std::string> defaults = runTime.control().defaultsUsed;
    defaults.insert(defaults.end(), scene.defaultsUsed.begin(), scene.defaultsUsed.end());
    if (!defaults.empty())
    {
        std::cout << "Defaults taken for entries not given:\n";
        for (const std::string& line : defaults) std::cout << "    " << line << "\n";
    }
    std::printf("Domain (%g %g) to (%g %g) m: fluid leaving it is removed and counted\n",
        integrator.domainMin()[0], integrator.domainMin()[1],
        integrator.domainMax()[0], integrator.domainMax()[1]);
    const char* kernel = kernelName(scene.sph.kernel);
    if (scene.sph.kernelGradient == KernelGradient::analytic)
    {
        std::printf("Kernel %s, h = %g dx; its gradient dW/dr as written (kernelGradient analytic)\n",
                    kernel, scene.sph.hOverDx);
    }
    else
    {
        std::printf("Kernel %s, h = %g dx; its gradient x %.4f, exact on the lattice (kernelGradient "
                    "latticeNormalised)\n", kernel, scene.sph.hOverDx, integrator.kernel().gradientFactor());
    }
    if (!scene.sph.continuityAtMidpoint)
    {
        std::cout << "Continuity at the end of each drift (continuity endOfDrift): an expansion"
                     " dt/2 |v_ab|^2 per pair\n";
    }
    if (scene.sph.particleShifting > 0)
    {
        std::printf("Particle shifting: dr = -%g h V_max dt grad C (Lind et al. 2012); at free "
                    "surfaces only along them\n",
                    scene.sph.particleShifting);
    }
    std::cout << "Oil: " << describe(scene.oil, true) << "\n";
    std::vector<const Material*> materials{&scene.oil};
    for (const Material& m : scene.gearMaterials) materials.push_back(&m);
    if (scene.wallMaterial) materials.push_back(&*scene.wallMaterial);
    std::set<std::string> doubted;  // each material once (both gears of steel)
    for (const Material* m : materials)
    {
        const std::string doubt = otherUnitsDoubt(*m, m == &scene.oil);
        if (!doubt.empty() && doubted.insert(m->name).second) std::cout << "\nWarning: " << doubt << "\n\n";
    }
    std::printf("Gravity (%g %g) m/s^2 (constant/g)%s\n", scene.g[0], scene.g[1],
                scene.tank && scene.g[1] > 0 ? ": up, towards the tank's open top" : "");
    if (scene.sph.heatTransfer)
    {
        // What heat crosses to from the oil: the gears' materials,
        // the walls by wallHeat.
        std::vector<std::string> solids;
        for (std::size_t g = 0; g < scene.gears.size(); ++g)
        {
            solids.push_back(scene.gears[g].name + " " + describe(scene.gearMaterials[g], false));
        }
        if (scene.wallMaterial) solids.push_back("walls " + describe(*scene.wallMaterial, false));
        if (scene.sph.wallHeat == WallHeat::fixedTemperature) solids.push_back("walls held at their temperature");
        std::string between;
        for (const std::string& solid : solids) between += (between.empty() ? "" : "; ") + solid;
        std::cout << "Heat transfer: " << (solids.empty() ? "within the oil (walls adiabatic)"
                                                          : "between the oil and " + between) << "\n";
    }
    if (scene.sph.heatTransfer && scene.sph.heatInterval > 1)
    {
        std::printf("Heat advanced every %d flow steps by the time since its last advance"
                    " (heatInterval)\n", scene.sph.heatInterval);
    }
    if (scene.sph.solidPressureFloor)
    {
        std::printf("Gear and wall particles' pressure floored at the ambient, %g Pa"
                    " (solidPressureFloor ambient): oil cannot pull on a solid\n",
                    scene.sph.backgroundPressure);
    }
    if (scene.sph.maxExpansion)
    {
        std::printf("Fluid expanded by more than %g (rho < %g rho0: splash clumps) is removed"
                    " and counted (maxExpansion)\n", *scene.sph.maxExpansion, 1 - *scene.sph.maxExpansion);
    }
    if (const std::string leak = integrator.axialLeakReason(); !leak.empty())
    {
        std::cout << leak << "\n";
    }
}

// Settles the fluid at rest for sphDict's settleTime of pseudo-time
// before t = 0 (call at a start from step 0), the gears still and a jet's
// column held, logging its progress: false where a signal stopped it,
// nothing written; a FatalError where the fluid does not settle.
bool settleRestingFluid(const Case& run, const Scene& scene, RunTime& runTime, LeapFrog& integrator,
                        ParticleSet& particles)
{
    if (scene.sph.settleTime <= 0) return true;
    bool settle = false;
    for (std::size_t i = 0; i < particles.size() && !settle; ++i) settle = atRest(particles, i);
    if (!settle)
    {
        std::cout << "No fluid at rest to settle (all of it moves at t = 0): settleTime "
                  << scene.sph.settleTime << " s in sphDict has nothing to do\n";
        return true;
    }
    std::cout << "Settling the resting fluid for " << scene.sph.settleTime
              << " s of pseudo-time before t = 0 ..." << std::endl;
    const std::size_t fluidBefore = particles.count(Kind::fluid);
    const auto settleStart = Clock::now();
    double lastSettleReport = 0;
    bool stopped = false;
    // Oil at rest under gravity is compressed by 7 g H/c0^2, and by
    // twice that at most as it settles from rho0 (hydrostaticStart
    // no): never to twice its density. Past that, or where a step
    // takes a density to zero or below (NonFiniteRates), the
    // numerics blow it apart, and settling crawled on for ever, its
    // step collapsing.
    constexpr double blownApart = 1;  // rho/rho0 - 1
    double stepStart = 0;  // the last step's pseudo-time at its start
    long steps = 0;
    std::string unsettled;  // why settling was stopped ("" if it was not)
    try
    {
        steps = integrator.settle(particles, [&](long taken, double s)
        {
            if (runTime.stopSignalledBeforeTheLoop())
            {
                stopped = true;
                return false;
            }
            // (The compression is the step's start's.)
            if (integrator.diagnostics().maxCompression > blownApart)
            {
                unsettled = "max rho/rho0 - 1 = " + str(integrator.diagnostics().maxCompression, 3)
                    + " at pseudo-time " + str(stepStart, 4) + " s, past " + str(blownApart)
                    + " (twice the oil's density), which oil at rest never reaches";
                return false;
            }
            stepStart = s;
            const double wall = secondsSince(settleStart);
            if (wall - lastSettleReport < 2.0) return true;
            lastSettleReport = wall;
            const double done = std::min(1.0, s/scene.sph.settleTime);
            std::printf("Settling: %.4g of %g s of pseudo-time %s, %ld steps, max |rho/rho0 - 1| = %.3g\n",
                        s, scene.sph.settleTime, progress(done, wall).c_str(), taken,
                        integrator.diagnostics().maxDensityVariation);
            std::fflush(stdout);
            return true;
        });
    }
    catch (const NonFiniteRates& e)
    {
        unsettled = e.message() + " (pseudo-time " + str(stepStart, 4) + " s)";
    }
    const std::string untouched = "nothing written, the start folder " + runTime.startDirectory().name
        + " is as it was";
    if (stopped)
    {
        std::cout << "\nEnd: " << runTime.stopReason() << ", while settling (" << steps << " steps): "
                  << untouched << "\n";
        return false;
    }
    if (!unsettled.empty())
    {
        throw FatalError("the resting fluid does not settle (settleTime " + str(scene.sph.settleTime)
            + " s): " + unsettled + "; " + untouched,
            Dictionary::read(run.system("sphDict")).where("settleTime"),
            "settling runs the time loop's numerics on oil at rest, gears still: look at "
            "densityDiffusion (delta, about 0.1), artificialViscosity (alpha, about 0.01) and maxCo "
            "in system/sphDict, and c0 (" + integrator.c0Reason() + "); settleTime 0 skips settling");
    }
    std::cout << "Settled the resting fluid for " << scene.sph.settleTime
              << " s of pseudo-time before t = 0 (settleTime in sphDict): " << steps
              << " steps, max |rho/rho0 - 1| = "
              << integrator.diagnostics().maxDensityVariation;
    const std::size_t lost = fluidBefore - particles.count(Kind::fluid);
    if (lost > 0) std::cout << "; " << lost << " fluid particles removed while settling";
    std::cout << std::endl;
    return true;
}

// Where the time loop's steps' time went: the parts of a step, the first
// step apart (its cold sort and first touch of every buffer; a settling
// before the loop took that step, and is given on its own), and what heat
// cost. loopStart: the timings when the time loop began.
void logStepTimings(const LeapFrog& integrator, const StepTimings& loopStart)
{
    const StepTimings time = integrator.timings().since(loopStart);
    const auto printShares = [](const StepTimings& t)
    {
        std::printf("neighbours %.1f %%, solids %.1f %%, rates %.1f %%, update %.1f %% of %.3f s\n",
            100*t.neighbours/t.total(), 100*t.solids/t.total(), 100*t.rates/t.total(),
            100*t.update/t.total(), t.total());
    };
    const bool settled = loopStart.total() > 0;
    if (!(time.total() > 0))
    {
        if (settled) std::printf("Step time: the settling took %.3f s; the time loop took no step\n", loopStart.total());
        return;
    }
    if (settled) std::printf("Step time (the time loop's; the settling before it took %.3f s): ", loopStart.total());
    else std::printf("Step time: ");
    printShares(time);
    StepTimings counted = time;
    if (!settled)
    {
        const StepTimings& first = integrator.firstStepTimings();
        const StepTimings after = time.since(first);
        if (after.total() > 0)
        {
            std::printf("  the first step %.3g s (a sort from the order read and the first touch "
                "of every buffer); the steps after it: ", first.total());
            printShares(after);
            counted = after;
        }
    }
    const bool firstLeftOut = counted.total() < time.total();
    if (const std::optional<double> estimate = counted.heat())
    {
        const double heat = std::max(0.0, *estimate);
        std::printf("  heat: %.1f %% of that, %.3f s (%ld of the %ld steps%s advanced it, %.2f ms "
            "each against %.2f ms a flow step, the sort left out)\n",
            100*heat/counted.total(), heat, counted.heatSteps,
            counted.heatSteps + counted.flowSteps, firstLeftOut ? " after the first" : "",
            1e3*counted.heatStepSeconds/counted.heatSteps,
            1e3*counted.flowStepSeconds/counted.flowSteps);
    }
    else if (counted.heatSteps > 0)
    {
        std::printf("  heat: in the shares above (every step advanced it: no flow step to set against)\n");
    }
}

}  // namespace

int main(int argc, char* argv[])
{
    const RunClocks clocks;
    int stoppedBy = 0;  // the signal the run stopped on, its state written
    const int status = runGuarded([&]
    {
        ApplicationInfo info{"gearSPHFoam",
            "Weakly-compressible SPH solver for meshing gears in oil, with heat transfer"};
        info.extra.add_options()
            ("overwrite", "replace time folders later than the start time")
            ("noFunctionObjects", "do not execute controlDict's functions (as OpenFOAM's)");
        const auto run = Case::fromCommandLine(argc, argv, std::move(info));
        if (!run) return 0;
        const bool overwrite = run->options().count("overwrite") > 0;

        Scene scene = Scene::read(*run);
        RunTime runTime(*run, ControlDict::read(run->dir()), overwrite, std::cout);
        TimeState state;
        ParticleSet particles = readTimeFolder(runTime.startDirectory().path, &state);
        requireStateOfItsTime(runTime.startDirectory(), state);
        runTime.holdPositions(particles.largestCoordinate(), scene.dx);
        const std::vector<SpeedChange> speedChanges = continueGearRotations(scene, state);
        std::cout << "Starting from time " << runTime.startDirectory().name
                  << " (step " << state.index << ", " << particles.size() << " particles: "
                  << particles.count(Kind::fluid) << " fluid, " << particles.count(Kind::wall)
                  << " wall, " << particles.count(Kind::gear) << " gear)\n";
        const std::string start = runTime.startDirectory().name;
        std::vector<std::string> warnings = checkTankWalls(*run, scene, particles, state, start);
        checkGearBodies(particles, gearNames(scene.gears), start + "/bodyId");
        checkWallsInPlace(particles, start);
        if (state.index == 0) refuseParticlesWrappedOntoOthers(*run, scene.sph.periodicity, scene.dx, particles);
        keepPeriodicDomain(*run, scene.sph.periodicity, state, start);
        checkGearDensities(scene, particles, start);
        for (auto check : {checkGearParticles, checkJetParticles})
        {
            for (std::string& warning : check(*run, scene, particles, state, start)) warnings.push_back(std::move(warning));
        }
        for (const std::string& warning : warnings) std::cout << "\nWarning: " << warning << "\n\n";
        for (const SpeedChange& change : speedChanges) std::cout << change.note << "\n";
        for (const std::string& note : continueJet(scene, state)) std::cout << note << "\n";

        LeapFrog integrator(scene, particles, state);
        std::cout << integrator.c0Reason() << "\n";
        if (!integrator.c0Shortfall().empty()) std::cout << "\nWarning: " << integrator.c0Shortfall() << "\n\n";
        if (!integrator.kernelGradientChange().empty())
        {
            std::cout << "\nWarning: " << integrator.kernelGradientChange() << "\n\n";
        }
        warnOfSuddenSpeedChanges(scene, speedChanges, integrator.c0());
        if (state.index == 0) refuseSuddenStartBeyondBound(*run, scene, particles, integrator.c0());
        logSetUp(scene, integrator, runTime);
        // Read before the settling, whose steps they take no part in: a
        // mistake in them is told at once, not after it.
        ControlDict outputs = runTime.control();
        if (run->options().count("noFunctionObjects") && outputs.functions)
        {
            outputs.functions.reset();
            std::cout << "Run-time outputs (controlDict's functions) not executed: -noFunctionObjects\n";
        }
        FunctionObjects functions(*run, outputs, scene, runTime.startDirectory().name, integrator);
        for (const std::string& note : functions.earlierRowsNotes(*run, state.value))
        {
            std::cout << "Note: " << note << "\n";
        }
        if (state.index == 0 && scene.sph.hydrostaticStart)
        {
            if (const std::size_t set = integrator.initialiseHydrostatic(particles))
            {
                std::cout << "Resting fluid set to the hydrostatic density (hydrostaticStart yes): " << set
                          << " particles\n";
            }
        }
        integrator.prepare(particles, state);
        if (state.index == 0 && !settleRestingFluid(*run, scene, runTime, integrator, particles))
        {
            stoppedBy = runTime.stopSignal();
            return 0;
        }
        // The fluid balance of the log counts from the fluid at t = 0.
        if (state.index == 0) recordFluidAtStart(particles, state);
#ifdef _OPENMP
        std::cout << "Threads " << omp_get_max_threads() << "\n";
#endif

        const auto wallStart = Clock::now();
        double lastReport = 0;  // the time loop's seconds at the last progress report
        const double tStart = state.value;
        const long indexStart = state.index;
        std::string lastWritten;  // by this run
        const StepTimings loopStart = integrator.timings();  // the settling's, if any
        const long buildsStart = loopStart.neighbourBuilds;
        double particleSteps = 0;
        // Outside the steps: the time folders, the run-time outputs and,
        // for a write, heat brought up to date (heatInterval).
        double writeSeconds = 0, functionSeconds = 0, catchUpSeconds = 0;
        long writes = 0;
        auto timed = [](double& seconds, auto&& work)
        {
            const auto from = Clock::now();
            work();
            seconds += secondsSince(from);
        };
        // The compression is the step's start's (the time step is chosen
        // there); `when` says which step that was.
        auto compressionPastTheBound = [&](const std::string& when)
        {
            return "max rho/rho0 - 1 = " + str(integrator.diagnostics().maxCompression) + " at the start of "
                + when + " exceeds maxDensityVariation " + str(scene.sph.maxDensityVariation) + " ("
                + integrator.c0Reason() + ")";
        };
        // The most a fixed deltaT (adjustTimeStep no) was past the stable
        // step: a blow-up it causes asks no larger c0.
        double fixedStepExcess = 0;
        constexpr double pastStable = 1 + 1e-9;  // the fixed step's warning's threshold too
        auto fixedStepBlame = [&]() -> std::string
        {
            if (fixedStepExcess <= pastStable) return "";
            char text[256];
            std::snprintf(text, sizeof text, "first the time step: the fixed deltaT %.4g (adjustTimeStep no) was "
                          "up to %.3g times the stable step, which alone can blow the oil apart: set "
                          "adjustTimeStep yes or a smaller deltaT in system/controlDict",
                          runTime.control().deltaT, fixedStepExcess);
            return text;
        };
        auto c0Hint = [&]
        {
            const std::string hint = "give that c0 in system/sphDict (c0, not c0Factor: a restart "
                "keeps the c0 that c0Factor chose at t = 0) and run again from a write before the stop";
            const std::string blame = fixedStepBlame();
            return blame.empty() ? hint : blame + "; if it still stops, " + hint;
        };
        auto mostCompressed = [&]
        {
            return integrator.describeMostCompressed(particles, "maxDensityVariation",
                                                     scene.sph.maxDensityVariation);
        };
        auto stopIfTooCompressed = [&]
        {
            if (integrator.diagnostics().maxCompression <= scene.sph.maxDensityVariation) return;
            writeState(*run, runTime, particles, state, integrator, StateWrite::compressionStop);
            throw FatalError(compressionPastTheBound("the step to t = " + runTime.timeName(state.value) + " s")
                + "; in the state written, " + mostCompressed(), {}, c0Hint() + "; the state at the stop, written to "
                + runTime.timeName(state.value) + " to be looked at, is at or near the bound already: "
                "remove it, or startFrom latestTime takes it");
        };
        // Once a run, past model.md's guideline for the bulk of the oil:
        // the run goes on, but the user should know that c0 is low for
        // the flow.
        auto pastTheGuideline = [&]
        {
            const StepDiagnostics& d = integrator.diagnostics();
            return d.compressedPastWarning > SphParameters::warnedFluidFraction*d.fluid;
        };
        auto compressedShare = [&]
        {
            const StepDiagnostics& d = integrator.diagnostics();
            char text[200];
            std::snprintf(text, sizeof text, "%zu of the %zu fluid particles (%.4g %%, more than %.3g %%) "
                          "were compressed past warnDensityVariation %.3g", d.compressedPastWarning, d.fluid,
                          100.0*d.compressedPastWarning/d.fluid, 100*SphParameters::warnedFluidFraction,
                          scene.sph.warnDensityVariation);
            return std::string(text);
        };
        bool compressionWarned = false;
        auto warnIfCompressed = [&]
        {
            if (compressionWarned || !pastTheGuideline()) return;
            compressionWarned = true;
            std::printf("\nWarning: at the start of the step to t = %s s, %s (model.md's guideline: "
                        "the density within about 1 %%; the run stops past maxDensityVariation %.3g), "
                        "the most by %.3g; after that step, %s (that c0 is what the most compressed "
                        "particle asks; the share past the bound falls with any larger c0 in "
                        "system/sphDict; now %s); this is said once a run\n\n",
                        runTime.timeName(state.value).c_str(), compressedShare().c_str(),
                        scene.sph.maxDensityVariation,
                        integrator.diagnostics().maxCompression,
                        integrator.describeMostCompressed(particles, "warnDensityVariation",
                                                          scene.sph.warnDensityVariation).c_str(),
                        integrator.c0Reason().c_str());
        };
        bool fixedStepWarned = false;  // once a run: a fixed deltaT past the limits
        std::cout << "\nStarting time loop\n" << std::endl;
        while (runTime.running())
        {
            double dt = 0;
            // What caps the step before the solver's limits: controlDict's
            // maxDeltaT, or landing on endTime or a write time.
            const char* cap = "maxDeltaT limit";
            // Every heat update that may meet rates that are not finite is
            // in here: the step's, the catch-up of a write step's and that
            // of the write at a compression stop.
            try
            {
                const double runCap = runTime.maxDeltaT(state.value), outputCap = functions.maxDeltaT(state.value);
                const double maxDeltaT = std::min(runCap, outputCap);
                const ControlDict& control = runTime.control();
                if (maxDeltaT < (control.adjustTimeStep ? control.maxDeltaT : control.deltaT))
                {
                    cap = maxDeltaT == control.endTime - state.value ? "to land on endTime"
                        : maxDeltaT == runCap ? "to land on a write time" : "to land on an output's write time";
                }
                dt = integrator.step(particles, state, maxDeltaT,
                                     runTime.control().adjustTimeStep, runTime.control().deltaT);
                const StepDiagnostics& limits = integrator.diagnostics();
                if (!runTime.control().adjustTimeStep)
                {
                    fixedStepExcess = std::max(fixedStepExcess, dt/limits.stableDeltaT);
                }
                if (!runTime.control().adjustTimeStep && !fixedStepWarned
                    && dt > limits.stableDeltaT*pastStable)
                {
                    fixedStepWarned = true;
                    std::printf("\nWarning: deltaT %.4g (adjustTimeStep no) is past the step the %s "
                                "limit allows, %.4g, at t = %.6g: the run may blow up; set "
                                "adjustTimeStep yes (sphDict's limits then choose each step) or a "
                                "smaller deltaT in system/controlDict\n\n",
                                dt, limits.limitingStep, limits.stableDeltaT, state.value);
                }
                runTime.stepDone(state.value, state.index,
                                 runTime.stopPending() && integrator.restartRepeatsFrom(particles, state.value));
                // The outputs of a write step see the temperatures written:
                // a scheduled write's brought up to date, a stop's as they
                // stand (StateWrite::askedStop).
                if (runTime.writeTime() && runTime.scheduledWrite())
                {
                    timed(catchUpSeconds, [&] { integrator.catchUpHeat(particles, state); });
                }
                particleSteps += particles.size();
                timed(functionSeconds, [&] { functions.execute(state, particles, integrator); });
                stopIfTooCompressed();
                warnIfCompressed();
            }
            catch (const NonFiniteRates& e)
            {
                // The particles are as the failing pass found them, every
                // field finite: written, unless this run has written this
                // time already or made no step (the start's folder then
                // holds the state before any settling).
                const std::string name = runTime.timeName(state.value);
                std::string found;
                bool wrote = false;
                if (state.index == indexStart)
                {
                    found = "no step was made from the start time " + name;
                }
                else if (name == lastWritten)
                {
                    found = "the state it stopped in is time " + name + ", written before (particle "
                            "numbers here are this step's, after its sort)";
                }
                else
                {
                    writeState(*run, runTime, particles, state, integrator, StateWrite::stopAsFound);
                    wrote = true;
                    found = "the state it stopped in (every field finite, heat not brought up to date) "
                            "was written to " + name;
                }
                std::string hint = e.hint();
                if (integrator.diagnostics().maxCompression > scene.sph.maxDensityVariation)
                {
                    // Met by a compression stop's write, or by a step that
                    // began compressed past the bound.
                    found += "; and the oil was compressed past the bound: " + compressionPastTheBound("that step");
                    if (wrote) found += "; in the state written, " + mostCompressed();
                    hint += "; for the compression, " + c0Hint();
                }
                else
                {
                    if (pastTheGuideline()) found += "; at that step's start " + compressedShare();
                    if (!fixedStepBlame().empty()) hint += "; " + fixedStepBlame();
                }
                throw FatalError(e.message() + "; " + found, e.where(), hint);
            }
            const StepDiagnostics& d = integrator.diagnostics();
            const double wall = secondsSince(wallStart);
            if (runTime.writeTime() || !runTime.running() || wall - lastReport >= 2.0)
            {
                lastReport = wall;
                // endTime as it stands (controlDict may have been edited).
                const double tEnd = runTime.control().endTime;
                const double done = (state.value - tStart)/std::max(1e-300, tEnd - tStart);
                // The last step's line has no time left to estimate.
                char ends[64];
                std::snprintf(ends, sizeof ends, "(%.1f %%, the run ends here)", 100*std::min(done, 1.0));
                std::printf("Time = %s  %s\n", runTime.timeName(state.value).c_str(),
                            runTime.running() ? progress(done, wall).c_str() : ends);
                char limit[96];
                if (runTime.control().adjustTimeStep)
                {
                    if (std::string(d.limitingStep) == "maxDeltaT") std::snprintf(limit, sizeof limit, "%s", cap);
                    else std::snprintf(limit, sizeof limit, "%s limit", d.limitingStep);
                }
                else std::snprintf(limit, sizeof limit, "fixed; the %s limit %.4g", d.limitingStep, d.stableDeltaT);
                // d.fluid is the step's start's (the compression counts' base).
                std::printf("deltaT = %.4g (%s)  particles %zu (fluid %zu, +%zu -%zu this step)\n",
                    dt, limit, particles.size(), d.fluid + d.insertedThisStep - d.removedThisStep,
                    d.insertedThisStep, d.removedThisStep);
                std::printf("max |U| = %.4g m/s  max |rho/rho0 - 1| = %.3g (compressed %.3g)  "
                    "%.3g particle-steps/s\n", d.maxSpeed, d.maxDensityVariation,
                    d.maxCompression, particleSteps/std::max(wall, 1e-9));
                std::printf("ExecutionTime = %.2f s  ClockTime = %.0f s\n\n", clocks.executionTime(),
                            clocks.clockTime());
                std::fflush(stdout);
            }
            if (runTime.writeTime())
            {
                const StateWrite how = runTime.scheduledWrite() ? StateWrite::regular : StateWrite::askedStop;
                timed(writeSeconds, [&] { writeState(*run, runTime, particles, state, integrator, how); });
                ++writes;
                lastWritten = runTime.timeName(state.value);
            }
        }
        const StepTimings& time = integrator.timings();
        logStepTimings(integrator, loopStart);
        std::printf("Output: %ld time folder%s written in %.3f s, run-time outputs %.3f s, heat "
            "brought up to date for the writes %.3f s\n", writes, writes == 1 ? "" : "s",
            writeSeconds, functionSeconds, catchUpSeconds);
        std::printf("Neighbours sorted anew %ld times in %ld steps (kept while no particle "
            "moved half the skin, and sorted after each write, insertion or removal)\n",
            time.neighbourBuilds - buildsStart, state.index - indexStart);
        // The time loop's wall time is what the speed tables set against
        // the error (tutorials/validation/speedVsError).
        std::printf("Run time: the time loop %.2f s; in all, ClockTime %.2f s and ExecutionTime "
            "%.2f s (CPU, every thread's)\n",
            secondsSince(wallStart), clocks.clockTime(),
            clocks.executionTime());
        stoppedBy = runTime.stopSignal();
        const int late = stoppedBy ? 0 : RunTime::signalSinceTheLastStep();
        std::cout << "End: " << runTime.stopReason() << " at time "
                  << runTime.timeName(state.value) << " (step " << state.index << ")"
                  << (late ? std::string("; ") + (late == SIGINT ? "SIGINT" : "SIGTERM")
                             + " received after the last step: the run is whole, and ends by it" : "")
                  << "\n";
        if (late) stoppedBy = late;
        return 0;
    });
    // Stopped by a signal, the run ends by it once everything is written and
    // closed, as a program that handles Ctrl-C should: a shell takes an exit
    // 0 for a job that went on to its end, and would run the next command of
    // a loop or `&&` the user meant to stop; a batch system sees the job cut
    // short. (etc/RunFunctions keeps the log, whichever way it ends.)
    if (stoppedBy != 0)
    {
        std::cout.flush();
        std::fflush(nullptr);
        std::signal(stoppedBy, SIG_DFL);
        std::raise(stoppedBy);
        return 128 + stoppedBy;  // the shell's code for it, should the signal be blocked
    }
    return status;
}
