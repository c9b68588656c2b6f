#include "sph/LeapFrog.H"

#include "dictionary/FatalError.H"
#include "particles/Buffers.H"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>
#include <tuple>
#include <type_traits>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gearSPH
{

namespace
{

double cross(const Vector2& a, const Vector2& b)
{
    return a[0]*b[1] - a[1]*b[0];
}

Vector2 perpendicular(const Vector2& a)
{
    return Vector2(-a[1], a[0]);
}

// Calls f with each flag as a compile-time constant (std::bool_constant),
// in order: a pair loop compiled for the terms the scene has, instead of
// testing them in every pair.
template<class F>
void withConstants(F&& f)
{
    f();
}

template<class F, class... Flags>
void withConstants(F&& f, bool first, Flags... rest)
{
    if (first) withConstants([&](auto... constants) { f(std::true_type{}, constants...); }, rest...);
    else withConstants([&](auto... constants) { f(std::false_type{}, constants...); }, rest...);
}

// Downstream distance of the inlet row the jet fed last (state.extra).
const char* const jetTopRowKey = "jet.topRowDistance";
const char* const jetInsertedKey = "jet.inserted";
const char* const removedKey = "removed";
const char* const fluidAtStartKey = "fluidAtStart";
// Of them, oil squeezed out of a closing pocket between meshing teeth.
const char* const squeezedKey = "squeezedOutOfMesh";
// Of them, splash clumps expanded beyond sphDict maxExpansion.
const char* const expandedKey = "expandedBeyondBound";
// Of them, particles the axial leak left with less than a tenth of the
// lattice's mass.
const char* const emptiedKey = "emptiedByAxialLeak";
// The fluid's mass at t = 0 [kg/m], the mass and heat content [J/m] the
// axial leak has taken since, and the pool's surface it leaks against.
const char* const fluidMassAtStartKey = "fluidMassAtStart";
const char* const leakedMassKey = "axialLeak.mass";
const char* const leakedHeatKey = "axialLeak.heat";
const char* const poolSurfaceKey = "axialLeak.poolSurface";
// Both ways oil leaves by the leak (the flow through the face ends, and the
// oil removed for want of room or mass) count here: the mass particle i
// lost (0: none) and its heat content, added up in particle order, the same
// on any number of threads.
template<class LeakedMass>
void countLeak(TimeState& state, const ParticleSet& particles, double Cp, LeakedMass&& leakedMass)
{
    double mass = 0, heat = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        const double leaked = leakedMass(i);
        if (leaked == 0) continue;
        mass += leaked;
        heat += leaked*Cp*particles.T[i];
    }
    state.entry(leakedMassKey) += mass;
    state.entry(leakedHeatKey) += heat;
}

// Fluid put back out of the gears since t = 0, and the deepest it had gone.
const char* const returnedKey = "returnedFromGears";
const char* const deepestReturnKey = "deepestReturnFromGears";
const char* const wallReturnedKey = "returnedFromWalls";
const char* const deepestWallReturnKey = "deepestReturnFromWalls";
// The largest fluid acceleration of the last step, for the force limit.
const char* const maxAccelerationKey = "maxAcceleration";
const char* const largestVariationKey = "density.largestVariation";
const char* const largestCompressionKey = "density.largestCompression";
// Time since heat was last advanced (sphDict heatInterval > 1).
const char* const heatElapsedKey = "heat.elapsed";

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
    kernel_(scene.sph.kernel, scene.h()),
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
    const auto kept = state.extra.find("c0");
    if (kept != state.extra.end() && !scene.sph.c0)
    {
        eos_.c0 = kept->second;
        std::ostringstream why;
        why << "c0 = " << eos_.c0 << " m/s (chosen from the scene at the start of the run, "
               "kept on restart)";
        c0Reason_ = why.str();
    }
    else
    {
        const SoundSpeed c = soundSpeed(scene, particles);
        eos_.c0 = c.c0;
        c0Reason_ = c.reason;
        state.entry("c0") = c.c0;
    }
    // Since t = 0 or not at all: a state written before they were kept
    // knows nothing of the steps up to it.
    densityExtremesKept_ = state.index == 0 || state.extra.count(largestVariationKey) > 0;
    if (scene.sph.heatTransfer)
    {
        // Heat advances by heatInterval flow steps at once; each material's
        // stable step, rho Cp h^2/kappa, is fixed for the run.
        const double heatNumber = scene.sph.maxHeatNumber/scene.sph.heatInterval;
        const double h = kernel_.h();
        auto stable = [&](const Material& m) { return heatNumber*m.rho*m.Cp*h*h/m.kappa; };
        conductionDeltaT_ = stable(scene.oil);
        for (const Material& m : scene.gearMaterials) conductionDeltaT_ = std::min(conductionDeltaT_, stable(m));
        if (scene.wallMaterial) conductionDeltaT_ = std::min(conductionDeltaT_, stable(*scene.wallMaterial));
    }
    gearLoads_.resize(scene.gears.size());
    gearPoses_.resize(scene.gears.size());
    gearRadius_.assign(scene.gears.size(), 0);
    angleAtSort_.assign(scene.gears.size(), 0);
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] != Kind::gear) continue;
        double& radius = gearRadius_[particles.body[i]];
        radius = std::max(radius, (particles.x0[i] - scene.gears[particles.body[i]].centre).norm());
    }
    for (const Gear& gear : scene.gears) gearSolids_.emplace_back(gear, 4*scene.dx);
    gHydrostatic_ = scene.g;
    for (int d = 0; d < 2; ++d)
    {
        if (scene.sph.periodicity.periodic[d]) gHydrostatic_[d] = 0;
    }
    axialLeak_ = std::count_if(scene.gears.begin(), scene.gears.end(),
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
            throw FatalError("the time state at t = " + std::to_string(state.value)
                             + " was written by a run without the axial leak (no two gears had a "
                             "faceWidth in system/gearDict), so it holds neither what has leaked "
                             "nor the pool surface the leak needs",
                             {}, "start from 0 with faceWidth, or restart without it");
        }
        const auto surface = state.extra.find(poolSurfaceKey);
        if (surface != state.extra.end()) poolSurface_ = surface->second;
    }
    if (scene.sph.domainMin)
    {
        domainMin_ = *scene.sph.domainMin;
        domainMax_ = *scene.sph.domainMax;
    }
    else if (state.extra.count("domainMinX"))
    {
        domainMin_ = Vector2(state.entry("domainMinX"), state.entry("domainMinY"));
        domainMax_ = Vector2(state.entry("domainMaxX"), state.entry("domainMaxY"));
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
        state.entry("domainMinX") = domainMin_[0];
        state.entry("domainMinY") = domainMin_[1];
        state.entry("domainMaxX") = domainMax_[0];
        state.entry("domainMaxY") = domainMax_[1];
    }
    const Vector2 margin = Vector2::Constant(kernel_.support());
    cells_.limitTo(domainMin_ - margin, domainMax_ + margin);
}

const Vector2& LeapFrog::domainMin() const { return domainMin_; }
const Vector2& LeapFrog::domainMax() const { return domainMax_; }

// One free surface for all resting fluid: fluid under a gear is connected
// to the pool around it, so a column-by-column surface would leave it
// without its pressure.
std::optional<double> LeapFrog::restingSurface(const ParticleSet& particles) const
{
    const double gNorm = gHydrostatic_.norm();
    if (gNorm == 0) return std::nullopt;
    const Vector2 up = -gHydrostatic_/gNorm;
    std::optional<double> surface;
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] != Kind::fluid || particles.v[i].squaredNorm() > 0) continue;
        const double top = particles.x[i].dot(up) + 0.5*scene_.dx;
        if (!surface || top > *surface) surface = top;
    }
    return surface;
}

double LeapFrog::hydrostaticPressure(const Vector2& x, double surface) const
{
    const double gNorm = gHydrostatic_.norm();
    const Vector2 up = -gHydrostatic_/gNorm;
    const double depth = surface - x.dot(up);
    return eos_.background + eos_.rho0*gNorm*std::max(depth, 0.0);
}

void LeapFrog::initialiseHydrostatic(ParticleSet& particles) const
{
    const std::optional<double> surface = restingSurface(particles);
    if (!surface) return;
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] != Kind::fluid || particles.v[i].squaredNorm() > 0) continue;
        particles.rho[i] = eos_.density(hydrostaticPressure(particles.x[i], *surface));
    }
}

void LeapFrog::prepare(ParticleSet& particles, const TimeState& state)
{
    moveSolids(particles, state.value, GearSet::all);
    if (scene_.sph.periodicity.any())
    {
        for (Vector2& x : particles.x) scene_.sph.periodicity.wrap(x);
    }
}

bool LeapFrog::neighboursOutdated(const ParticleSet& particles, double t) const
{
    // The count also changes when a caller adds or removes particles.
    if (neighboursWanted_ || particles.size() != xAtSort_.size()) return true;
    const std::size_t n = particles.size();
    double moved2 = 0;
    #pragma omp parallel for schedule(static) reduction(max: moved2)
    for (std::size_t i = 0; i < n; ++i)
    {
        moved2 = std::max(moved2, (particles.x[i] - xAtSort_[i]).squaredNorm());
    }
    moved2 = std::max(moved2, unmovedGearsMoved2(t));
    return moved2 > 0.25*skin_*skin_;
}

bool LeapFrog::restartRepeatsFrom(const ParticleSet& particles, const TimeState& state) const
{
    const auto heatElapsed = state.extra.find(heatElapsedKey);
    if (heatElapsed != state.extra.end() && heatElapsed->second != 0) return false;
    return neighboursOutdated(particles, state.value);
}

void LeapFrog::updateNeighbours(ParticleSet& particles)
{
    listValid_ = false;
    cells_.measureFrom(particles.x);
    if (!neighboursOutdated(particles, time_)) return;
    placeGears(particles);  // the sort bins them where they are
    sortByCell(particles);
    neighboursWanted_ = false;
    ++timings_.neighbourBuilds;
}

