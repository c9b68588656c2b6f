#pragma once
// What gearSPHFoam's log tells besides the errors: the run's set-up, the
// time loop's progress with the time left, and at the end where the time
// went. OpenFOAM's two clocks are the log's too.

#include "case/RunTime.H"
#include "sph/LeapFrog.H"
#include "sph/Scene.H"

#include <chrono>
#include <ctime>
#include <string>

namespace gearSPH::solver
{

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start);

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

// "(40.0 %, about 6s left)": done of the work in wall seconds so far.
std::string percentAndTimeLeft(double done, double wall);

// What the integrator chose c0 by, and what it warns of in its choices.
void logIntegrator(const LeapFrog& integrator);

// The run's set-up as the log states it: the defaults taken, the domain,
// the kernel, the continuity form, shifting, the oil, heat, and what the
// solids' pressure and the removals do.
void logSetUp(const Scene& scene, const LeapFrog& integrator, const RunTime& runTime);

// What caps a step before the solver's limits: controlDict's maxDeltaT,
// or landing on endTime, a write time or an output's write time.
struct StepCap
{
    double maxDeltaT;
    const char* reason;
};

// The time loop's report, OpenFOAM's "Time = ..." block with the time
// left: at every write, at the end and every 2 s of wall time between.
class ProgressLog
{
public:
    ProgressLog(const RunTime& runTime, const TimeState& state, const RunClocks& clocks);
    // After each step (dt its size, cap what capped it).
    void stepDone(double dt, const StepCap& cap, const StepDiagnostics& d, std::size_t particles);
    // The time loop's wall time so far.
    double loopSeconds() const { return secondsSince(wallStart_); }

private:
    const RunTime& runTime_;
    const TimeState& state_;
    const RunClocks& clocks_;
    const Clock::time_point wallStart_ = Clock::now();
    const double tStart_;
    double lastReport_ = 0;  // the time loop's seconds at the last report
    double particleSteps_ = 0;
};

// The time loop's time outside the steps: the time folders, the run-time
// outputs and, for a write, heat brought up to date (heatInterval).
struct OutputCosts
{
    double writeSeconds = 0, functionSeconds = 0, catchUpSeconds = 0;
    long writes = 0;

    template<class Work>
    static void timed(double& seconds, Work&& work)
    {
        const auto from = Clock::now();
        work();
        seconds += secondsSince(from);
    }
};

// Where the time loop's time went: the parts of its steps, the outputs
// and the sorts, and both clocks. loopStart: the integrator's timings when
// the time loop began (the settling's, if any).
void logRunCosts(const LeapFrog& integrator, const StepTimings& loopStart, const OutputCosts& costs,
                 const ProgressLog& progress, const RunClocks& clocks);

// The log's last line: why the run ended, and a signal that came after
// its last step (lateSignal, 0 if none).
void logEnd(const RunTime& runTime, const TimeState& state, int lateSignal);

}  // namespace gearSPH::solver
