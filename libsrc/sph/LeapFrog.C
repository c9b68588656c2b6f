// LeapFrog: setting up (c0, the domain, the hydrostatic start), the step
// in its order (LeapFrog.H), its time step and the check of its rates, heat
// advanced every heatInterval steps, settling, and what the step records
// for the log (the tallies of fluid put back out of solids, the density's
// extremes, the most compressed particle). The passes the step calls are in
// LeapFrogNeighbours.C, LeapFrogSolids.C, LeapFrogRates.C and
// LeapFrogInflowOutflow.C.

#include "sph/LeapFrog.H"
#include "sph/LeapFrogInternal.H"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

namespace gearSPH
{

using namespace leapFrogInternal;

namespace
{

// The pool's surface the axial leak leaks against (along -g).
const char* const poolSurfaceKey = "axialLeak.poolSurface";
// The largest fluid acceleration of the last step, for the force limit.
const char* const maxAccelerationKey = "maxAcceleration";
// Time since heat was last advanced (sphDict heatInterval > 1).
const char* const heatElapsedKey = "heat.elapsed";
// The speed of sound the run took at t = 0 (keptSoundSpeed), and the
// c0Factor that chose it (none where sphDict gave c0).
const char* const soundSpeedKey = "c0";
const char* const soundSpeedFactorKey = "c0Factor";
// The domain taken at t = 0 where sphDict gives none.
const char* const domainMinXKey = "domainMinX";
const char* const domainMinYKey = "domainMinY";
const char* const domainMaxXKey = "domainMaxX";
const char* const domainMaxYKey = "domainMaxY";

// Fluid put back out of the gears since t = 0, and the deepest it had gone.
const char* const returnedKey = "returnedFromGears";
const char* const deepestReturnKey = "deepestReturnFromGears";
const char* const wallReturnedKey = "returnedFromWalls";
const char* const deepestWallReturnKey = "deepestReturnFromWalls";
// The fluid's largest density variation and compression since t = 0.
const char* const largestVariationKey = "density.largestVariation";
const char* const largestCompressionKey = "density.largestCompression";

// The Verlet lists' skin: a tenth of the support (the full pool's 252 steps
// from 0.3 s, three runs each: 0.05 3.4-4.1 s, 0.1 3.1-3.9 s, 0.15 3.2-3.8
// s, 0.2 3.2-3.9 s, 0.3 3.2-3.7 s; benchmarks/steps.md), less where a
// periodic length would then hold fewer than the three reaches the cell
// list needs (no skin at all, sorted every step, at worst).
double verletSkin(const Scene& scene, double support)
{
    double skin = 0.1*support;
    for (int d = 0; d < 2; ++d)
    {
        if (scene.sph.periodicity.periodic[d])
            skin = std::min(skin, scene.sph.periodicity.length()[d]/3.01 - support);
    }
    return std::max(skin, 0.0);
}

}  // namespace

LeapFrog::LeapFrog(const Scene& scene, const ParticleSet& particles, TimeState& state)
:
    scene_(scene),
    kernel_(scene.sph.kernel, scene.h(), scene.dx, scene.sph.kernelGradient),
    skin_(verletSkin(scene, kernel_.support())),
    eos_{scene.oil.rho, 0, scene.sph.backgroundPressure},
    cells_(kernel_.support() + skin_, scene.sph.periodicity),
    strainRateViscosity_(scene.sph.viscousForm == ViscousForm::strainRate && scene.oil.mu > 0),
    // x0 knows no periodic images: a periodic scene keeps the cell search.
    gearPairLists_(scene.sph.heatTransfer && !scene.gears.empty() && !scene.sph.periodicity.any()),
    // Not where every gear particle's position is read: in a periodic box,
    // or where heat conducts within a gear by the cell search.
    lagRigidOnly_(!scene.gears.empty() && !scene.sph.periodicity.any()
                  && (!scene.sph.heatTransfer || gearPairLists_))
{
    // c0 and the default domain come from the start configuration and are
    // kept in the time state, so that a restart uses exactly the same.
    chooseSoundSpeed(particles, state);
    noteKernelGradientChange(state);
    // Since t = 0 or not at all: a state written before they were kept
    // knows nothing of the steps up to it.
    densityExtremesKept_ = state.index == 0 || state.extra.count(largestVariationKey) > 0;
    chooseHeatStep(state);
    measureGears(particles);
    startAxialLeak(particles, state);
    chooseDomain(particles, state);
}

void LeapFrog::chooseSoundSpeed(const ParticleSet& particles, TimeState& state)
{
    const std::optional<double> kept = keptSoundSpeed(state);
    if (kept && !scene_.sph.c0)
    {
        eos_.c0 = *kept;
        std::ostringstream why;
        why << "c0 = " << eos_.c0 << " m/s (chosen from the scene at the start of the run, "
               "kept on restart)";
        // An edited c0Factor would otherwise seem taken.
        const std::optional<double> factor = state.find(soundSpeedFactorKey);
        if (factor && *factor != scene_.sph.c0Factor)
        {
            why << "; system/sphDict's c0Factor is " << scene_.sph.c0Factor << " now, " << *factor
                << " then: a restart keeps c0, so that it goes on as the run would have; to change it, give "
                   "c0 in sphDict";
        }
        c0Reason_ = why.str();
        // The speeds a run may change between restarts, the free fall left
        // out (the oil's height moves as it runs).
        const SoundSpeed now = soundSpeed(scene_, particles, false);
        if (now.c0 > eos_.c0*(1 + 1e-9))
        {
            std::ostringstream text;
            text << "the kept c0 = " << eos_.c0 << " m/s is less than what the scene's speeds now ask for, "
                 << "the free fall left out: " << now.reason << "; the oil may compress past the bound: give c0 "
                 << now.c0 << " (or more) in system/sphDict to go on at a c0 that covers them";
            c0Shortfall_ = text.str();
        }
    }
    else
    {
        const SoundSpeed c = soundSpeed(scene_, particles);
        eos_.c0 = c.c0;
        c0Reason_ = c.reason;
        state.entry(soundSpeedKey) = c.c0;
        if (scene_.sph.c0) state.extra.erase(soundSpeedFactorKey);  // no factor chose it
        else state.entry(soundSpeedFactorKey) = scene_.sph.c0Factor;
    }
}

void LeapFrog::chooseHeatStep(TimeState& state)
{
    if (!scene_.sph.heatTransfer)
    {
        // Heat left to advance by a run with heat transfer, restarted without.
        state.extra.erase(heatElapsedKey);
    }
    else
    {
        // Heat advances by heatInterval flow steps at once; each material's
        // stable step, rho Cp h^2/kappa, is fixed for the run.
        const double heatNumber = scene_.sph.maxHeatNumber/scene_.sph.heatInterval;
        const double h = kernel_.h();
        auto stable = [&](const Material& m) { return heatNumber*m.rho*m.Cp*h*h/m.kappa; };
        conductionDeltaT_ = stable(scene_.oil);
        for (const Material& m : scene_.gearMaterials) conductionDeltaT_ = std::min(conductionDeltaT_, stable(m));
        if (scene_.wallMaterial) conductionDeltaT_ = std::min(conductionDeltaT_, stable(*scene_.wallMaterial));
    }
}

void LeapFrog::measureGears(const ParticleSet& particles)
{
    gearLoads_.resize(scene_.gears.size());
    gearPoses_.resize(scene_.gears.size());
    gearRadius_.assign(scene_.gears.size(), 0);
    angleAtSort_.assign(scene_.gears.size(), 0);
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] != Kind::gear) continue;
        double& radius = gearRadius_[particles.body[i]];
        radius = std::max(radius, (particles.x0[i] - scene_.gears[particles.body[i]].centre).norm());
    }
    for (const Gear& gear : scene_.gears) gearSolids_.emplace_back(gear, 4*scene_.dx);
}