void LeapFrog::sortByCell(ParticleSet& particles)
{
    const std::vector<std::size_t>& order = cells_.build(particles.x);
    particles.permute(order);
    if (!settling_.empty()) permuteField(settling_, order);
    fields_.resize(particles.size(), scene_.sph.particleShifting > 0, strainRateViscosity_);
    const std::size_t n = particles.size();
    // The passes of a sort run on every thread, each over about the chunk
    // of the particles it permuted: on one thread they read what the other
    // threads had just written, and took longer on two threads than on one.
    fluidBefore_.resize(n + 1);
    fluidBefore_[0] = 0;
    if (lagRigidOnly_) markRigidOnly(particles);
    auto moved = [&](std::size_t i) { return !lagRigidOnly_ || !rigidOnly_[i]; };
    const std::size_t fluid = scanInChunks<4>(n,
        [&](std::size_t lo, std::size_t hi)
        {
            std::array<std::size_t, 4> count{};
            for (std::size_t i = lo; i < hi; ++i)
            {
                count[0] += particles.kind[i] == Kind::fluid;
                count[1] += particles.kind[i] == Kind::gear;
                count[3] += particles.kind[i] == Kind::gear && moved(i);
            }
            count[2] = hi - lo - count[0];
            return count;
        },
        [&](const std::array<std::size_t, 4>& totals)
        {
            resizeGrowing(fluidIndex_, totals[0]);
            resizeGrowing(gearIndex_, totals[1]);
            resizeGrowing(solidIndex_, totals[2]);
            // Room for every gear particle in each: their split changes
            // from sort to sort, their count never.
            movedGears_.reserve(totals[1]);
            unmovedGears_.reserve(totals[1]);
            movedGears_.resize(totals[3]);
            unmovedGears_.resize(totals[1] - totals[3]);
        },
        [&](std::size_t lo, std::size_t hi, std::array<std::size_t, 4> at)
        {
            std::size_t unmoved = at[1] - at[3];
            for (std::size_t i = lo; i < hi; ++i)
            {
                const Kind kind = particles.kind[i];
                if (kind == Kind::fluid) fluidIndex_[at[0]++] = static_cast<std::uint32_t>(i);
                else solidIndex_[at[2]++] = static_cast<std::uint32_t>(i);
                if (kind == Kind::gear)
                {
                    gearIndex_[at[1]++] = static_cast<std::uint32_t>(i);
                    if (moved(i)) movedGears_[at[3]++] = static_cast<std::uint32_t>(i);
                    else unmovedGears_[unmoved++] = static_cast<std::uint32_t>(i);
                }
                fluidBefore_[i + 1] = static_cast<std::uint32_t>(at[0]);
            }
        })[0];
    for (std::size_t g = 0; g < scene_.gears.size(); ++g) angleAtSort_[g] = scene_.gears[g].angle(gearsPlacedAt_);
    fluidIndexed_ = n;
    // The solids of the cells that may have fluid within reach until the
    // next sort (the bins, and so fluidNear, hold till then); every solid
    // is inactive until extrapolateToSolids finds fluid around it.
    const std::size_t cells = cells_.cellCount();
    refill(cellNearFluid_, cells, 0);
    const std::size_t nearFluid = scanInChunks<1>(cells,
        [&](std::size_t lo, std::size_t hi)
        {
            std::array<std::size_t, 1> count{};
            for (std::size_t c = lo; c < hi; ++c)
            {
                const int cell = static_cast<int>(c);
                const std::size_t solids = solidRank(cells_.end(cell)) - solidRank(cells_.begin(cell));
                if (solids == 0 || !fluidNear(cell)) continue;
                cellNearFluid_[c] = 1;
                count[0] += solids;
            }
            return count;
        },
        [&](const std::array<std::size_t, 1>& totals)
        {
            resizeGrowing(solidsNearFluid_, totals[0]);
        },
        [&](std::size_t lo, std::size_t hi, std::array<std::size_t, 1> at)
        {
            for (std::size_t c = lo; c < hi; ++c)
            {
                if (!cellNearFluid_[c]) continue;
                const int cell = static_cast<int>(c);
                for (std::size_t k = solidRank(cells_.begin(cell)); k < solidRank(cells_.end(cell)); ++k)
                {
                    solidsNearFluid_[at[0]++] = solidIndex_[k];
                }
            }
        })[0];
    solidFluid_.resize(nearFluid*solidFluidCapacity);
    solidFluidCount_.resize(nearFluid);
    solidFluidListed_ = false;
    // The solids' rates start at zero (computeRates computes them for all
    // in heat steps, for those near the oil in load steps, else for none),
    // and the positions the next sort's test measures from.
    resizeGrowing(xAtSort_, n);
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
    {
        fields_.active[i] = 0;
        fields_.dvdt[i] = Vector2::Zero();
        fields_.dTdt[i] = 0;
        fields_.fluidForce[i] = Vector2::Zero();
        fields_.fluidCouple[i] = 0;
        xAtSort_[i] = particles.x[i];
    }
    followGearParticles(particles, order);
    listed_.resize(fluid*listCapacity);
    listedF_.resize(fluid*listCapacity);
    listedCount_.resize(fluid);

    // Strips of whole cell rows, at least a reach high, so that a pair's
    // particle after the first (b > a) lies in the first's strip or the
    // next; with a periodic y the last strip's next is the first, hence
    // three phases and a multiple of three strips.
    const int rows = cells_.rows(), rowsPerStrip = cells_.reachInCells;
    stripPhases_ = cells_.periodicity().periodic[1] ? 3 : 2;
    int strips = std::max(1, rows/rowsPerStrip);
    if (stripPhases_ == 3) strips -= strips % 3;
    strips_.resize(strips + 1);
    for (int k = 0; k < strips; ++k) strips_[k] = cells_.rowBegin(k*rowsPerStrip);
    strips_[strips] = n;
    // Grown only, and at least twofold (no allocation in a step where the
    // strips merely change): a strip's mark from an earlier pass is below
    // the present pass's number either way.
    if (stripDone_.size() < static_cast<std::size_t>(strips))
    {
        const std::size_t room = std::max<std::size_t>(strips, 2*stripDone_.size());
        stripDone_ = std::vector<std::atomic<std::uint32_t>>(room);
        stripPass_ = 0;
    }
    weighStrips([&](std::size_t b, std::size_t e) { return fluidBefore_[e] - fluidBefore_[b]; });

    refill(opensStrip_, fluid, 0);
    for (int k = 0; k < strips; ++k)
    {
        if (fluidBefore_[strips_[k + 1]] > fluidBefore_[strips_[k]]) opensStrip_[fluidBefore_[strips_[k]]] = 1;
    }
    listedBegin_.resize(fluid);

    candidates_.resize(fluid*candidateCapacity);
    candidateCount_.resize(fluid);
    candidateBegin_.resize(fluid);
    candidatesListed_ = false;
}

void LeapFrog::pairGearParticles(const ParticleSet& particles)
{
    const std::size_t n = particles.size();
    refill(gearNumber_, n, -1);
    gearRank_.clear();
    gearX0_.clear();
    for (std::size_t i = 0; i < n; ++i)
    {
        if (particles.kind[i] != Kind::gear) continue;
        gearNumber_[i] = static_cast<std::int32_t>(gearRank_.size());
        gearRank_.push_back(static_cast<std::uint32_t>(i));
        gearX0_.push_back(particles.x0[i]);
    }
    // The pairs by x0: the cell search over the gear particles' x0.
    const double support2 = kernel_.support()*kernel_.support();
    CellList byX0(kernel_.support());
    const std::vector<std::size_t> order = byX0.build(gearX0_);
    std::vector<Vector2> x0InOrder(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) x0InOrder[k] = gearX0_[order[k]];
    byX0.measureFrom(x0InOrder);
    rigidBegin_.assign(1, 0);
    rigidOther_.clear();
    rigidFactor_.clear();
    std::vector<std::uint32_t> near;
    for (std::uint32_t g = 0; g < gearRank_.size(); ++g)
    {
        const std::size_t a = gearRank_[g];
        near.clear();
        byX0.forEachNeighbour(gearX0_[g], [&](std::size_t j, const Vector2& r)
        {
            const auto o = static_cast<std::uint32_t>(order[j]);
            if (o != g && particles.body[gearRank_[o]] == particles.body[a] && r.squaredNorm() < support2)
            {
                near.push_back(o);
            }
        });
        auto x0Of = [&](std::uint32_t o) { return std::make_pair(gearX0_[o][0], gearX0_[o][1]); };
        std::sort(near.begin(), near.end(), [&](std::uint32_t p, std::uint32_t q) { return x0Of(p) < x0Of(q); });
        const double k = scene_.gearMaterials[particles.body[a]].kappa;  // one gear: one material
        for (std::uint32_t o : near)
        {
            const std::size_t b = gearRank_[o];
            const double r2 = (particles.x0[a] - particles.x0[b]).squaredNorm();
            const double F = kernel_.gradFactor(std::sqrt(r2));
            rigidOther_.push_back(o);
            // The pair's conduction per kelvin of T_a - T_b.
            rigidFactor_.push_back(conduction(particles.mass[b], particles.rho[a], particles.rho[b], k, k,
                                              1, 0, F));
        }
        rigidBegin_.push_back(static_cast<std::uint32_t>(rigidOther_.size()));
    }
    resizeGrowing(gearT_, gearRank_.size());
    resizeGrowing(rigidSum_, gearRank_.size());
}

void LeapFrog::followGearParticles(const ParticleSet& particles, const std::vector<std::size_t>& order)
{
    if (!gearPairLists_) return;
    const std::size_t n = particles.size();
    bool same = gearNumber_.size() <= n;
    gearNumber_.resize(n, -1);
    std::vector<std::int32_t>& number = gearNumberScratch_;
    number.resize(n);
    // On every thread, as the sort's other passes (sortByCell).
    #pragma omp parallel for schedule(static) reduction(&&: same)
    for (std::size_t i = 0; i < n; ++i)
    {
        number[i] = gearNumber_[order[i]];
        const bool gear = particles.kind[i] == Kind::gear;
        same = same && (number[i] >= 0) == gear && (!gear || particles.x0[i] == gearX0_[number[i]]);
    }
    if (same)
    {
        gearNumber_.swap(number);
        #pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
        {
            if (gearNumber_[i] >= 0) gearRank_[gearNumber_[i]] = static_cast<std::uint32_t>(i);
        }
    }
    else
    {
        pairGearParticles(particles);
    }
}

void LeapFrog::markRigidOnly(const ParticleSet& particles)
{
    const std::size_t n = particles.size();
    // A gear particle's bins hold only its gear's particles when each row
    // range of them (cells_.forEachRangeAround) lies within one run of it.
    bodyRunEnd_.resize(n);
    auto bodyCode = [&](std::size_t i) { return particles.kind[i] == Kind::gear ? particles.body[i] : -1; };
    for (std::size_t i = n; i-- > 0;)
    {
        bodyRunEnd_[i] = i + 1 < n && bodyCode(i + 1) == bodyCode(i) ? bodyRunEnd_[i + 1]
                                                                   : static_cast<std::uint32_t>(i + 1);
    }
    refill(rigidOnly_, n, 0);
    const int cells = static_cast<int>(cells_.cellCount());
    #pragma omp parallel for schedule(static)
    for (int c = 0; c < cells; ++c)
    {
        const std::size_t begin = cells_.begin(c), end = cells_.end(c);
        if (begin == end || particles.kind[begin] != Kind::gear) continue;
        const std::int32_t body = particles.body[begin];
        bool only = true;
        cells_.forEachRangeAround(c, [&](std::size_t b, std::size_t e)
        {
            only = only && (b == e || (bodyCode(b) == body && bodyRunEnd_[b] >= e));
        });
        if (!only) continue;
        for (std::size_t i = begin; i < end; ++i) rigidOnly_[i] = 1;
    }
}

std::size_t LeapFrog::placeList(std::size_t rank, std::vector<std::uint32_t>& begin,
                                const std::vector<std::uint8_t>& count, std::size_t capacity) const
{
    begin[rank] = static_cast<std::uint32_t>(opensStrip_[rank] ? rank*capacity
        : begin[rank - 1] + std::min<std::size_t>(count[rank - 1], capacity));
    return begin[rank];
}

void LeapFrog::requireCurrentSort(const ParticleSet& particles, bool noneAdded) const
{
    if (fluidIndexed_ != particles.size()
        || (noneAdded && (strips_.empty() || strips_.back() != particles.size())))
    {
        throw FatalError("the solver's particle lists are out of date: particles were added or "
                         "removed since the last sort", {}, "this is a gearSPH bug; please "
                         "report it with the case");
    }
}

