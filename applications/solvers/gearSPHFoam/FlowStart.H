#pragma once
// The oil brought to the time loop's start.

#include "case/Case.H"
#include "case/RunTime.H"
#include "particles/ParticleSet.H"
#include "sph/LeapFrog.H"
#include "sph/Scene.H"

namespace gearSPH::solver
{

// Starting from step 0: the resting oil set to its hydrostatic density
// (hydrostaticStart) and settled for settleTime of pseudo-time, the gears
// still and a jet's column held, and the fluid at t = 0 recorded for the
// log's balance; at any start, the integrator prepared. False where a
// signal stopped the settling (nothing written); a FatalError where the
// oil does not settle.
bool startFlow(const Case& run, const Scene& scene, RunTime& runTime, LeapFrog& integrator,
               ParticleSet& particles, TimeState& state);

}  // namespace gearSPH::solver