void LeapFrog::startAxialLeak(const ParticleSet& particles, TimeState& state)
{
    axialLeak_ = std::count_if(scene_.gears.begin(), scene_.gears.end(),
                               [](const Gear& g) { return g.faceWidth.has_value(); }) >= 2;
    if (axialLeak_ && state.index == 0)
    {
        // The log's axial leak line from the start, 0 until oil leaks; the
        // surface the outside pressure is measured from is the start's
        // (none without a pool), so that a restart leaks as the run would.
        state.entry(leakedMassKey) = 0;
        state.entry(leakedHeatKey) = 0;
        poolSurface_ = restingSurface(particles);
        if (poolSurface_) state.entry(poolSurfaceKey) = *poolSurface_;
    }
    else if (axialLeak_)
    {
        if (!state.extra.count(leakedMassKey))
        {
            throw FatalError("the time state at t = " + str(state.value) + " s was written by a run without the axial leak (no two gears had a "
                             "faceWidth in system/gearDict), so it holds neither what has leaked "
                             "nor the pool surface the leak needs",
                             {}, "start from 0 with faceWidth, or restart without it");
        }
        poolSurface_ = state.find(poolSurfaceKey);
    }
}

void LeapFrog::chooseDomain(const ParticleSet& particles, TimeState& state)
{
    if (scene_.sph.domainMin)
    {
        domainMin_ = *scene_.sph.domainMin;
        domainMax_ = *scene_.sph.domainMax;
    }
    else if (state.extra.count(domainMinXKey))
    {
        domainMin_ = Vector2(state.entry(domainMinXKey), state.entry(domainMinYKey));
        domainMax_ = Vector2(state.entry(domainMaxXKey), state.entry(domainMaxYKey));
    }
    else
    {
        // No domain given: the particles' bounding box, 20 % larger each way.
        domainMin_ = domainMax_ = particles.size() ? particles.x[0] : Vector2::Zero();
        for (const Vector2& x : particles.x)
        {
            domainMin_ = domainMin_.cwiseMin(x);
            domainMax_ = domainMax_.cwiseMax(x);
        }
        const Vector2 margin = 0.2*(domainMax_ - domainMin_);
        domainMin_ -= margin;
        domainMax_ += margin;
        state.entry(domainMinXKey) = domainMin_[0];
        state.entry(domainMinYKey) = domainMin_[1];
        state.entry(domainMaxXKey) = domainMax_[0];
        state.entry(domainMaxYKey) = domainMax_[1];
    }
    const Vector2 margin = Vector2::Constant(kernel_.support());
    cells_.limitTo(domainMin_ - margin, domainMax_ + margin);
}

