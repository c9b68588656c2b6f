#pragma once
// What the time loop watches each step for, as stops or warnings that say
// what to do: a fixed deltaT past the stable step, the oil compressed past
// the bounds of sphDict, and rates that are not finite.

#include "case/Case.H"
#include "case/RunTime.H"
#include "particles/ParticleSet.H"
#include "sph/LeapFrog.H"
#include "sph/Scene.H"

#include <string>

namespace gearSPH::solver
{

class StepWatch
{
public:
    // At the time loop's start: state.index is the step the run starts from.
    StepWatch(const Case& run, const Scene& scene, RunTime& runTime, LeapFrog& integrator,
              ParticleSet& particles, TimeState& state);

    // After each step, dt its size: a fixed deltaT (adjustTimeStep no) past
    // the stable step is warned of, once a run.
    void checkDeltaT(double dt);

    // After each step's outputs: past maxDensityVariation the state is
    // written and the run stops (a FatalError); more than a share of the
    // oil past warnDensityVariation is warned of, once a run.
    void checkCompression();

    // A step's rates not finite end the run with this FatalError; the
    // state is written unless this run made no step or has written that
    // time already (lastWritten, "" if none).
    [[noreturn]] void stopOnNonFiniteRates(const NonFiniteRates& e, const std::string& lastWritten);

private:
    std::string compressionPastTheBound(const std::string& when) const;
    std::string fixedStepBlame() const;
    std::string c0Hint() const;
    std::string mostCompressed() const;
    bool pastTheGuideline() const;
    std::string compressedShare() const;

    const Case& run_;
    const Scene& scene_;
    RunTime& runTime_;
    LeapFrog& integrator_;
    ParticleSet& particles_;
    TimeState& state_;
    const long indexStart_;
    // The most a fixed deltaT was past the stable step: a blow-up it
    // causes asks no larger c0.
    double fixedStepExcess_ = 0;
    bool fixedStepWarned_ = false;
    bool compressionWarned_ = false;
};

}  // namespace gearSPH::solver