const std::vector<std::uint32_t>& LeapFrog::fluidParticles(const ParticleSet& particles) const
{
    requireCurrentSort(particles, false);
    return fluidIndex_;
}

template<class Each>
void LeapFrog::forEachHandledAround(const ParticleSet& particles, std::size_t a, Each&& f) const
{
    cells_.forEachNeighbourRange(particles.x[a], [&](std::size_t b, std::size_t e)
    {
        // Up to a (fluid itself), only the solids: the fluid there handles
        // its pair with a. In cell order, with no test of a particle's kind.
        const std::size_t split = std::clamp(a + 1, b, e);
        for (std::size_t k = solidRank(b); k < solidRank(split); ++k) f(solidIndex_[k]);
        for (std::size_t k = split; k < e; ++k) f(k);
    });
}

template<class Each>
void LeapFrog::forEachFluidAround(const ParticleSet& particles, std::size_t i, Each&& f) const
{
    cells_.forEachNeighbourRange(particles.x[i], [&](std::size_t b, std::size_t e)
    {
        for (std::size_t rank = fluidBefore_[b]; rank < fluidBefore_[e]; ++rank) f(fluidIndex_[rank]);
    });
}

// flatten: the pair's function, called from the list and from the
// search, is inlined at both; GCC called it once per pair, which cost 15
// to 25 % of a run (benchmarks/steps.md, Session 24).
template<class Around, class Pair>
[[gnu::flatten]] void LeapFrog::forEachWithinReach(const ParticleSet& particles, std::size_t a, bool listing,
                                  std::vector<std::uint32_t>& list, std::size_t first,
                                  std::uint8_t& count, std::size_t capacity, Around&& around, Pair&& f)
{
    if (!listing && count <= capacity)
    {
        forEachListed(particles, a, list, first, count,
                      [&](std::size_t, std::size_t b, const Vector2& r) { f(b, r); });
        return;
    }
    const double reach = kernel_.support() + skin_;
    const Vector2& xA = particles.x[a];
    const auto separation = cells_.separation();
    std::size_t found = 0;
    around([&](std::size_t b)
    {
        const Vector2 r = separation(xA, particles.x[b]);
        if (r.squaredNorm() >= reach*reach) return;
        if (listing && found < capacity) list[first + found] = static_cast<std::uint32_t>(b);
        ++found;
        f(b, r);
    });
    if (listing) count = static_cast<std::uint8_t>(std::min(found, capacity + 1));
}

template<class Pair>
void LeapFrog::forEachCandidate(const ParticleSet& particles, std::size_t a, Pair&& f)
{
    // The first pass after a sort lists them on its own cell search.
    const std::size_t rank = fluidBefore_[a];
    const std::size_t first = candidatesListed_ ? candidateBegin_[rank]
                            : placeList(rank, candidateBegin_, candidateCount_, candidateCapacity);
    forEachWithinReach(particles, a, !candidatesListed_, candidates_, first, candidateCount_[rank],
                       candidateCapacity, [&](auto&& each) { forEachHandledAround(particles, a, each); }, f);
}

template<class Pair>
void LeapFrog::forEachListed(const ParticleSet& particles, std::size_t a,
                             const std::vector<std::uint32_t>& list, std::size_t first,
                             std::size_t count, Pair&& f) const
{
    const Vector2& xA = particles.x[a];
    const auto separation = cells_.separation();
    for (std::size_t k = first; k < first + count; ++k)
    {
        const std::size_t b = list[k];
        f(k, b, separation(xA, particles.x[b]));
    }
}

template<class Pair>  // flatten: as forEachWithinReach
[[gnu::flatten]] void LeapFrog::forEachFluidNeighbour(const ParticleSet& particles, std::size_t a, Pair&& f) const
{
    const std::size_t rank = fluidBefore_[a];
    if (listValid_ && listedCount_[rank] <= listCapacity)
    {
        forEachListed(particles, a, listed_, listedBegin_[rank], listedCount_[rank],
                      [&](std::size_t k, std::size_t b, const Vector2& r)
                      { f(b, r, r.squaredNorm(), listedF_[k]); });
        return;
    }
    const double support2 = kernel_.support()*kernel_.support();
    const Vector2& xA = particles.x[a];
    const auto separation = cells_.separation();
    forEachHandledAround(particles, a, [&](std::size_t b)
    {
        const Vector2 r = separation(xA, particles.x[b]);
        const double r2 = r.squaredNorm();
        if (r2 >= support2) return;
        f(b, r, r2, kernel_.gradFactor(std::sqrt(r2)));
    });
}

template<class Each>
void LeapFrog::forEachFluidByStrip(const ParticleSet& particles, Each&& f)
{
    requireCurrentSort(particles, true);  // the strips end at the sort's particles
    const int phases = stripPhases_, shares = stripShareThreads_;
    const int strips = static_cast<int>(strips_.size()) - 1;
    for (std::size_t k = 0; k < stripShares_.size(); ++k)
    {
        stripClaims_[k].store(stripShares_[k], std::memory_order_relaxed);
    }
    const std::uint32_t pass = ++stripPass_;
    // A team smaller than the shares (OMP_DYNAMIC) takes the missing
    // threads' shares as it takes any other's.
    #pragma omp parallel num_threads(shares)
    {
        int thread = 0;
#ifdef _OPENMP
        thread = omp_get_thread_num();
#endif
        // Each thread owns a share of each phase's strips (weighStrips),
        // bottom to top: about the same particles in every pass and step,
        // so that they stay in its own cache (all handed out one by one,
        // strips moved between the cores' caches on every pass). It takes
        // its own from the bottom; done, it takes the others' from their
        // top, so that a slow core or costly strips keep no thread waiting.
        // (On this VM one core ran at two thirds of the other's speed for
        // minutes at a time; on fixed shares two threads then ran the pool
        // 1.3 times as fast as one, where two single-threaded copies at
        // once ran 1.7 times as fast.)
        // Strip j of the phase from range r: its lowest if `own`, else its
        // highest; -1 once the range is empty.
        auto claim = [&](std::atomic<std::uint64_t>& range, bool own)
        {
            std::uint64_t now = range.load(std::memory_order_relaxed);
            for (;;)
            {
                const std::uint64_t lo = now & 0xffffffffu, hi = now >> 32;
                if (lo >= hi) return std::int64_t(-1);
                const std::uint64_t next = own ? (lo + 1) | hi << 32 : lo | (hi - 1) << 32;
                if (range.compare_exchange_weak(now, next, std::memory_order_relaxed))
                {
                    return static_cast<std::int64_t>(own ? lo : hi - 1);
                }
            }
        };
        // A strip adds to its own particles and the next strip's; with a
        // periodic y, strip 0 (whose pairs across the wrap are its own)
        // adds to the last strip's too. Of two strips that add to the same
        // particles, the one of the earlier phase goes first. A strip
        // waits only for those strips, not for the whole phase (a barrier):
        // a thread done with its part of a phase goes on with the next
        // wherever the strips it shares particles with are done. Each
        // particle still gets its sums in the same order, whichever thread
        // runs which strip.
        const bool wrapped = phases == 3;
        auto waitIfEarlier = [&](int other, int phase)
        {
            if (other < 0 || other >= strips || other % phases >= phase) return;
            // With more threads than cores, the thread running it may
            // itself be waiting for a core.
            for (int spins = 0; stripDone_[other].load(std::memory_order_acquire) != pass;)
            {
                if (spins < 1000) ++spins;
                else std::this_thread::yield();
            }
        };
        for (int phase = 0; phase < phases; ++phase)
        {
            for (int k = 0; k < shares; ++k)
            {
                std::atomic<std::uint64_t>& range = stripClaims_[phase*shares + (thread + k)%shares];
                for (std::int64_t j; (j = claim(range, k == 0)) >= 0;)
                {
                    const int s = phase + static_cast<int>(j)*phases;
                    waitIfEarlier(s - 1, phase);
                    waitIfEarlier(s + 1, phase);
                    if (wrapped && s >= strips - 2) waitIfEarlier(0, phase);
                    // The strip's fluid, in particle order, from the sort's
                    // list (a test of every particle's kind mispredicts).
                    const std::size_t end = fluidBefore_[strips_[s + 1]];
                    for (std::size_t r = fluidBefore_[strips_[s]]; r < end; ++r) f(fluidIndex_[r]);
                    stripDone_[s].store(pass, std::memory_order_release);
                }
            }
        }
    }
}

template<class Weight>
void LeapFrog::weighStrips(Weight&& weight)
{
    const std::size_t strips = strips_.size() - 1;
    const int phases = stripPhases_;
#ifdef _OPENMP
    stripShareThreads_ = omp_get_max_threads();
#endif
    const int threads = stripShareThreads_;
    stripWork_.resize(strips);
    std::array<std::size_t, 3> phaseWork{};
    for (std::size_t s = 0; s < strips; ++s)
    {
        stripWork_[s] = weight(strips_[s], strips_[s + 1]);
        phaseWork[s % phases] += stripWork_[s];
    }
    // Thread t's share of a phase: its strips from the first whose work
    // before it (in the phase) reaches t/threads of the phase's, to the
    // next thread's first; the last thread takes the rest.
    stripShares_.resize(phases*threads);
    if (stripClaims_.size() != stripShares_.size())
    {
        stripClaims_ = std::vector<std::atomic<std::uint64_t>>(stripShares_.size());
    }
    for (int phase = 0; phase < phases; ++phase)
    {
        std::uint64_t j = 0, first = 0;
        std::size_t before = 0;
        int t = 0;
        auto endShare = [&] { stripShares_[phase*threads + t++] = first | j << 32; first = j; };
        for (std::size_t s = phase; s < strips; s += phases, ++j)
        {
            while (t < threads - 1 && before >= phaseWork[phase]*(t + 1)/threads) endShare();
            before += stripWork_[s];
        }
        while (t < threads) endShare();
    }
}

bool LeapFrog::fluidNear(int c) const
{
    bool any = false;
    cells_.forEachRangeAround(c, [&](std::size_t b, std::size_t e)
    {
        any = any || fluidBefore_[e] > fluidBefore_[b];
    });
    return any;
}

template<class Each>
void LeapFrog::forEachSolidNearFluid(const ParticleSet& particles, bool inParallel, Each&& f) const
{
    requireCurrentSort(particles, false);
    const std::size_t count = solidsNearFluid_.size();
    #pragma omp parallel for schedule(dynamic, 64) if(inParallel)
    for (std::size_t rank = 0; rank < count; ++rank) f(rank, solidsNearFluid_[rank]);
}

template<class Pair>
void LeapFrog::forEachFluidNearSolid(const ParticleSet& particles, std::size_t rank, std::size_t i,
                                     Pair&& f)
{
    forEachWithinReach(particles, i, !solidFluidListed_, solidFluid_, rank*solidFluidCapacity,
                       solidFluidCount_[rank], solidFluidCapacity,
                       [&](auto&& each) { forEachFluidAround(particles, i, each); }, f);
}