void LeapFrog::noteKernelGradientChange(TimeState& state)
{
    // 1 latticeNormalised, 0 analytic. A state without it was written by a
    // gearSPH older than kernelGradient, which took the analytic gradient.
    static constexpr const char* key = "kernelGradient.latticeNormalised";
    const KernelGradient now = scene_.sph.kernelGradient;
    const std::optional<double> taken = state.find(key);
    const KernelGradient was = taken.value_or(0) != 0 ? KernelGradient::latticeNormalised : KernelGradient::analytic;
    if (!state.atStart() && was != now)
    {
        const double sum = Kernel::squareLatticeGradientSum(scene_.sph.kernel, scene_.sph.hOverDx);
        const bool normalised = now == KernelGradient::latticeNormalised;
        char change[128];
        std::snprintf(change, sizeof change, "%.2f %% %s (the analytic gradient's lattice sum %.4f at hOverDx %g)",
                      std::abs(1/sum - 1)*100, normalised == (sum < 1) ? "stronger" : "weaker", sum,
                      scene_.sph.hOverDx);
        std::ostringstream text;
        text << "system/sphDict's kernelGradient is " << kernelGradientName(now) << ", but the run up to this "
             << "restart took " << kernelGradientName(was)
             << (!taken ? " (written by a gearSPH older than kernelGradient)" : "")
             << ": from here on pressure forces, viscous stress and heat flux are " << change
             << ", and the oil settles to the new balance; set kernelGradient " << kernelGradientName(was)
             << " in system/sphDict to go on as the run went";
        kernelGradientChange_ = text.str();
    }
    state.entry(key) = now == KernelGradient::latticeNormalised;
}

const Vector2& LeapFrog::domainMin() const { return domainMin_; }

const Vector2& LeapFrog::domainMax() const { return domainMax_; }

// One free surface for all resting fluid: fluid under a gear is connected
// to the pool around it, so a column-by-column surface would leave it
// without its pressure.
std::optional<double> LeapFrog::restingSurface(const ParticleSet& particles) const
{
    const auto [up, g] = scene_.vertical();
    if (g == 0) return std::nullopt;
    std::optional<double> surface;
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (!atRest(particles, i)) continue;
        const double top = particles.x[i].dot(up) + 0.5*scene_.dx;
        if (!surface || top > *surface) surface = top;
    }
    return surface;
}

double LeapFrog::hydrostaticPressure(const Vector2& x, double surface) const
{
    const auto [up, g] = scene_.vertical();
    const double depth = surface - x.dot(up);
    return eos_.background + eos_.rho0*g*std::max(depth, 0.0);
}

std::size_t LeapFrog::initialiseHydrostatic(ParticleSet& particles) const
{
    const std::optional<double> surface = restingSurface(particles);
    if (!surface) return 0;
    std::size_t set = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (!atRest(particles, i)) continue;
        particles.rho[i] = eos_.density(hydrostaticPressure(particles.x[i], *surface));
        ++set;
    }
    return set;
}

void LeapFrog::prepare(ParticleSet& particles, const TimeState& state)
{
    moveSolids(particles, state.value, GearSet::all);
    if (scene_.sph.periodicity.any())
    {
        for (std::size_t i = 0; i < particles.size(); ++i)
        {
            scene_.sph.periodicity.wrap(particles.x[i]);
            // A wall stands where it was laid (x0, as a start checks it):
            // laid beyond a periodic side, it is laid where it wraps to.
            if (particles.kind[i] == Kind::wall) particles.x0[i] = particles.x[i];
        }
    }
}

