#pragma once
// Writing the run's state to a time folder, with the log's line of what
// the state holds (fluid inside solids, returns, removals, the balance).

#include "case/Case.H"
#include "case/RunTime.H"
#include "particles/ParticleSet.H"
#include "sph/LeapFrog.H"

namespace gearSPH::solver
{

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
                TimeState& state, LeapFrog& integrator, StateWrite how = StateWrite::regular);

}  // namespace gearSPH::solver
