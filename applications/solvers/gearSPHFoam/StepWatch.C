#include "StepWatch.H"

#include "StateWrite.H"

#include <algorithm>
#include <cstdio>

namespace gearSPH::solver
{

namespace
{

constexpr double pastStable = 1 + 1e-9;  // the fixed step's warning's threshold too

}  // namespace

StepWatch::StepWatch(const Case& run, const Scene& scene, RunTime& runTime, LeapFrog& integrator,
                     ParticleSet& particles, TimeState& state)
    : run_(run), scene_(scene), runTime_(runTime), integrator_(integrator), particles_(particles),
      state_(state), indexStart_(state.index)
{}

void StepWatch::checkDeltaT(double dt)
{
    if (runTime_.control().adjustTimeStep) return;
    const StepDiagnostics& limits = integrator_.diagnostics();
    fixedStepExcess_ = std::max(fixedStepExcess_, dt/limits.stableDeltaT);
    if (fixedStepWarned_ || !(dt > limits.stableDeltaT*pastStable)) return;
    fixedStepWarned_ = true;
    std::printf("\nWarning: deltaT %.4g (adjustTimeStep no) is past the step the %s "
                "limit allows, %.4g, at t = %.6g: the run may blow up; set "
                "adjustTimeStep yes (sphDict's limits then choose each step) or a "
                "smaller deltaT in system/controlDict\n\n",
                dt, limits.limitingStep, limits.stableDeltaT, state_.value);
}

// The compression is the step's start's (the time step is chosen there);
// `when` says which step that was.
std::string StepWatch::compressionPastTheBound(const std::string& when) const
{
    return "max rho/rho0 - 1 = " + str(integrator_.diagnostics().maxCompression) + " at the start of "
        + when + " exceeds maxDensityVariation " + str(scene_.sph.maxDensityVariation) + " ("
        + integrator_.c0Reason() + ")";
}

std::string StepWatch::fixedStepBlame() const
{
    if (fixedStepExcess_ <= pastStable) return "";
    char text[256];
    std::snprintf(text, sizeof text, "first the time step: the fixed deltaT %.4g (adjustTimeStep no) was "
                  "up to %.3g times the stable step, which alone can blow the oil apart: set "
                  "adjustTimeStep yes or a smaller deltaT in system/controlDict",
                  runTime_.control().deltaT, fixedStepExcess_);
    return text;
}

std::string StepWatch::c0Hint() const
{
    const std::string hint = "give that c0 in system/sphDict (c0, not c0Factor: a restart "
        "keeps the c0 that c0Factor chose at t = 0) and run again from a write before the stop";
    const std::string blame = fixedStepBlame();
    return blame.empty() ? hint : blame + "; if it still stops, " + hint;
}

std::string StepWatch::mostCompressed() const
{
    return integrator_.describeMostCompressed(particles_, "maxDensityVariation", scene_.sph.maxDensityVariation);
}

// Past model.md's guideline for the bulk of the oil: the run goes on, but
// the user should know that c0 is low for the flow.
bool StepWatch::pastTheGuideline() const
{
    const StepDiagnostics& d = integrator_.diagnostics();
    return d.compressedPastWarning > SphParameters::warnedFluidFraction*d.fluid;
}

std::string StepWatch::compressedShare() const
{
    const StepDiagnostics& d = integrator_.diagnostics();
    char text[200];
    std::snprintf(text, sizeof text, "%zu of the %zu fluid particles (%.4g %%, more than %.3g %%) "
                  "were compressed past warnDensityVariation %.3g", d.compressedPastWarning, d.fluid,
                  100.0*d.compressedPastWarning/d.fluid, 100*SphParameters::warnedFluidFraction,
                  scene_.sph.warnDensityVariation);
    return text;
}

void StepWatch::checkCompression()
{
    if (integrator_.diagnostics().maxCompression > scene_.sph.maxDensityVariation)
    {
        writeState(run_, runTime_, particles_, state_, integrator_, StateWrite::compressionStop);
        throw FatalError(compressionPastTheBound("the step to t = " + runTime_.timeName(state_.value) + " s")
            + "; in the state written, " + mostCompressed(), {}, c0Hint() + "; the state at the stop, written to "
            + runTime_.timeName(state_.value) + " to be looked at, is at or near the bound already: "
            "remove it, or startFrom latestTime takes it");
    }
    if (compressionWarned_ || !pastTheGuideline()) return;
    compressionWarned_ = true;
    std::printf("\nWarning: at the start of the step to t = %s s, %s (model.md's guideline: "
                "the density within about 1 %%; the run stops past maxDensityVariation %.3g), "
                "the most by %.3g; after that step, %s (that c0 is what the most compressed "
                "particle asks; the share past the bound falls with any larger c0 in "
                "system/sphDict; now %s); this is said once a run\n\n",
                runTime_.timeName(state_.value).c_str(), compressedShare().c_str(),
                scene_.sph.maxDensityVariation,
                integrator_.diagnostics().maxCompression,
                integrator_.describeMostCompressed(particles_, "warnDensityVariation",
                                                   scene_.sph.warnDensityVariation).c_str(),
                integrator_.c0Reason().c_str());
}

void StepWatch::stopOnNonFiniteRates(const NonFiniteRates& e, const std::string& lastWritten)
{
    // The particles are as the failing pass found them, every field
    // finite: written, unless this run has written this time already or
    // made no step (the start's folder then holds the state before any
    // settling).
    const std::string name = runTime_.timeName(state_.value);
    std::string found;
    bool wrote = false;
    if (state_.index == indexStart_)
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
        writeState(run_, runTime_, particles_, state_, integrator_, StateWrite::stopAsFound);
        wrote = true;
        found = "the state it stopped in (every field finite, heat not brought up to date) "
                "was written to " + name;
    }
    std::string hint = e.hint();
    if (integrator_.diagnostics().maxCompression > scene_.sph.maxDensityVariation)
    {
        // Met by a compression stop's write, or by a step that began
        // compressed past the bound.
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

}  // namespace gearSPH::solver