bool LeapFrog::restartRepeatsFrom(const ParticleSet& particles, double t) const
{
    return neighboursOutdated(particles, t);
}

double LeapFrog::chooseDeltaT(const ParticleSet& particles, double maxDeltaT,
                              double previousMaxAcceleration)
{
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    double vMax2 = 0, rhoVariation = 0, compression = 0;
    std::size_t pastWarning = 0;
    const double warning = scene_.sph.warnDensityVariation;
    #pragma omp parallel for schedule(static) reduction(max: vMax2, rhoVariation, compression) \
                                               reduction(+: pastWarning)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t i = fluid[k];
        vMax2 = std::max(vMax2, particles.v[i].squaredNorm());
        const double variation = particles.rho[i]/eos_.rho0 - 1;
        rhoVariation = std::max(rhoVariation, std::abs(variation));
        compression = std::max(compression, variation);
        pastWarning += variation > warning;
    }
    diagnostics_.maxSpeed = std::sqrt(vMax2);
    diagnostics_.maxDensityVariation = rhoVariation;
    diagnostics_.maxCompression = compression;
    diagnostics_.compressedPastWarning = pastWarning;
    diagnostics_.fluid = fluid.size();

    const double h = kernel_.h();
    double dt = maxDeltaT;
    diagnostics_.limitingStep = "maxDeltaT";
    auto limit = [&](double candidate, const char* name)
    {
        if (candidate < dt) { dt = candidate; diagnostics_.limitingStep = name; }
    };
    limit(scene_.sph.maxCo*h/(eos_.c0 + diagnostics_.maxSpeed), "acoustic");
    if (scene_.oil.mu > 0)
    {
        limit(scene_.sph.maxViscousNumber*h*h*scene_.oil.rho/scene_.oil.mu, "viscous");
    }
    // The force limit takes the largest acceleration of the previous step:
    // this step's is known only after its density update.
    if (previousMaxAcceleration > 0)
    {
        limit(scene_.sph.maxForceNumber*std::sqrt(h/previousMaxAcceleration), "force");
    }
    limit(conductionDeltaT_, "conduction");
    return dt;
}

double LeapFrog::checkRates(const ParticleSet& particles)
{
    // The fluid's rates, and in a heat step the temperature rates of the
    // solids that conduct (the gears, and the walls with wallHeat
    // conducting): a solid's density and velocity are set, not integrated,
    // and computeRates computes its temperature rate in heat steps alone.
    // From the sort's lists: a test of every particle's kind, in the jet
    // mostly solids, took a twentieth of its steps (perf).
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    const bool wallsConduct = scene_.sph.wallHeat == WallHeat::conducting;
    const std::vector<std::uint32_t>& solids = wallsConduct ? solidIndex_ : gearIndex_;
    const std::size_t fluidCount = fluid.size();
    const double heatDt = heatDeltaT_;  // 0 but in a heat step
    const std::size_t count = fluidCount + (heatDt > 0 ? solids.size() : 0);
    // What the rates lead to is physical too: a density, or a temperature
    // after this step's heat, that is not positive is no state to go on
    // from, nor one to write (a time folder's reader refuses it). Outside
    // heat steps no temperature changes, and none is read. A solid's
    // density and velocity are set, so only its temperature is tested.
    struct Verdict
    {
        bool finite, densityPositive, temperaturePositive;
        bool admissible() const { return finite && densityPositive && temperaturePositive; }
    };
    auto verdict = [&](std::size_t i, bool isFluid)
    {
        const bool finite = std::isfinite(fields_.dTdt[i])
            && (!isFluid || (std::isfinite(fields_.dvdt[i].squaredNorm()) && std::isfinite(particles.rho[i])));
        return Verdict{finite, !isFluid || particles.rho[i] > 0,
                       heatDt == 0 || particles.T[i] + heatDt*fields_.dTdt[i] > 0};
    };
    double aMax2 = 0;
    bool admissible = true;
    #pragma omp parallel for schedule(static) reduction(max: aMax2) reduction(&&: admissible)
    for (std::size_t k = 0; k < count; ++k)
    {
        const bool isFluid = k < fluidCount;
        const std::size_t i = isFluid ? fluid[k] : solids[k - fluidCount];
        admissible = admissible && verdict(i, isFluid).admissible();
        if (isFluid) aMax2 = std::max(aMax2, fields_.dvdt[i].squaredNorm());
    }
    if (admissible) return std::sqrt(aMax2);
    // The particle that is not, for the message: the same verdict, by kind.
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        const bool isFluid = particles.kind[i] == Kind::fluid;
        if (!isFluid && !(heatDt > 0 && (particles.kind[i] == Kind::gear || wallsConduct))) continue;
        const Verdict v = verdict(i, isFluid);
        if (v.admissible()) continue;
        std::ostringstream what;
        what << "the " << (!v.finite ? "rates" : v.densityPositive ? "temperature" : "density")
             << " of " << kindName(particles.kind[i]) << " particle " << i << " at (" << particles.x[i][0]
             << ", " << particles.x[i][1] << ") ";
        if (!v.finite) what << "are not finite";
        else if (!v.densityPositive) what << "falls to " << particles.rho[i] << " kg/m^3";
        else what << "falls to " << particles.T[i] + heatDt*fields_.dTdt[i] << " K in a heat step of " << heatDt
                  << " s";
        what << " at t = " << time_ << " s";
        throw NonFiniteRates(what.str(), {}, "the scene is unstable: reduce maxCo or "
            "deltaT (for heat, maxHeatNumber or heatInterval), raise c0, or refine dx where particles are squeezed");
    }
    throw FatalError("gearSPH bug: a step's rates failed their check, but no particle's did when looked at one by one",
                     {}, "please report it, with the case");
}