double LeapFrog::solidOmega(const ParticleSet& particles, std::size_t i, double t) const
{
    // The gears wait for t = 0 while the oil settles (moveSolids is not
    // called): at rest, whatever their speed at t = 0.
    if (particles.kind[i] != Kind::gear || !settling_.empty()) return 0;
    return scene_.gears[particles.body[i]].angularVelocity(t);
}

Vector2 LeapFrog::solidAcceleration(const ParticleSet& particles, std::size_t i, double t) const
{
    // At rest while settling, as in solidOmega.
    if (particles.kind[i] != Kind::gear || !settling_.empty()) return Vector2::Zero();
    const Gear& gear = scene_.gears[particles.body[i]];
    const Vector2 r = particles.x[i] - gear.centre;
    const double omega = gear.angularVelocity(t);
    return -omega*omega*r + gear.angularAcceleration(t)*perpendicular(r);
}

// Adami, Hu & Adams (2012), eq. 27-28: the wall pressure balances the fluid
// pressure, gravity and the wall's own acceleration; the ghost velocity
// mirrors the fluid's so that the viscous term sees no-slip.
void LeapFrog::extrapolateToSolids(const ParticleSet& particles, double t)
{
    const double support2 = kernel_.support()*kernel_.support();
    // sphDict solidPressureFloor; else only 1 + p/B > 0, so that the
    // density stays real.
    const double solidPressureMin = scene_.sph.solidPressureFloor ? eos_.background
                                                                  : eos_.background - 0.9*eos_.B();
    // Solid particle i's pressure, density, ghost velocity and temperature
    // from the fluid around it, or inactive.
    auto extrapolate = [&](std::size_t rank, std::size_t i)
    {
        double sumW = 0, sumPW = 0, sumTW = 0;
        Vector2 sumRhoRW = Vector2::Zero(), sumVW = Vector2::Zero(), sumRW = Vector2::Zero();
        forEachFluidNearSolid(particles, rank, i, [&](std::size_t j, const Vector2& r)
        {
            const double r2 = r.squaredNorm();
            if (r2 >= support2) return;
            const double w = kernel_.w(std::sqrt(r2));
            sumW += w;
            sumPW += particles.p[j]*w;
            sumRhoRW += particles.rho[j]*w*r;
            sumRW += w*r;
            sumVW += particles.v[j]*w;
            sumTW += particles.T[j]*w;
        });
        if (sumW > 0)
        {
            const Vector2 ga = gHydrostatic_ - solidAcceleration(particles, i, t);
            const double p = std::max((sumPW + ga.dot(sumRhoRW))/sumW, solidPressureMin);
            fields_.solidDensity[i] = eos_.density(p);
            fields_.pOverRho2[i] = p/(fields_.solidDensity[i]*fields_.solidDensity[i]);
            // The fluid's velocity relative to the solid's rigid motion,
            // mirrored: fluid turning with a gear sees it at rest.
            const double omega = solidOmega(particles, i, t);
            fields_.ghostVelocity[i] = 2*particles.v[i] - sumVW/sumW - omega*perpendicular(sumRW/sumW);
            // A wall held at its temperature: the ghost mirrors the fluid's
            // so that the wall surface, between the layers, is at T_wall.
            fields_.ghostTemperature[i] = 2*particles.T[i] - sumTW/sumW;
            fields_.active[i] = 1;
        }
        else
        {
            fields_.active[i] = 0;
        }
    };
    // Only the solids of the cells that sortByCell found with fluid binned
    // within reach: the others stay inactive until the next sort. Over all
    // cells, the solids far from the oil took most of this pass: in the
    // full jet, whose gears are solid discs, a fifth of the step (perf).
    forEachSolidNearFluid(particles, true, extrapolate);
    solidFluidListed_ = true;
}

// Continuity with density diffusion (model.md §2) for the fluid. A dummy
// particle's mass is taken as rho_a V_b here: its extrapolated density is
// only known after this pass, and differs from rho_a by well under 1 %.
// Each fluid pair is evaluated once, by the particle before the other, and
// added to both: continuity is symmetric in the pair (m_a for b, m_b for a),
// the diffusion antisymmetric (V_a, V_b); of the shifting sums, the
// divergence and the velocity gradient are symmetric, grad C and the kernel
// gradient sum antisymmetric.
// Continuity takes a pair's separation half the last drift back, r - dt/2
// v_ab, the midpoint of the step the velocity v_ab made: the density then
// changes by the kernel's change along the drift (to second order). At the
// drift's end instead, each step round a circle looks like a step outward
// (v.r = r^2 (1 - cos dtheta)/dt > 0): a splash pair circling alone expanded
// without end, its tension drew it round ever faster, and it burst at up to
// 10^4 m/s (SolverRun.aPairCirclingAloneKeepsItsDensity). Fluid-solid pairs
// too: the midpoint for fluid pairs alone, beside solids taken at the end,
// stopped the gears at ten times their speed (stability.pool10xRamped at
// maxCo 0.4 +- 0.001: four of five runs) where both forms alike pass.
// sphDict continuity endOfDrift takes r itself (SphParameters.H).
void LeapFrog::computeDensityRates(const ParticleSet& particles, double previousDeltaT)
{
    const double halfDrift = scene_.sph.continuityAtMidpoint ? 0.5*previousDeltaT : 0;
    const double h = kernel_.h();
    const double support2 = kernel_.support()*kernel_.support();
    const double eta2 = 0.01*h*h;
    const double deltaHc0 = scene_.sph.delta*h*eos_.c0;
    const Vector2 gHydrostatic = gHydrostatic_;
    const double hydrostatic = hydrostaticCoefficient(eos_);
    const bool shifting = scene_.sph.particleShifting > 0;
    const double wDx = kernel_.w(scene_.dx);
    // The fluid's only: nothing reads a solid's.
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    #pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t a = fluid[k];
        fields_.drhodt[a] = 0;
        if (!shifting) continue;
        fields_.concentrationGradient[a] = Vector2::Zero();
        fields_.positionDivergence[a] = 0;
        fields_.kernelGradientSum[a] = Vector2::Zero();
        fields_.velocityGradient[a] = Eigen::Matrix2d::Zero();
    }
    forEachFluidByStrip(particles, [&](std::size_t a)
    {
        const double rhoA = particles.rho[a], mA = particles.mass[a], VA = mA/rhoA;
        const Vector2 vA = particles.v[a];
        double drho = 0, divergence = 0;
        Vector2 gradC = Vector2::Zero(), gradW = Vector2::Zero();
        Eigen::Matrix2d gradV = Eigen::Matrix2d::Zero();
        const std::size_t first = placeList(fluidBefore_[a], listedBegin_, listedCount_, listCapacity);
        std::size_t count = 0;
        forEachCandidate(particles, a, [&](std::size_t b, const Vector2& r)
        {
            const double r2 = r.squaredNorm();
            if (r2 >= support2) return;
            const double distance = std::sqrt(r2);
            const double F = kernel_.gradFactor(distance);
            if (count < listCapacity)
            {
                listed_[first + count] = static_cast<std::uint32_t>(b);
                listedF_[first + count] = F;
            }
            ++count;
            const bool fluidB = particles.kind[b] == Kind::fluid;
            const Vector2 vab = vA - particles.v[b];
            const Vector2 rMidDrift = r - halfDrift*vab;  // where continuity takes the pair
            if (shifting)
            {
                const double Vb = particles.mass[b]/particles.rho[b];
                const Vector2 c = concentrationGradient(1, kernel_.w(distance)/wDx, r, F);
                const Eigen::Matrix2d v = -F*r*vab.transpose();
                gradC += Vb*c;
                gradW += Vb*F*r;
                divergence -= Vb*r2*F;
                gradV += Vb*v;
                if (fluidB)
                {
                    fields_.concentrationGradient[b] -= VA*c;
                    fields_.kernelGradientSum[b] -= VA*F*r;
                    fields_.positionDivergence[b] -= VA*r2*F;
                    fields_.velocityGradient[b] += VA*v;
                }
            }
            if (fluidB)
            {
                const double mB = particles.mass[b], rhoB = particles.rho[b];
                const double c = continuity(1, vab, rMidDrift, F);
                double forA = mB*c, forB = mA*c;
                if (deltaHc0 > 0)
                {
                    const double d = densityDiffusion(deltaHc0, 1, rhoA, rhoB,
                        hydrostaticDensityDifference(hydrostatic, gHydrostatic, r), r2, 1/(r2 + eta2), F);
                    forA += mB/rhoB*d;
                    forB -= VA*d;
                }
                drho += forA;
                fields_.drhodt[b] += forB;
            }
            else
            {
                const double mB = rhoA*particles.mass[b]/particles.rho[b];
                drho += continuity(mB, vab, rMidDrift, F);
            }
        });
        fields_.drhodt[a] += drho;
        listedCount_[fluidBefore_[a]] = static_cast<std::uint8_t>(std::min(count, listCapacity + 1));
        if (shifting)
        {
            fields_.concentrationGradient[a] += gradC;
            fields_.positionDivergence[a] += divergence;
            fields_.kernelGradientSum[a] += gradW;
            fields_.velocityGradient[a] += gradV;
        }
    });
    listValid_ = true;
    if (!candidatesListed_)
    {
        // A fluid particle's share of a pass is about its pairs.
        weighStrips([&](std::size_t b, std::size_t e)
        {
            std::size_t pairs = 0;
            for (std::size_t rank = fluidBefore_[b]; rank < fluidBefore_[e]; ++rank)
            {
                pairs += 1 + candidateCount_[rank];
            }
            return pairs;
        });
    }
    candidatesListed_ = true;
}

// The fluid's vorticity omega = dv_y/dx - dv_x/dy = sum_b V_b grad_a W_ab x
// (v_b - v_a), solids by their ghost velocity (the fluid's field continued
// into the wall): 2 Omega for a rigid rotation at Omega. A fluid pair's
// part is symmetric (V_a for b).
void LeapFrog::computeVorticity(const ParticleSet& particles)
{
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    #pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < fluid.size(); ++k) fields_.vorticity[fluid[k]] = 0;
    forEachFluidByStrip(particles, [&](std::size_t a)
    {
        const Vector2 vA = particles.v[a];
        const double VA = particles.mass[a]/particles.rho[a];
        double omega = 0;
        forEachFluidNeighbour(particles, a, [&](std::size_t b, const Vector2& r, double, double F)
        {
            const double Vb = particles.mass[b]/particles.rho[b];
            if (particles.kind[b] != Kind::fluid)
            {
                omega += Vb*F*cross(r, fields_.ghostVelocity[b] - vA);
                return;
            }
            const double w = F*cross(r, particles.v[b] - vA);
            omega += Vb*w;
            fields_.vorticity[b] += VA*w;
        });
        fields_.vorticity[a] += omega;
    });
}

