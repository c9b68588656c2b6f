#pragma once
// particleGen's log: what it read (with the defaults taken), the gears'
// data, the regions and the jet as laid, and the particles by kind.

#include "ParticleGenInputs.H"
#include "ParticleLaying.H"

#include "case/Case.H"

namespace gearSPH::particleGen
{

void logParticleGen(const Case& run, const ParticleGenInputs& in, const ParticleLaying& laid);

}  // namespace gearSPH::particleGen