double LeapFrog::step(ParticleSet& particles, TimeState& state, double maxDeltaT,
                      bool adjustTimeStep, double fixedDeltaT)
{
    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::time_point a, Clock::time_point b)
    { return std::chrono::duration<double>(b - a).count(); };
    const auto t0 = Clock::now();
    time_ = state.value;
    updateNeighbours(particles);
    const auto t1 = Clock::now();
    const double dt = chooseStep(particles, state, maxDeltaT, adjustTimeStep, fixedDeltaT);
    const bool settling = !settling_.empty();
    keepDensityExtremes(state, settling);

    // Symplectic Euler (the paper's leap-frog with rho, v and T half a step
    // from x): density first, then velocity from the new pressure, then
    // positions from the new velocity. Updating rho and v from the same
    // old state instead would amplify every sound wave a little each step.
    StepSoFar soFar{state.find(heatElapsedKey), 0};
    heatDeltaT_ = heatDeltaT(state, dt, settling);
    computeDensityRates(particles, state.deltaT0);
    advanceDensities(particles, dt, settling);
    soFar.leaking = axialLeak_ && !settling ? leakAxially(particles, dt) : 0;
    const auto t2 = Clock::now();
    extrapolateToSolids(particles, time_);
    if (strainRateViscosity_) computeVorticity(particles);
    const auto t3 = Clock::now();
    const double maxAcceleration = computeCheckedRates(particles, state, dt, settling, soFar);
    const auto t4 = Clock::now();
    timings_.neighbours += seconds(t0, t1);
    timings_.rates += seconds(t1, t2) + seconds(t3, t4);
    timings_.solids += seconds(t2, t3);

    const double heatDt = heatDeltaT_;
    const bool heat = heatDt > 0;
    // The fluid's largest speed, not each particle's: stagnation points,
    // where particles clump, would get no shift (Sun et al. 2017).
    const double shiftingAhVdt = scene_.sph.particleShifting*kernel_.h()*diagnostics_.maxSpeed*dt;
    if (heat) advanceTemperatures(particles, heatDt);
    driftFluid(particles, dt, shiftingAhVdt, settling);
    if (!settling) finishFlowStep(particles, state, dt, maxAcceleration, shiftingAhVdt > 0);
    removeEscaped(particles, state);
    const auto t5 = Clock::now();
    timings_.update += seconds(t4, t5);
    if (heat)
    {
        ++timings_.heatSteps;
        timings_.heatStepSeconds += seconds(t1, t5);
    }
    else if (!settling)  // settling does other work than a flow step
    {
        ++timings_.flowSteps;
        timings_.flowStepSeconds += seconds(t1, t5);
    }
    if (!firstStepDone_) firstStepTimings_ = timings_;
    firstStepDone_ = true;
    state.index += 1;
    state.deltaT0 = dt;
    return dt;
}

double LeapFrog::chooseStep(const ParticleSet& particles, const TimeState& state, double maxDeltaT,
                            bool adjustTimeStep, double fixedDeltaT)
{
    const double unlimited = std::numeric_limits<double>::infinity();
    const double stable = chooseDeltaT(particles, adjustTimeStep ? maxDeltaT : unlimited,
                                       state.find(maxAccelerationKey).value_or(0));
    diagnostics_.stableDeltaT = stable;
    return adjustTimeStep ? stable : std::min(fixedDeltaT, maxDeltaT);
}

