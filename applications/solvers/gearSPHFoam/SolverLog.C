#include "SolverLog.H"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <set>
#include <vector>

namespace gearSPH::solver
{

double secondsSince(Clock::time_point start)
{
    return std::chrono::duration<double>(Clock::now() - start).count();
}

namespace
{

std::string duration(double seconds)
{
    char text[64];
    const long s = std::lround(seconds);
    if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s/3600, (s/60)%60);
    else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s/60, s%60);
    else std::snprintf(text, sizeof text, "%lds", s);
    return text;
}

}  // namespace

std::string percentAndTimeLeft(double done, double wall)
{
    char text[96];
    const double left = done > 0 ? wall*(1 - done)/done : 0;
    // An estimate past about three years says no more (and at endTime 1e300
    // its seconds would not fit the long duration rounds to).
    if (!(left < 1e8)) std::snprintf(text, sizeof text, "(%.1f %%, more than 3 years left)", 100*done);
    else std::snprintf(text, sizeof text, "(%.1f %%, about %s left)", 100*done, duration(left).c_str());
    return text;
}

void logIntegrator(const LeapFrog& integrator)
{
    std::cout << integrator.c0Reason() << "\n";
    if (!integrator.c0Shortfall().empty()) std::cout << "\nWarning: " << integrator.c0Shortfall() << "\n\n";
    if (!integrator.kernelGradientChange().empty())
    {
        std::cout << "\nWarning: " << integrator.kernelGradientChange() << "\n\n";
    }
}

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

ProgressLog::ProgressLog(const RunTime& runTime, const TimeState& state, const RunClocks& clocks)
    : runTime_(runTime), state_(state), clocks_(clocks), tStart_(state.value)
{}

void ProgressLog::stepDone(double dt, const StepCap& cap, const StepDiagnostics& d, std::size_t particles)
{
    particleSteps_ += particles;
    const double wall = loopSeconds();
    if (!runTime_.writeTime() && runTime_.running() && wall - lastReport_ < 2.0) return;
    lastReport_ = wall;
    // endTime as it stands (controlDict may have been edited).
    const double tEnd = runTime_.control().endTime;
    const double done = (state_.value - tStart_)/std::max(1e-300, tEnd - tStart_);
    // The last step's line has no time left to estimate.
    char ends[64];
    std::snprintf(ends, sizeof ends, "(%.1f %%, the run ends here)", 100*std::min(done, 1.0));
    std::printf("Time = %s  %s\n", runTime_.timeName(state_.value).c_str(),
                runTime_.running() ? percentAndTimeLeft(done, wall).c_str() : ends);
    char limit[96];
    if (runTime_.control().adjustTimeStep)
    {
        if (std::string(d.limitingStep) == "maxDeltaT") std::snprintf(limit, sizeof limit, "%s", cap.reason);
        else std::snprintf(limit, sizeof limit, "%s limit", d.limitingStep);
    }
    else std::snprintf(limit, sizeof limit, "fixed; the %s limit %.4g", d.limitingStep, d.stableDeltaT);
    // d.fluid is the step's start's (the compression counts' base).
    std::printf("deltaT = %.4g (%s)  particles %zu (fluid %zu, +%zu -%zu this step)\n",
        dt, limit, particles, d.fluid + d.insertedThisStep - d.removedThisStep,
        d.insertedThisStep, d.removedThisStep);
    std::printf("max |U| = %.4g m/s  max |rho/rho0 - 1| = %.3g (compressed %.3g)  "
        "%.3g particle-steps/s\n", d.maxSpeed, d.maxDensityVariation,
        d.maxCompression, particleSteps_/std::max(wall, 1e-9));
    std::printf("ExecutionTime = %.2f s  ClockTime = %.0f s\n\n", clocks_.executionTime(),
                clocks_.clockTime());
    std::fflush(stdout);
}

namespace
{

// Where the time loop's steps' time went: the parts of a step, the first
// step apart (its cold sort and first touch of every buffer; a settling
// before the loop took that step, and is given on its own), and what heat
// cost.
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

void logRunCosts(const LeapFrog& integrator, const StepTimings& loopStart, const OutputCosts& costs,
                 const ProgressLog& progress, const RunClocks& clocks)
{
    // Each of the loop's steps is a heat step or a flow step.
    const StepTimings loop = integrator.timings().since(loopStart);
    logStepTimings(integrator, loopStart);
    std::printf("Output: %ld time folder%s written in %.3f s, run-time outputs %.3f s, heat "
        "brought up to date for the writes %.3f s\n", costs.writes, costs.writes == 1 ? "" : "s",
        costs.writeSeconds, costs.functionSeconds, costs.catchUpSeconds);
    std::printf("Neighbours sorted anew %ld times in %ld steps (kept while no particle "
        "moved half the skin, and sorted after each write, insertion or removal)\n",
        loop.neighbourBuilds, loop.heatSteps + loop.flowSteps);
    // The time loop's wall time is what the speed tables set against
    // the error (tutorials/validation/speedVsError).
    std::printf("Run time: the time loop %.2f s; in all, ClockTime %.2f s and ExecutionTime "
        "%.2f s (CPU, every thread's)\n", progress.loopSeconds(), clocks.clockTime(), clocks.executionTime());
}

void logEnd(const RunTime& runTime, const TimeState& state, int lateSignal)
{
    std::cout << "End: " << runTime.stopReason() << " at time "
              << runTime.timeName(state.value) << " (step " << state.index << ")"
              << (lateSignal ? std::string("; ") + (lateSignal == SIGINT ? "SIGINT" : "SIGTERM")
                             + " received after the last step: the run is whole, and ends by it" : "")
              << "\n";
}

}  // namespace gearSPH::solver