void LeapFrog::computeRates(const ParticleSet& particles)
{
    const double h = kernel_.h();
    const double support2 = kernel_.support()*kernel_.support();
    const double eta2 = 0.01*h*h;
    const double mu = scene_.oil.mu;
    const double alphaC0h = scene_.sph.alpha*eos_.c0*h;
    const bool heat = heatDeltaT_ > 0;  // this step advances heat
    const double kOil = scene_.oil.kappa;
    const double cpOil = scene_.oil.Cp;
    // Each gear's material, by body id.
    const std::vector<Material>& gearMaterial = scene_.gearMaterials;
    // Walls: no conductivity when adiabatic; the oil's when held at a fixed
    // temperature (the wall surface is then at that temperature); their
    // material's when they conduct.
    const WallHeat wallHeat = scene_.sph.wallHeat;
    const bool wallsConduct = heat && wallHeat == WallHeat::conducting;
    const double kWall = !heat || wallHeat == WallHeat::adiabatic ? 0
                       : wallHeat == WallHeat::fixedTemperature ? kOil : scene_.wallMaterial->kappa;
    const double rhoWall = wallsConduct ? scene_.wallMaterial->rho : 1;
    const double cpWall = wallsConduct ? scene_.wallMaterial->Cp : 1;
    // A solid particle's conductivity: its gear's material's, or the walls'.
    auto solidKappa = [&](Kind kind, std::size_t b)
    {
        return kind == Kind::gear ? gearMaterial[particles.body[b]].kappa : kWall;
    };
    const Vector2 g = scene_.g;
    const bool gearLoads = gearLoadsDue_, wallLoad = wallLoadDue_;
    const bool strainRate = strainRateViscosity_;
    // The physical viscous term of sphDict's viscousForm (mu > 0); omegaSum
    // is only read by the strain-rate form (the fluid pass gives its
    // constant, the solids' loads strainRate).
    auto viscous = [&](bool strainRateForm, double mB, double rhoA, double rhoB, const Vector2& vab,
                       const Vector2& r, double omegaSum, double r2, double inv, double F)
    {
        return strainRateForm ? strainRateViscosity(mB, mu, mu, rhoA, rhoB, vab, r, omegaSum, r2, inv, F)
                              : laminarViscosity(mB, mu, mu, rhoA, rhoB, vab, r2, inv, F);
    };
    // The fluid particle f's acceleration due to solid particle w, r =
    // x_w - x_f: the fluid's pair acceleration is linear in r, so the
    // fluid's own loop (with -r) gives its negative.
    auto fluidAccelerationBySolid = [&](std::size_t f, std::size_t w, const Vector2& r,
                                        double r2, double inv, double F)
    {
        const double rhoW = fields_.solidDensity[w], rhoF = particles.rho[f];
        const double mW = rhoW*particles.mass[w]/particles.rho[w];
        Vector2 a = pressureAcceleration(mW, fields_.pOverRho2[f], fields_.pOverRho2[w], -r, F);
        if (mu > 0)
        {
            // The solid continues the fluid's field: its vorticity is the fluid's.
            const double omegaSum = strainRate ? 2*fields_.vorticity[f] : 0;
            a += viscous(strainRate, mW, rhoF, rhoW, particles.v[f] - fields_.ghostVelocity[w], -r, omegaSum,
                         r2, inv, F);
        }
        if (alphaC0h > 0)
        {
            a += artificialViscosity(mW, alphaC0h, rhoF, rhoW, particles.v[f] - particles.v[w],
                                     -r, inv, F);
        }
        return a;
    };

    // The solids' p/rho^2 come from extrapolateToSolids. The fluid's rates
    // are sums over pairs that both particles of a fluid pair add to.
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    #pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t a = fluid[k];
        fields_.pOverRho2[a] = particles.p[a]/(particles.rho[a]*particles.rho[a]);
        fields_.dvdt[a] = Vector2::Zero();
        fields_.dTdt[a] = 0;
    }
    // A pair force f on solid particle w from fluid at x_w - r: summed, and
    // its couple (x_f - x_w) x f, so that the torque takes the fluid's arm.
    auto addLoad = [](Vector2& force, double& couple, const Vector2& f, const Vector2& r)
    {
        force += f;
        couple -= cross(r, f);
    };
    // The fluid: each fluid pair evaluated once, by the particle before the
    // other, and added to both: every term is antisymmetric in the pair
    // (m_a for b, m_b for a). Compiled for the terms of the scene and of
    // this step (withConstants): tested in every pair instead, they made
    // the paper's pool 10 % slower on one thread.
    auto fluidPass = [&](auto viscousTerm, auto strainRateTerm, auto artificialTerm, auto heatTerm)
    {
        constexpr bool viscousOn = decltype(viscousTerm)::value, strainRateOn = decltype(strainRateTerm)::value;
        constexpr bool artificialOn = decltype(artificialTerm)::value, heatOn = decltype(heatTerm)::value;
        forEachFluidByStrip(particles, [&](std::size_t a)
        {
            const double rhoA = particles.rho[a], TA = particles.T[a], mA = particles.mass[a];
            const Vector2 vA = particles.v[a];
            const double pOverRho2A = fields_.pOverRho2[a];
            const double omegaA = strainRateOn ? fields_.vorticity[a] : 0;
            double cpDT = 0;
            Vector2 dv = Vector2::Zero();
            bool nearGear = false;
            forEachFluidNeighbour(particles, a, [&](std::size_t b, const Vector2& r, double r2, double F)
            {
                const double inv = 1/(r2 + eta2);
                const Kind kindB = particles.kind[b];
                const Vector2 vB = particles.v[b];
                if (kindB == Kind::fluid)
                {
                    const double mB = particles.mass[b], rhoB = particles.rho[b];
                    Vector2 pair = pressureAcceleration(1, pOverRho2A, fields_.pOverRho2[b], r, F);
                    if constexpr (viscousOn)
                    {
                        const double omegaB = strainRateOn ? fields_.vorticity[b] : 0;
                        pair += viscous(strainRateOn, 1, rhoA, rhoB, vA - vB, r, omegaA + omegaB, r2, inv, F);
                    }
                    if constexpr (artificialOn)
                    {
                        pair += artificialViscosity(1, alphaC0h, rhoA, rhoB, vA - vB, r, inv, F);
                    }
                    dv += mB*pair;
                    fields_.dvdt[b] -= mA*pair;
                    if constexpr (heatOn)
                    {
                        const double q = conduction(1, rhoA, rhoB, kOil, kOil, TA, particles.T[b], F);
                        cpDT += mB*q;
                        fields_.dTdt[b] -= mA*q;
                    }
                    return;
                }
                // The dummy particle's volume is its lattice cell; its density
                // and pressure are the extrapolated ones.
                const double rhoB = fields_.solidDensity[b];
                const double mB = rhoB*particles.mass[b]/particles.rho[b];
                nearGear = nearGear || kindB == Kind::gear;
                if constexpr (heatOn)
                {
                    const double kB = solidKappa(kindB, b);
                    if (kB > 0)
                    {
                        // m_b/rho_b: the particle's volume, for walls too.
                        const double TB = kindB == Kind::wall && wallHeat == WallHeat::fixedTemperature
                                        ? fields_.ghostTemperature[b] : particles.T[b];
                        cpDT += conduction(particles.mass[b], rhoA, particles.rho[b], kOil, kB, TA, TB, F);
                    }
                }
                dv += pressureAcceleration(mB, pOverRho2A, fields_.pOverRho2[b], r, F);
                if constexpr (viscousOn)
                {
                    dv += viscous(strainRateOn, mB, rhoA, rhoB, vA - fields_.ghostVelocity[b], r, 2*omegaA,
                                  r2, inv, F);
                }
                if constexpr (artificialOn)
                {
                    dv += artificialViscosity(mB, alphaC0h, rhoA, rhoB, vA - vB, r, inv, F);
                }
            });
            fields_.dvdt[a] += dv;
            fields_.dTdt[a] += cpDT;
            fields_.nearGear[a] = nearGear;
        });
    };
    withConstants(fluidPass, mu > 0, strainRate, alphaC0h > 0, heat);
    #pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t a = fluid[k];
        fields_.dvdt[a] += g;
        fields_.dTdt[a] /= cpOil;
    }

    // The solids.
    const bool listed = !gearRank_.empty();  // a gear's inner pairs
    // Solid a's neighbours: where only the fluid adds (no conduction), its
    // fluid list (rank: its place among the solids near fluid), else the
    // cell search.
    constexpr std::size_t unranked = std::numeric_limits<std::size_t>::max();
    auto solidRates = [&](std::size_t rank, std::size_t a)
    {
        auto aroundSolid = [&](bool fluidOnly, auto&& f)
        {
            if (fluidOnly && rank != unranked) forEachFluidNearSolid(particles, rank, a, f);
            else cells_.forEachNeighbour(particles.x[a], f);
        };
        const Kind kindA = particles.kind[a];
        const double rhoA = particles.rho[a], TA = particles.T[a];
        // The fluid's force on it, where its kind's load is summed this step.
        const bool active = fields_.active[a] && (kindA == Kind::gear ? gearLoads : wallLoad);
        if (kindA == Kind::gear && (heat || active))
        {
            // Gear particles: conduction (within and between gears, with the
            // oil, and with walls that are not adiabatic), each gear of its
            // own material, and the fluid's force on them,
            // -m_f times the fluid's acceleration due to this particle.
            // Within its gear from the pair lists (pairGearParticles),
            // summed before this loop.
            const Material& materialA = gearMaterial[particles.body[a]];
            const double kA = materialA.kappa;
            double cpDT = heat && listed ? rigidSum_[gearNumber_[a]] : 0, couple = 0;
            Vector2 force = Vector2::Zero();
            if (!(listed && rigidOnly_[a])) aroundSolid(!heat, [&](std::size_t b, const Vector2& r)
            {
                const Kind kindB = particles.kind[b];
                if ((kindB == Kind::wall && kWall == 0) || b == a) return;
                if (listed && kindB == Kind::gear && particles.body[b] == particles.body[a]) return;
                const double r2 = r.squaredNorm();
                if (r2 >= support2) return;
                const double F = kernel_.gradFactor(std::sqrt(r2));
                if (kindB == Kind::fluid)
                {
                    const double mF = particles.mass[b], rhoF = particles.rho[b];
                    if (heat)
                    {
                        cpDT += conduction(mF, rhoA, rhoF, kA, kOil, TA, particles.T[b], F);
                    }
                    if (active) addLoad(force, couple, -mF*fluidAccelerationBySolid(b, a, r, r2, 1/(r2 + eta2), F), r);
                }
                else if (heat)
                {
                    cpDT += conduction(particles.mass[b], rhoA, particles.rho[b], kA, solidKappa(kindB, b), TA,
                                       particles.T[b], F);
                }
            });
            fields_.dTdt[a] = cpDT/materialA.Cp;
            fields_.fluidForce[a] = force;
            fields_.fluidCouple[a] = couple;
            fields_.dvdt[a] = Vector2::Zero();
        }
        else if (kindA == Kind::wall && (wallsConduct || active))
        {
            // A wall of gearProperties' own material: conduction with everything
            // within reach. Its own density is the material's (its mass
            // and rho fields hold the oil's for the pressure extrapolation).
            // And the fluid's force on it, when the wall load is asked for.
            double cpDT = 0, couple = 0;
            Vector2 force = Vector2::Zero();
            aroundSolid(!wallsConduct, [&](std::size_t b, const Vector2& r)
            {
                const double r2 = r.squaredNorm();
                if (r2 >= support2 || b == a) return;
                const Kind kindB = particles.kind[b];
                const double F = kernel_.gradFactor(std::sqrt(r2));
                if (wallsConduct)
                {
                    const double kB = kindB == Kind::fluid ? kOil : solidKappa(kindB, b);
                    cpDT += conduction(particles.mass[b], rhoWall, particles.rho[b], kWall, kB, TA,
                                       particles.T[b], F);
                }
                if (active && kindB == Kind::fluid)
                {
                    addLoad(force, couple, -particles.mass[b]*fluidAccelerationBySolid(b, a, r, r2, 1/(r2 + eta2), F), r);
                }
            });
            fields_.dTdt[a] = cpDT/cpWall;
            fields_.dvdt[a] = Vector2::Zero();
            fields_.fluidForce[a] = force;
            fields_.fluidCouple[a] = couple;
        }
        else
        {
            fields_.dvdt[a] = Vector2::Zero();
            fields_.dTdt[a] = 0;
            fields_.fluidForce[a] = Vector2::Zero();
            fields_.fluidCouple[a] = 0;
        }
    };
    // Conduction reaches every solid; without it only the solids of the
    // cells near the oil have work (a force), and the others keep what they
    // had. In the jet, whose gears are solid discs, the loop over them all
    // took a tenth of a flow step (perf). With neither heat nor a load this
    // step, no solid has work: a solid's velocity rate is always zero, its
    // temperature rate is used by heat steps alone (which compute it), and
    // checkRates sees the last one computed, finite when computed.
    const bool loads = gearLoads || wallLoad;
    if (heat)
    {
        if (listed)
        {
            // Each gear particle's conduction within its gear, in number
            // (x0) order, from the temperatures gathered so: the same sum in
            // the same order as the pair list. By particle, each pair read
            // two arrays scattered over the gears (half the jet's solids
            // loop); the gathered temperatures summed in the solids' loop
            // order took 2.4-2.5 ms a jet heat step against 2.0-2.1.
            const std::size_t gears = gearRank_.size();
            #pragma omp parallel for schedule(static)
            for (std::size_t g = 0; g < gears; ++g) gearT_[g] = particles.T[gearRank_[g]];
            #pragma omp parallel for schedule(static)
            for (std::size_t g = 0; g < gears; ++g)
            {
                double cpDT = 0;
                for (std::size_t k = rigidBegin_[g]; k < rigidBegin_[g + 1]; ++k)
                {
                    cpDT += rigidFactor_[k]*(gearT_[g] - gearT_[rigidOther_[k]]);
                }
                rigidSum_[g] = cpDT;
            }
        }
        requireCurrentSort(particles, false);
        const std::size_t solids = solidIndex_.size();
        #pragma omp parallel for schedule(dynamic, 128)
        for (std::size_t k = 0; k < solids; ++k) solidRates(unranked, solidIndex_[k]);
    }
    else if (loads)
    {
        forEachSolidNearFluid(particles, true, solidRates);
    }
    if (!loads) return;

    // Loads per gear, summed in particle order: the same bits on any number
    // of threads. Only solids near the oil carry a force, and
    // solidsNearFluid_ is in particle order (the others' zeros would add
    // nothing).
    if (gearLoads)
    {
        for (std::size_t k = 0; k < gearLoads_.size(); ++k)
        {
            gearLoads_[k] = GearLoad{};
            gearLoads_[k].omega = scene_.gears[k].angularVelocity(time_);
        }
    }
    if (wallLoad) wallLoad_ = GearLoad{};
    forEachSolidNearFluid(particles, false, [&](std::size_t, std::size_t i)
    {
        const Vector2& f = fields_.fluidForce[i];
        if (particles.kind[i] == Kind::wall)
        {
            if (!wallLoad) return;
            wallLoad_.force += f;
            wallLoad_.torque += cross(particles.x[i], f) + fields_.fluidCouple[i];
            return;
        }
        if (!gearLoads) return;
        GearLoad& load = gearLoads_[particles.body[i]];
        load.force += f;
        load.torque += cross(particles.x[i] - scene_.gears[particles.body[i]].centre, f)
                     + fields_.fluidCouple[i];
    });
}

