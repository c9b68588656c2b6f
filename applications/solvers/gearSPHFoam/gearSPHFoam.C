// gearSPHFoam: weakly-compressible SPH of meshing gears churning oil, with
// heat conduction from the gears into the oil (model.md). Reads the case's
// dictionaries and the start time folder, advances with the leap-frog and
// writes time folders as OpenFOAM does.

#include "FlowStart.H"
#include "SolverLog.H"
#include "StartChecks.H"
#include "StateWrite.H"
#include "StepWatch.H"

#include "case/Case.H"
#include "case/RunTime.H"
#include "functionObjects/FunctionObjects.H"
#include "sph/LeapFrog.H"
#include "sph/Scene.H"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace gearSPH;
using namespace gearSPH::solver;

namespace
{

// controlDict's functions, unless -noFunctionObjects: read before the
// settling, whose steps they take no part in, so that a mistake in them is
// told at once, not after it.
FunctionObjects readFunctionObjects(const Case& run, const RunTime& runTime, const Scene& scene,
                                    LeapFrog& integrator, double start)
{
    const std::optional<Dictionary>& given = runTime.control().functions;
    const bool skipped = run.options().count("noFunctionObjects") > 0;
    if (skipped && given) std::cout << "Run-time outputs (controlDict's functions) not executed: -noFunctionObjects\n";
    FunctionObjects functions(run, given && !skipped ? &*given : nullptr, runTime, scene, integrator);
    for (const std::string& note : functions.earlierRowsNotes(run, start)) std::cout << "Note: " << note << "\n";
    return functions;
}

// The largest step from t that passes neither endTime nor a write time of
// the time folders or of the outputs (nor controlDict's maxDeltaT), and
// which of them caps it.
StepCap capStep(const RunTime& runTime, const FunctionObjects& functions, double t)
{
    const double runCap = runTime.maxDeltaT(t), outputCap = functions.maxDeltaT(t);
    const double maxDeltaT = std::min(runCap, outputCap);
    const ControlDict& control = runTime.control();
    if (!(maxDeltaT < (control.adjustTimeStep ? control.maxDeltaT : control.deltaT)))
    {
        return {maxDeltaT, "maxDeltaT limit"};
    }
    return {maxDeltaT, maxDeltaT == control.endTime - t ? "to land on endTime"
                     : maxDeltaT == runCap ? "to land on a write time" : "to land on an output's write time"};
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

        Scene scene = Scene::read(*run);
        RunTime runTime(*run, ControlDict::read(run->dir()), run->options().count("overwrite") > 0, std::cout);
        TimeState state;
        StartState start = readStart(*run, scene, runTime, state);
        ParticleSet& particles = start.particles;

        LeapFrog integrator(scene, particles, state);
        logIntegrator(integrator);
        checkFlankStrikes(*run, scene, particles, state, start.speedChanges, integrator.c0());
        logSetUp(scene, integrator, runTime);
        FunctionObjects functions = readFunctionObjects(*run, runTime, scene, integrator, state.value);
        if (!startFlow(*run, scene, runTime, integrator, particles, state))
        {
            stoppedBy = runTime.stopSignal();
            return 0;
        }
#ifdef _OPENMP
        std::cout << "Threads " << omp_get_max_threads() << "\n";
#endif

        const StepTimings loopStart = integrator.timings();  // the settling's, if any
        StepWatch watch(*run, scene, runTime, integrator, particles, state);
        ProgressLog progress(runTime, state, clocks);
        OutputCosts costs;
        std::string lastWritten;  // by this run
        std::cout << "\nStarting time loop\n" << std::endl;
        while (runTime.running())
        {
            const StepCap cap = capStep(runTime, functions, state.value);
            double dt = 0;
            // Every heat update that may meet rates that are not finite is
            // in here: the step's, the catch-up of a write step's and that
            // of the write at a compression stop.
            try
            {
                dt = integrator.step(particles, state, cap.maxDeltaT,
                                     runTime.control().adjustTimeStep, runTime.control().deltaT);
                watch.checkDeltaT(dt);
                runTime.stepDone(state.value, state.index,
                                 runTime.stopPending() && integrator.restartRepeatsFrom(particles, state.value));
                // The outputs of a write step see the temperatures written:
                // a scheduled write's brought up to date, a stop's as they
                // stand (StateWrite::askedStop).
                if (runTime.writeTime() && runTime.scheduledWrite())
                {
                    OutputCosts::timed(costs.catchUpSeconds, [&] { integrator.catchUpHeat(particles, state); });
                }
                OutputCosts::timed(costs.functionSeconds, [&] { functions.execute(state, particles, integrator); });
                watch.checkCompression();
            }
            catch (const NonFiniteRates& e)
            {
                watch.stopOnNonFiniteRates(e, lastWritten);
            }
            progress.stepDone(dt, cap, integrator.diagnostics(), particles.size());
            if (runTime.writeTime())
            {
                const StateWrite how = runTime.scheduledWrite() ? StateWrite::regular : StateWrite::askedStop;
                OutputCosts::timed(costs.writeSeconds,
                                   [&] { writeState(*run, runTime, particles, state, integrator, how); });
                ++costs.writes;
                lastWritten = runTime.timeName(state.value);
            }
        }
        logRunCosts(integrator, loopStart, costs, progress, clocks);
        stoppedBy = runTime.stopSignal();
        const int late = stoppedBy ? 0 : RunTime::signalSinceTheLastStep();
        logEnd(runTime, state, late);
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