void LeapFrog::keepDensityExtremes(TimeState& state, bool settling) const
{
    if (settling || !densityExtremesKept_) return;
    double& variation = state.entry(largestVariationKey);
    double& compression = state.entry(largestCompressionKey);
    variation = std::max(variation, diagnostics_.maxDensityVariation);
    compression = std::max(compression, diagnostics_.maxCompression);
}

void LeapFrog::advanceDensities(ParticleSet& particles, double dt, bool settling)
{
    rhoAtStepStart_.resize(particles.size());
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    #pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t i = fluid[k];
        rhoAtStepStart_[i] = particles.rho[i];
        // Moving fluid waits for t = 0 while the rest settles.
        if (!settling || settling_[i]) particles.rho[i] += dt*fields_.drhodt[i];
        particles.p[i] = eos_.pressure(particles.rho[i]);
    }
}

double LeapFrog::computeCheckedRates(ParticleSet& particles, TimeState& state, double dt, bool settling,
                                     const StepSoFar& soFar)
{
    // The outputs read the loads after the step, at its index then.
    const long index = state.index + 1;
    stepStart_ = time_;
    auto due = [&](const std::vector<LoadsDue>& requests)
    {
        return !settling && std::any_of(requests.begin(), requests.end(),
                                        [&](const LoadsDue& d) { return d(index, time_, dt); });
    };
    gearLoadsDue_ = due(gearLoadRequests_);
    wallLoadDue_ = due(wallLoadRequests_);
    // Sums that a failing step leaves behind are no step's.
    if (gearLoadsDue_) gearLoadsIndex_ = -1;
    if (wallLoadDue_) wallLoadIndex_ = -1;
    computeRates(particles);
    double maxAcceleration = 0;  // the fluid's, this step's
    try
    {
        maxAcceleration = checkRates(particles);
    }
    catch (const NonFiniteRates&)
    {
        // What a step whose rates are not finite puts back: the fluid's
        // density and pressure, a leak's masses and heat's clock.
        for (const std::size_t i : fluidParticles(particles))
        {
            particles.rho[i] = rhoAtStepStart_[i];
            particles.p[i] = eos_.pressure(particles.rho[i]);
            if (soFar.leaking > 0 && leakedDensity_[i] != 0) particles.mass[i] = massBeforeLeak_[i];
        }
        if (!soFar.heatElapsed) state.extra.erase(heatElapsedKey);
        else state.extra[heatElapsedKey] = *soFar.heatElapsed;
        throw;
    }
    state.entry(maxAccelerationKey) = maxAcceleration;
    publishSolidPressures(particles);
    if (gearLoadsDue_) gearLoadsIndex_ = index;
    if (wallLoadDue_) wallLoadIndex_ = index;
    if (soFar.leaking > 0)
    {
        countLeak(state, particles, scene_.oil.Cp, [&](std::size_t i)
        {
            return leakedDensity_[i] == 0 ? 0.0 : massBeforeLeak_[i] - particles.mass[i];
        });
    }
    return maxAcceleration;
}

void LeapFrog::driftFluid(ParticleSet& particles, double dt, double shiftingAhVdt, bool settling)
{
    const Jet* jet = scene_.jet && !settling ? &*scene_.jet : nullptr;
    const double inletLength = jet ? jet->inletRows*scene_.dx : 0;
    const Periodicity& periodic = scene_.sph.periodicity;
    // sum_b V_b r_ab . grad W_ab is 2 inside 2D fluid and about 1 at its
    // surface; 1.5 is the usual threshold between (Lind et al. 2012).
    constexpr double freeSurfaceDivergence = 1.5;
    // On the strips' threads (forEachFluidByStrip): each thread moves the
    // particles whose rates it summed, still in its cache (the strips'
    // waits, which only the pair passes need, cost it little).
    forEachFluidByStrip(particles, [&](std::size_t i)
    {
        if (settling && !settling_[i]) return;
        const Vector2 s = jet ? Vector2(particles.x[i] - jet->inlet) : Vector2::Zero();
        const double along = jet ? s.dot(jet->direction) : -1;
        if (settling)
        {
            particles.v[i] = (particles.v[i] + dt*fields_.dvdt[i])*settleDecay_;
        }
        else if (along >= 0 && along < inletLength
                 && std::abs(s.dot(perpendicular(jet->direction))) <= 0.5*jet->width)
        {
            // The inlet zone moves at the jet velocity (model.md §6) and
            // keeps the jet's temperature.
            particles.v[i] = jet->speed*jet->direction;
            particles.rho[i] = eos_.rho0;
            particles.p[i] = eos_.pressure(eos_.rho0);
            particles.T[i] = jet->temperature;
        }
        else
        {
            particles.v[i] += dt*fields_.dvdt[i];
            // A shifted particle takes the velocity of where it lands (to
            // first order, Lind et al. 2012): Taylor-Green's decay rate
            // error at 40 x 40 is 4.7 % with this, 5.1 % without.
            if (shiftingAhVdt > 0)
            {
                Vector2 shift = -shiftingAhVdt*fields_.concentrationGradient[i];
                if (fields_.positionDivergence[i] < freeSurfaceDivergence)
                    shift = alongFreeSurface(shift, fields_.kernelGradientSum[i]);
                particles.x[i] += shift;
                particles.v[i] += fields_.velocityGradient[i].transpose()*shift;
            }
        }
        particles.x[i] += dt*particles.v[i];
        if (periodic.any()) periodic.wrap(particles.x[i]);
    });
}