void LeapFrog::requestGearLoads(LoadsDue due)
{
    gearLoadRequests_.push_back(std::move(due));
}

void LeapFrog::requestWallLoad(LoadsDue due)
{
    wallLoadRequests_.push_back(std::move(due));
}

void LeapFrog::requireLoadsOf(long index, long summedAt)
{
    if (index == summedAt) return;
    throw FatalError("the fluid's loads of step " + std::to_string(index) + " were not summed "
                     "(an output reads them at a step it did not ask for)", {},
                     "this is a gearSPH bug; please report it with the case");
}

const std::vector<GearLoad>& LeapFrog::gearLoads(long index) const
{
    requireLoadsOf(index, gearLoadsIndex_);
    return gearLoads_;
}

const GearLoad& LeapFrog::wallLoad(long index) const
{
    requireLoadsOf(index, wallLoadIndex_);
    return wallLoad_;
}

void recordFluidAtStart(const ParticleSet& particles, TimeState& state)
{
    state.entry(fluidAtStartKey) = static_cast<double>(particles.count(Kind::fluid));
    double mass = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] == Kind::fluid) mass += particles.mass[i];
    }
    state.entry(fluidMassAtStartKey) = mass;
}

std::optional<AxialLeak> axialLeak(const TimeState& state)
{
    const auto mass = state.extra.find(leakedMassKey);
    if (mass == state.extra.end()) return std::nullopt;
    const auto start = state.extra.find(fluidMassAtStartKey);
    return AxialLeak{mass->second, state.extra.at(leakedHeatKey),
                     start == state.extra.end() ? 0.0 : start->second};
}

std::optional<FluidBalance> fluidBalance(const ParticleSet& particles, const TimeState& state)
{
    const auto start = state.extra.find(fluidAtStartKey);
    if (start == state.extra.end()) return std::nullopt;
    auto counter = [&](const char* key)
    {
        const auto found = state.extra.find(key);
        return found == state.extra.end() ? 0.0 : found->second;
    };
    return FluidBalance{start->second, counter(jetInsertedKey), counter(removedKey),
                        static_cast<double>(particles.count(Kind::fluid))};
}

std::vector<FluidReturn> fluidReturns(const TimeState& state)
{
    std::vector<FluidReturn> found;
    for (const auto& [solids, countKey, deepestKey] :
         {std::tuple{"gears", returnedKey, deepestReturnKey},
          std::tuple{"tank walls", wallReturnedKey, deepestWallReturnKey}})
    {
        const auto count = state.extra.find(countKey);
        if (count != state.extra.end()) found.push_back({solids, count->second, state.extra.at(deepestKey)});
    }
    return found;
}

std::optional<DensityExtremes> densityExtremes(const TimeState& state)
{
    const auto variation = state.extra.find(largestVariationKey);
    const auto compression = state.extra.find(largestCompressionKey);
    if (variation == state.extra.end() || compression == state.extra.end()) return std::nullopt;
    return DensityExtremes{variation->second, compression->second};
}

std::vector<FluidRemoval> fluidRemovals(const TimeState& state)
{
    std::vector<FluidRemoval> found;
    for (const auto& [why, key] : {std::pair{"squeezed out of the mesh", squeezedKey},
                                   std::pair{"removed as expanded beyond maxExpansion", expandedKey},
                                   std::pair{"emptied by the axial leak", emptiedKey}})
    {
        const auto count = state.extra.find(key);
        if (count != state.extra.end()) found.push_back({why, count->second});
    }
    return found;
}

double LeapFrog::chooseDeltaT(const ParticleSet& particles, double maxDeltaT,
                              double previousMaxAcceleration)
{
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    double vMax2 = 0, rhoVariation = 0, compression = 0;
    #pragma omp parallel for schedule(static) reduction(max: vMax2, rhoVariation, compression)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t i = fluid[k];
        vMax2 = std::max(vMax2, particles.v[i].squaredNorm());
        const double variation = particles.rho[i]/eos_.rho0 - 1;
        rhoVariation = std::max(rhoVariation, std::abs(variation));
        compression = std::max(compression, variation);
    }
    diagnostics_.maxSpeed = std::sqrt(vMax2);
    diagnostics_.maxDensityVariation = rhoVariation;
    diagnostics_.maxCompression = compression;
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
    // The fluid's rates, and the gears' in a heat step: a gear's density
    // never changes and its velocity rate is zero, and computeRates
    // computes its temperature rate in heat steps alone. Walls are not
    // checked. From the sort's lists: a test of every particle's kind, in
    // the jet mostly solids, took a twentieth of its steps (perf).
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    const std::size_t fluidCount = fluid.size();
    const std::size_t count = fluidCount + (heatDeltaT_ > 0 ? gearIndex_.size() : 0);
    auto ratesFinite = [&](std::size_t i)
    {
        return std::isfinite(fields_.dvdt[i].squaredNorm()) && std::isfinite(particles.rho[i])
            && std::isfinite(fields_.dTdt[i]);
    };
    double aMax2 = 0;
    bool finite = true;
    #pragma omp parallel for schedule(static) reduction(max: aMax2) reduction(&&: finite)
    for (std::size_t k = 0; k < count; ++k)
    {
        const std::size_t i = k < fluidCount ? fluid[k] : gearIndex_[k - fluidCount];
        finite = finite && ratesFinite(i);
        if (k < fluidCount) aMax2 = std::max(aMax2, fields_.dvdt[i].squaredNorm());
    }
    if (finite) return std::sqrt(aMax2);
    const std::size_t n = particles.size();
    for (std::size_t i = 0; i < n; ++i)
    {
        if (particles.kind[i] == Kind::wall || ratesFinite(i)) continue;
        std::ostringstream what;
        what << "the rates of " << kindName(particles.kind[i]) << " particle " << i << " at ("
             << particles.x[i][0] << ", " << particles.x[i][1] << ") are not finite at t = "
             << time_ << " s";
        throw NonFiniteRates(what.str(), {}, "the scene is unstable: reduce maxCo or "
            "deltaT, raise c0, or refine dx where particles are squeezed");
    }
    return std::sqrt(aMax2);
}

void LeapFrog::moveSolids(ParticleSet& particles, double t, GearSet which)
{
    if (scene_.gears.empty()) return;
    gearsPlacedAt_ = t;
    for (std::size_t k = 0; k < scene_.gears.size(); ++k)
    {
        const double angle = scene_.gears[k].angle(t);
        gearPoses_[k].rotation << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
        gearPoses_[k].omega = scene_.gears[k].angularVelocity(t);
    }
    auto place = [&](std::size_t i)
    {
        const int body = particles.body[i];
        const Vector2& centre = scene_.gears[body].centre;
        // Rotating the reference position: no drift over many turns.
        const Vector2 r = gearPoses_[body].rotation*(particles.x0[i] - centre);
        particles.x[i] = centre + r;
        particles.v[i] = gearPoses_[body].omega*perpendicular(r);
    };
    // In a step the last sort's lists of them (feedJet's fluid after them
    // changes nothing): a test of every particle's kind, in cell order,
    // mispredicts. One loop for both lists, so that a particle gets the
    // same bits from either.
    if (which != GearSet::all)
    {
        requireCurrentSort(particles, false);
        const std::vector<std::uint32_t>& list = which == GearSet::moved ? movedGears_ : unmovedGears_;
        #pragma omp parallel for schedule(static)
        for (std::size_t k = 0; k < list.size(); ++k) place(list[k]);
        gearsLag_ = which == GearSet::moved && !unmovedGears_.empty();
        return;
    }
    gearsLag_ = false;
    const std::size_t n = particles.size();
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
    {
        if (particles.kind[i] == Kind::gear) place(i);
    }
}

