#pragma once
// The start time folder, read and checked against the case before the
// first step: whatever in it the dictionaries contradict is refused or
// warned of here, not found out steps later.

#include "case/Case.H"
#include "case/RunTime.H"
#include "particles/ParticleSet.H"
#include "sph/Scene.H"

#include <vector>

namespace gearSPH::solver
{

struct StartState
{
    ParticleSet particles;
    // The gears' speeds a restart changes at once (continueGearRotations).
    std::vector<SpeedChange> speedChanges;
};

// Reads the start time folder into state and the particles, checks them
// against the scene (walls, gear bodies and densities, the jet, the
// periodic domain, the writes' precision), logs what it started from and the warnings, and
// carries the gears' turns and the jet on from the state.
StartState readStart(const Case& run, Scene& scene, RunTime& runTime, TimeState& state);

// A gear's flanks striking the oil at the start, or faster at a restart,
// compress it: refused at a start from step 0 where past
// maxDensityVariation at c0, warned of at a restart (whose answer is a
// larger c0).
void checkFlankStrikes(const Case& run, const Scene& scene, const ParticleSet& particles,
                       const TimeState& state, const std::vector<SpeedChange>& speedChanges, double c0);

}  // namespace gearSPH::solver