void LeapFrog::finishFlowStep(ParticleSet& particles, TimeState& state, double dt, double maxAcceleration,
                              bool shifted)
{
    const Jet* jet = scene_.jet ? &*scene_.jet : nullptr;
    moveSolids(particles, time_ + dt, GearSet::moved);
    // The farthest the fluid can have drifted, from its largest speed at
    // the step's start and its largest acceleration; with shifting, which
    // moves it besides, no bound (every fluid particle is tested).
    const double speed = std::max(diagnostics_.maxSpeed + dt*maxAcceleration,
                                  jet ? jet->speed : 0.0);  // the inlet zone's
    const double drift = shifted ? std::numeric_limits<double>::infinity() : speed*dt;
    returnFluidFromGears(particles, time_ + dt, drift);
    returnFluidFromTankWalls(particles, dt);
    auto tally = [&state](std::size_t count, double depth, const char* countKey,
                          const char* deepestKey)
    {
        if (count == 0) return;
        state.entry(countKey) += count;
        double& deepest = state.entry(deepestKey);
        deepest = std::max(deepest, depth);
    };
    tally(diagnostics_.returnedThisStep, diagnostics_.deepestReturn, returnedKey, deepestReturnKey);
    tally(diagnostics_.wallReturnedThisStep, diagnostics_.deepestWallReturn, wallReturnedKey,
          deepestWallReturnKey);
    feedJet(particles, state, dt);
    state.value = time_ + dt;
    state.deltaT = dt;
}

void LeapFrog::advanceTemperatures(ParticleSet& particles, double heatDt) const
{
    const bool wallsConduct = scene_.sph.wallHeat == WallHeat::conducting;
    const std::size_t n = particles.size();
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
    {
        const Kind kind = particles.kind[i];
        if (kind != Kind::wall || wallsConduct) particles.T[i] += heatDt*fields_.dTdt[i];
    }
}

std::optional<double> LeapFrog::keptSoundSpeed(const TimeState& state)
{
    return state.find(soundSpeedKey);
}

double LeapFrog::heatLag(const TimeState& state)
{
    return state.find(heatElapsedKey).value_or(0);
}

void LeapFrog::catchUpHeat(ParticleSet& particles, TimeState& state)
{
    const auto elapsed = state.extra.find(heatElapsedKey);
    if (elapsed == state.extra.end() || elapsed->second == 0) return;
    time_ = state.value;
    updateNeighbours(particles);
    extrapolateToSolids(particles, time_);
    heatDeltaT_ = elapsed->second;
    elapsed->second = 0;
    // The outputs report the step's loads, not this pass's at the moved
    // positions.
    gearLoadsDue_ = wallLoadDue_ = false;
    computeRates(particles);
    try
    {
        checkRates(particles);
    }
    catch (const NonFiniteRates&)
    {
        elapsed->second = heatDeltaT_;  // nothing advanced: the state as it was
        throw;
    }
    publishSolidPressures(particles);
    advanceTemperatures(particles, heatDeltaT_);
}

double LeapFrog::heatDeltaT(TimeState& state, double dt, bool settling) const
{
    if (!scene_.sph.heatTransfer || settling) return 0;
    // At every interval, 1 too: what heat lagged by at a restart from a run
    // at another interval goes in at the next heat step (once, under twice
    // the stable step).
    const int interval = scene_.sph.heatInterval;
    double& elapsed = state.entry(heatElapsedKey);
    elapsed += dt;
    if ((state.index + 1) % interval != 0) return 0;
    const double heatDt = elapsed;
    elapsed = 0;
    return heatDt;
}