void LeapFrog::placeGears(ParticleSet& particles)
{
    if (!gearsLag_) return;
    // The sort's list of them, unless a caller has added or removed
    // particles since (then every particle's kind is tested).
    const bool listed = fluidIndexed_ == particles.size();
    moveSolids(particles, gearsPlacedAt_, listed ? GearSet::unmoved : GearSet::all);
}

double LeapFrog::unmovedGearsMoved2(double t) const
{
    if (unmovedGears_.empty()) return 0;
    double moved2 = 0;
    for (std::size_t g = 0; g < scene_.gears.size(); ++g)
    {
        // A point at radius r turned by a moved 2 r sin(a/2): no particle
        // left behind is farther out than the gear's farthest.
        const double turn = std::abs(scene_.gears[g].angle(t) - angleAtSort_[g]);
        const double chord = 2*gearRadius_[g]*std::sin(0.5*turn);
        moved2 = std::max(moved2, chord*chord);
    }
    return moved2;
}

// Where two teeth squeeze oil through a gap narrower than dx, the dummy
// particles' pressure cannot always hold a fluid particle out (it is pushed
// by the fluid behind it and by both flanks at once). Such a particle is put
// back on the outline where it went in, with the gear's velocity there plus
// its own tangential slip: a collision with the tooth, without bounce. One
// that lands in the other gear has no room left between the teeth: in the
// gearbox it has gone out axially, and removeEscaped takes it (as leaked
// where the pair leaks).
void LeapFrog::returnFluidFromGears(ParticleSet& particles, double t, double drift)
{
    diagnostics_.returnedThisStep = 0;
    diagnostics_.deepestReturn = 0;
    if (scene_.gears.empty()) return;
    const std::size_t n = particles.size();
    const double outside = 1e-3*scene_.dx;
    // Only fluid with a gear particle within the support in the momentum
    // pass (StepFields::nearGear) can have reached a gear's solid, every
    // point of which lies within dx of its particles, while the step has
    // moved oil and teeth less than the support less 1.5 dx towards each
    // other (a few hundredths of the support at the acoustic limit); else,
    // a step of a fixed deltaT too long, every fluid particle is tested.
    double teeth = 0;
    for (const Gear& gear : scene_.gears)
    {
        teeth = std::max(teeth, std::abs(gear.angle(t) - gear.angle(time_))*gear.shape.tipRadius());
    }
    const bool nearGearOnly = drift + teeth < kernel_.support() - 1.5*scene_.dx;
    std::size_t returned = 0;
    double deepest = 0;
    refill(sealed_, n, 0);
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    #pragma omp parallel for schedule(static) reduction(+:returned) reduction(max:deepest)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t i = fluid[k];
        if (nearGearOnly && !fields_.nearGear[i]) continue;
        for (std::size_t g = 0; g < scene_.gears.size(); ++g)
        {
            const Gear& gear = scene_.gears[g];
            const double tip = gear.shape.tipRadius();
            if ((particles.x[i] - gear.centre).squaredNorm() > tip*tip) continue;
            const Vector2 p = gear.toGearFrame(particles.x[i], t);
            const std::optional<GearSolid::Intrusion> in = gearSolids_[g].intrusion(p);
            if (!in) continue;
            // Deeper than 4 dx: left for the intrusion count to report.
            if (!in->surface) break;
            const Vector2 c = *in->surface;
            const Vector2 out = (c - p).normalized();
            deepest = std::max(deepest, (c - p).norm());
            ++returned;
            particles.x[i] = gear.toWorld(c + outside*out, t);
            const Vector2 normal = gear.toWorld(out, t) - gear.toWorld(Vector2::Zero(), t);
            const Vector2 wall = gear.angularVelocity(t)*perpendicular(particles.x[i] - gear.centre);
            Vector2 relative = particles.v[i] - wall;
            const double inward = relative.dot(normal);
            if (inward < 0) relative -= inward*normal;
            particles.v[i] = wall + relative;
            for (std::size_t other = 0; other < scene_.gears.size(); ++other)
            {
                if (other != g && gearSolids_[other].contains(particles.x[i], t))
                    sealed_[i] = std::max<char>(sealed_[i], leaksBetween(g, other) ? 2 : 1);
            }
            break;
        }
    }
    diagnostics_.returnedThisStep = returned;
    diagnostics_.deepestReturn = deepest;
}

// The tank's dummy particles hold the oil off its walls by pressure, but a
// thin fast film (the full-resolution jet run: oil at 3.5 m/s spreading
// over the floor) can still cross one within a step. Such a particle is put
// back on the face of the wall it came through (Tank::putOutOfWall) with
// the velocity into the wall removed: a collision without bounce, as for
// the gears.
void LeapFrog::returnFluidFromTankWalls(ParticleSet& particles, double dt)
{
    diagnostics_.wallReturnedThisStep = 0;
    diagnostics_.deepestWallReturn = 0;
    if (!scene_.tank) return;
    const Tank& tank = *scene_.tank;
    const double inside = 1e-3*scene_.dx;
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    std::size_t returned = 0;
    double deepest = 0;
    #pragma omp parallel for schedule(static) reduction(+:returned) reduction(max:deepest)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t i = fluid[k];
        if (!tank.behindWall(particles.x[i])) continue;
        // Where it was before this step's drift x += dt v (less any shift).
        const Vector2 from = particles.x[i] - dt*particles.v[i];
        deepest = std::max(deepest, tank.putOutOfWall(particles.x[i], particles.v[i], from, inside));
        ++returned;
    }
    diagnostics_.wallReturnedThisStep = returned;
    diagnostics_.deepestWallReturn = deepest;
}

void LeapFrog::feedJet(ParticleSet& particles, TimeState& state, double dt)
{
    diagnostics_.insertedThisStep = 0;
    if (!scene_.jet) return;
    const Jet& jet = *scene_.jet;
    const double dx = scene_.dx;
    auto top = state.extra.find(jetTopRowKey);
    double topRow = top == state.extra.end() ? 0.5*dx : top->second;
    topRow += jet.speed*dt;
    double& inserted = state.entry(jetInsertedKey);
    // A new row whenever the top row has moved one spacing (model.md §6).
    const int rowParticles = jetRowParticles(jet, dx);
    while (topRow >= 1.5*dx)
    {
        topRow -= dx;
        for (int j = 0; j < rowParticles; ++j)
        {
            particles.add(jetRowPoint(jet, topRow, dx, j), jet.speed*jet.direction, eos_.rho0,
                          jet.temperature, eos_.rho0*dx*dx, Kind::fluid, -1);
            fluidIndex_.push_back(static_cast<std::uint32_t>(particles.size() - 1));
            ++fluidIndexed_;
            ++diagnostics_.insertedThisStep;
        }
    }
    state.entry(jetTopRowKey) = topRow;
    inserted += diagnostics_.insertedThisStep;
    if (diagnostics_.insertedThisStep > 0) neighboursWanted_ = true;
}

template<class EachFluid>
std::pair<int, int> LeapFrog::gearsWithinReach(const ParticleSet& particles, std::size_t a,
                                               EachFluid&& eachFluid) const
{
    const double support2 = kernel_.support()*kernel_.support();
    std::pair<int, int> gears{-1, -1};
    cells_.forEachNeighbour(particles.x[a], [&](std::size_t b, const Vector2& r)
    {
        const double r2 = r.squaredNorm();
        if (r2 >= support2) return;
        if (particles.kind[b] == Kind::fluid) eachFluid(b, r2);
        if (gears.second >= 0 || particles.kind[b] != Kind::gear) return;
        if (gears.first < 0) gears.first = particles.body[b];
        else if (particles.body[b] != gears.first) gears.second = particles.body[b];
    });
    return gears;
}

double LeapFrog::outsidePressure(const Vector2& x) const
{
    return poolSurface_ ? hydrostaticPressure(x, *poolSurface_) : eos_.background;
}

bool LeapFrog::leaksBetween(int gear, int other) const
{
    return axialLeak_ && scene_.gears[gear].faceWidth && scene_.gears[other].faceWidth;
}

std::optional<double> LeapFrog::leakedDensity(const ParticleSet& particles, std::size_t a,
                                              double dt) const
{
    // Only oil between two gears' tip circles can be sealed by their teeth:
    // a cheap test before the neighbour search.
    int near = 0;
    for (const Gear& gear : scene_.gears)
    {
        const double reach = gear.shape.tipRadius() + kernel_.support();
        near += gear.faceWidth && (particles.x[a] - gear.centre).squaredNorm() < reach*reach;
    }
    if (near < 2) return std::nullopt;
    // The pocket's pressure drives the flow, not one particle's: the
    // fluid's kernel average (Shepard; each particle's own, noisier, stopped
    // the paper-speed pools sooner: README, "Hard cases").
    double sumPW = 0, sumW = 0;
    const auto [first, second] = gearsWithinReach(particles, a, [&](std::size_t j, double r2)
    {
        const double vw = particles.mass[j]/particles.rho[j]*kernel_.w(std::sqrt(r2));
        sumPW += vw*particles.p[j];
        sumW += vw;
    });
    if (second < 0 || !leaksBetween(first, second)) return std::nullopt;
    const double b = std::min(*scene_.gears[first].faceWidth, *scene_.gears[second].faceWidth);
    const double pOut = outsidePressure(particles.x[a]);
    const double excess = sumPW/sumW - pOut;
    const double rho = particles.rho[a];
    const double rhoOut = eos_.density(pOut);
    // Never past the outside's density (the leak only relieves): out of a
    // closing pocket, into an opening one, exact for the step's rate.
    const double rate = 2*std::sqrt(2*std::abs(excess)/rho)/b;
    if (excess > 0 && rho > rhoOut) return std::max(rhoOut, rho*std::exp(-rate*dt));
    if (excess < 0 && rho < rhoOut) return std::min(rhoOut, rho*std::exp(rate*dt));
    return std::nullopt;
}

std::size_t LeapFrog::leakAxially(ParticleSet& particles, double dt)
{
    const std::size_t n = particles.size();
    refill(leakedDensity_, n, 0.0);
    massBeforeLeak_.resize(n);
    std::size_t leaking = 0;
    // Every pocket's pressure from the densities before any leak of the
    // step; then each particle's own.
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    #pragma omp parallel for schedule(static) reduction(+: leaking)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t i = fluid[k];
        if (const std::optional<double> rho = leakedDensity(particles, i, dt))
        {
            leakedDensity_[i] = *rho;
            ++leaking;
        }
    }
    if (leaking == 0) return 0;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
    {
        if (leakedDensity_[i] == 0) continue;
        const double kept = leakedDensity_[i]/particles.rho[i];
        massBeforeLeak_[i] = particles.mass[i];
        particles.mass[i] *= kept;
        particles.rho[i] = leakedDensity_[i];
        particles.p[i] = eos_.pressure(particles.rho[i]);
    }
    return leaking;
}

