#include "StateWrite.H"

#include "particles/FieldIO.H"

#include <cstdio>
#include <iostream>
#include <optional>

namespace gearSPH::solver
{

void writeState(const Case& run, RunTime& runTime, ParticleSet& particles,
                TimeState& state, LeapFrog& integrator, StateWrite how)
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

}  // namespace gearSPH::solver