long LeapFrog::settle(ParticleSet& particles, const std::function<bool(long, double)>& goOn)
{
    const double settleTime = scene_.sph.settleTime;
    if (settleTime <= 0) return 0;
    settling_.assign(particles.size(), 0);
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        settling_[i] = atRest(particles, i);
        // The gears stand still, and so must their surface velocity: the
        // fluid would otherwise see teeth moving that stay in place, pile
        // up at their leading flanks and be drawn into the trailing ones.
        if (particles.kind[i] == Kind::gear) particles.v[i] = Vector2::Zero();
    }
    TimeState pseudo;
    double s = 0;
    long steps = 0;
    while (s < settleTime)
    {
        const double dtMax = std::numeric_limits<double>::max();
        // The decay factor of this step is set before it from the last dt.
        settleDecay_ = std::exp(-(pseudo.deltaT0 > 0 ? pseudo.deltaT0 : 0)*5/settleTime);
        s += step(particles, pseudo, dtMax, true, 0);
        ++steps;
        if (!goOn(steps, s)) break;
    }
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (settling_[i]) particles.v[i] = Vector2::Zero();
    }
    settling_.clear();
    // The gears' velocities at t (settling may have removed fluid since the
    // last sort).
    moveSolids(particles, time_, GearSet::all);
    return steps;
}

std::vector<FluidReturn> fluidReturns(const TimeState& state)
{
    std::vector<FluidReturn> found;
    for (const auto& [solids, countKey, deepestKey] :
         {std::tuple{"gears", returnedKey, deepestReturnKey},
          std::tuple{"tank walls", wallReturnedKey, deepestWallReturnKey}})
    {
        if (const auto count = state.find(countKey)) found.push_back({solids, *count, state.extra.at(deepestKey)});
    }
    return found;
}

std::optional<DensityExtremes> densityExtremes(const TimeState& state)
{
    const auto variation = state.find(largestVariationKey), compression = state.find(largestCompressionKey);
    if (!variation || !compression) return std::nullopt;
    return DensityExtremes{*variation, *compression};
}

std::string LeapFrog::describeMostCompressed(const ParticleSet& particles, const char* boundKey,
                                             double bound) const
{
    std::size_t a = particles.size();
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        const bool denser = a == particles.size() || particles.rho[i] > particles.rho[a];
        if (particles.kind[i] == Kind::fluid && denser) a = i;
    }
    if (a == particles.size()) return "no fluid";
    // Every particle, not the cell list: particles may have been removed
    // since the last sort, and this runs once a run, as it stops or warns.
    const double support2 = kernel_.support()*kernel_.support();
    std::vector<std::size_t> gearCount(scene_.gears.size(), 0);
    std::size_t wallCount = 0, fluidCount = 0;
    double closing = 0;
    std::string closingOn = "oil";
    const auto separation = cells_.separation();
    for (std::size_t b = 0; b < particles.size(); ++b)
    {
        const Vector2 r = separation(particles.x[a], particles.x[b]);
        const double r2 = r.squaredNorm();
        if (b == a || r2 >= support2) continue;
        std::string name = "oil";
        if (particles.kind[b] == Kind::fluid) ++fluidCount;
        else if (particles.kind[b] == Kind::wall) { ++wallCount; name = "the wall"; }
        else { ++gearCount[particles.body[b]]; name = "the " + scene_.gears[particles.body[b]].name; }
        const double approach = -(particles.v[a] - particles.v[b]).dot(r)/std::sqrt(std::max(r2, 1e-300));
        if (approach > closing) { closing = approach; closingOn = name; }
    }
    std::ostringstream what;
    what << "the most compressed is fluid particle " << a << " at ("
         << particles.x[a][0] << ", " << particles.x[a][1] << "), rho/rho0 - 1 = " << particles.rho[a]/eos_.rho0 - 1
         << ", |U| = " << particles.v[a].norm() << " m/s; within its reach: " << fluidCount << " oil";
    for (std::size_t g = 0; g < gearCount.size(); ++g)
    {
        if (gearCount[g] > 0) what << ", " << gearCount[g] << " " << scene_.gears[g].name;
    }
    if (wallCount > 0) what << ", " << wallCount << " wall";
    what << " particles; ";
    if (closing > 0) what << "it closes on " << closingOn << " at " << closing << " m/s";
    else what << "it closes on nothing";
    // A strike at v0 compresses by about v0/c0 once stopped; on the way it
    // trades closing speed for compression, v0^2 = v^2 + (c0 compression)^2.
    const double compression = particles.rho[a]/eos_.rho0 - 1;
    const double strike = std::hypot(closing, eos_.c0*std::max(0.0, compression));
    what << "; as a strike it began at about sqrt(v^2 + (c0 (rho/rho0 - 1))^2) = " << strike
         << " m/s, which compresses by about " << strikeOvershoot << " strike/c0: within " << boundKey
         << " " << bound << " it needs c0 >= " << soundSpeedHolding(strike, bound) << " m/s";
    return what.str();
}

}  // namespace gearSPH