std::string LeapFrog::axialLeakReason() const
{
    const auto toothed = std::count_if(scene_.gears.begin(), scene_.gears.end(),
                                       [](const Gear& g) { return !g.shape.isCylinder(); });
    if (!axialLeak_ && toothed < 2) return "";
    if (!axialLeak_)
    {
        return "No axial leak: no two gears have a faceWidth in system/gearDict, so oil sealed "
               "between meshing teeth can only be squeezed out in the plane";
    }
    std::ostringstream why;
    why << "Axial leak: oil within reach of two gears flows across the narrower faceWidth (";
    bool firstGear = true;
    for (const Gear& gear : scene_.gears)
    {
        if (!gear.faceWidth) continue;
        why << (firstGear ? "" : ", ") << gear.name << " " << *gear.faceWidth << " m";
        firstGear = false;
    }
    why << ") at sqrt(2 |p - p_out|/rho) through both ends, out where p > p_out, in where "
           "p < p_out; p_out is ";
    if (poolSurface_) why << "the pool's hydrostatic pressure below its surface at height " << *poolSurface_ << " m";
    else why << "the ambient (no pool)";
    return why.str();
}

void LeapFrog::removeEscaped(ParticleSet& particles, TimeState& state)
{
    const std::size_t n = particles.size();
    refill(remove_, n, 0);
    std::size_t removed = 0;
    const Periodicity& periodic = scene_.sph.periodicity;
    std::size_t squeezed = 0, expanded = 0, emptied = 0;
    const double squeezeFrom = 0.5*scene_.sph.maxDensityVariation;
    const double rhoMin = scene_.sph.maxExpansion ? eos_.rho0*(1 - *scene_.sph.maxExpansion) : 0;
    // A particle the leak has nearly emptied weighs next to nothing in its
    // neighbours' sums: it goes, and what it held counts as leaked, as does
    // what a particle sealed between the teeth of a leaking pair held.
    const double massMin = axialLeak_ ? 0.1*eos_.rho0*scene_.dx*scene_.dx : 0;
    const std::vector<std::uint32_t>& fluid = fluidParticles(particles);
    #pragma omp parallel for schedule(static) reduction(+: removed, squeezed, expanded, emptied)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t i = fluid[k];
        const Vector2& x = particles.x[i];
        for (int d = 0; d < 2; ++d)
        {
            if (!periodic.periodic[d] && (x[d] < domainMin_[d] || x[d] > domainMax_[d]))
            {
                remove_[i] = 1;
            }
        }
        // Without the axial leak a 2D model has no way out for oil sealed
        // in a pocket that two meshing teeth close (in the gearbox it
        // leaves axially, across the face width). Such a particle,
        // compressed past half the stop bound with particles of both gears
        // within reach, is taken out as squeezed out of the mesh; oil that
        // can flow away (into a pool) never gets so compressed. Where the
        // pair leaks (not while settling) the leak is the way out.
        if (!remove_[i] && particles.rho[i] > eos_.rho0*(1 + squeezeFrom))
        {
            const auto [first, second] = gearsWithinReach(particles, i, [](std::size_t, double) {});
            if (second >= 0 && !(settling_.empty() && leaksBetween(first, second)))
            {
                remove_[i] = 1;
                ++squeezed;
            }
        }
        if (!remove_[i] && i < sealed_.size() && sealed_[i])
        {
            remove_[i] = sealed_[i];
            ++squeezed;
        }
        if (!remove_[i] && particles.rho[i] < rhoMin)
        {
            remove_[i] = 1;
            ++expanded;
        }
        if (!remove_[i] && particles.mass[i] < massMin)
        {
            remove_[i] = 2;
            ++emptied;
        }
        removed += remove_[i] != 0;
    }
    sealed_.clear();  // this step's verdict is in remove_
    diagnostics_.removedThisStep = removed;
    diagnostics_.squeezedThisStep = squeezed;
    if (squeezed > 0) state.entry(squeezedKey) += squeezed;
    if (expanded > 0) state.entry(expandedKey) += expanded;
    if (emptied > 0) state.entry(emptiedKey) += emptied;
    if (axialLeak_ && squeezed + emptied > 0)
    {
        countLeak(state, particles, scene_.oil.Cp,
                  [&](std::size_t i) { return remove_[i] == 2 ? particles.mass[i] : 0.0; });
    }
    if (removed == 0) return;
    placeGears(particles);  // while the sort's lists of them hold
    particles.removeIf(remove_);
    fluidIndexed_ = std::numeric_limits<std::size_t>::max();  // till the next sort
    neighboursWanted_ = true;
    auto keepUnremoved = [&](auto& perParticle)
    {
        if (perParticle.empty()) return;
        std::size_t k = 0;
        for (std::size_t i = 0; i < n; ++i) if (!remove_[i]) perParticle[k++] = perParticle[i];
        perParticle.resize(k);
    };
    keepUnremoved(settling_);
    if (!gearNumber_.empty()) gearNumber_.resize(n, -1);  // feedJet's fluid since the sort
    keepUnremoved(gearNumber_);
    state.entry(removedKey) += removed;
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
    const auto kept = state.extra.find(maxAccelerationKey);
    const double unlimited = std::numeric_limits<double>::infinity();
    double dt = chooseDeltaT(particles, adjustTimeStep ? maxDeltaT : unlimited,
                             kept == state.extra.end() ? 0 : kept->second);
    diagnostics_.stableDeltaT = dt;
    if (!adjustTimeStep) dt = std::min(fixedDeltaT, maxDeltaT);
    if (settling_.empty() && densityExtremesKept_)
    {
        double& variation = state.entry(largestVariationKey);
        double& compression = state.entry(largestCompressionKey);
        variation = std::max(variation, diagnostics_.maxDensityVariation);
        compression = std::max(compression, diagnostics_.maxCompression);
    }

    // Symplectic Euler (the paper's leap-frog with rho, v and T half a step
    // from x): density first, then velocity from the new pressure, then
    // positions from the new velocity. Updating rho and v from the same
    // old state instead would amplify every sound wave a little each step.
    const std::size_t n = particles.size();
    const bool settling = !settling_.empty();
    // What a step whose rates are not finite puts back (with the fluid's rho).
    const auto heatElapsed = state.extra.find(heatElapsedKey);
    const double heatElapsedAtStart = heatElapsed == state.extra.end() ? 0 : heatElapsed->second;
    heatDeltaT_ = heatDeltaT(state, dt, settling);
    computeDensityRates(particles, state.deltaT0);
    rhoAtStepStart_.resize(n);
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
    const std::size_t leakingParticles = axialLeak_ && !settling ? leakAxially(particles, dt) : 0;
    const auto t2 = Clock::now();
    extrapolateToSolids(particles, time_);
    if (strainRateViscosity_) computeVorticity(particles);
    const auto t3 = Clock::now();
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
        for (const std::size_t i : fluid)
        {
            particles.rho[i] = rhoAtStepStart_[i];
            particles.p[i] = eos_.pressure(particles.rho[i]);
            if (leakingParticles > 0 && leakedDensity_[i] != 0) particles.mass[i] = massBeforeLeak_[i];
        }
        if (heatElapsed == state.extra.end()) state.extra.erase(heatElapsedKey);
        else heatElapsed->second = heatElapsedAtStart;
        throw;
    }
    state.entry(maxAccelerationKey) = maxAcceleration;
    if (gearLoadsDue_) gearLoadsIndex_ = index;
    if (wallLoadDue_) wallLoadIndex_ = index;
    if (leakingParticles > 0)
    {
        countLeak(state, particles, scene_.oil.Cp, [&](std::size_t i)
        {
            return leakedDensity_[i] == 0 ? 0.0 : massBeforeLeak_[i] - particles.mass[i];
        });
    }
    const auto t4 = Clock::now();
    timings_.neighbours += seconds(t0, t1);
    timings_.rates += seconds(t1, t2) + seconds(t3, t4);
    timings_.solids += seconds(t2, t3);

    const double heatDt = heatDeltaT_;
    const bool heat = heatDt > 0;
    const Jet* jet = scene_.jet && !settling ? &*scene_.jet : nullptr;
    const double inletLength = jet ? jet->inletRows*scene_.dx : 0;
    const Periodicity& periodic = scene_.sph.periodicity;
    // The fluid's largest speed, not each particle's: stagnation points,
    // where particles clump, would get no shift (Sun et al. 2017).
    const double shiftingAhVdt = scene_.sph.particleShifting*kernel_.h()*diagnostics_.maxSpeed*dt;
    // sum_b V_b r_ab . grad W_ab is 2 inside 2D fluid and about 1 at its
    // surface; 1.5 is the usual threshold between (Lind et al. 2012).
    constexpr double freeSurfaceDivergence = 1.5;
    if (heat) advanceTemperatures(particles, heatDt);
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
    if (!settling)
    {
        moveSolids(particles, time_ + dt, GearSet::moved);
        // The farthest the fluid can have drifted, from its largest speed
        // at the step's start and its largest acceleration; with shifting,
        // which moves it besides, no bound (every fluid particle is tested).
        const double speed = std::max(diagnostics_.maxSpeed + dt*maxAcceleration,
                                      jet ? jet->speed : 0.0);  // the inlet zone's
        const double drift = shiftingAhVdt > 0 ? std::numeric_limits<double>::infinity() : speed*dt;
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
    advanceTemperatures(particles, heatDeltaT_);
}

double LeapFrog::heatDeltaT(TimeState& state, double dt, bool settling) const
{
    if (!scene_.sph.heatTransfer || settling) return 0;
    const int interval = scene_.sph.heatInterval;
    if (interval == 1) return dt;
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
        settling_[i] = particles.kind[i] == Kind::fluid && particles.v[i].squaredNorm() == 0;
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

LeapFrog::SolidIntrusion LeapFrog::fluidInsideSolids(const ParticleSet& particles, double t) const
{
    SolidIntrusion found;
    auto record = [&](double depth, const std::string& solid)
    {
        ++found.count;
        if (depth > found.deepest || found.solid.empty())
        {
            found.deepest = depth;
            found.solid = solid;
        }
    };
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] != Kind::fluid) continue;
        const Vector2& x = particles.x[i];
        if (scene_.tank && scene_.tank->behindWall(x))
        {
            record(scene_.tank->depthBehindWall(x), "tank wall");
            continue;
        }
        for (std::size_t g = 0; g < scene_.gears.size(); ++g)
        {
            const Gear& gear = scene_.gears[g];
            const std::optional<GearSolid::Intrusion> in = gearSolids_[g].intrusion(gear.toGearFrame(x, t));
            if (!in) continue;
            record(in->depth, gear.name);
            break;
        }
    }
    return found;
}

std::string LeapFrog::describeMostCompressed(const ParticleSet& particles) const
{
    std::size_t a = particles.size();
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        const bool denser = a == particles.size() || particles.rho[i] > particles.rho[a];
        if (particles.kind[i] == Kind::fluid && denser) a = i;
    }
    if (a == particles.size()) return "no fluid";
    // Every particle, not the cell list: particles may have been removed
    // since the last sort, and this runs once, as the run stops.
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
    what << "in the state written, the most compressed is fluid particle " << a << " at ("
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
         << " m/s, which compresses by about " << strikeOvershoot << " strike/c0: within maxDensityVariation "
         << scene_.sph.maxDensityVariation << " it needs c0 >= "
         << soundSpeedHolding(strike, scene_.sph.maxDensityVariation) << " m/s";
    return what.str();
}

}  // namespace gearSPH
