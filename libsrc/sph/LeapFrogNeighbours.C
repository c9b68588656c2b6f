// LeapFrog's neighbour search: the sort by cell, the Verlet candidates and
// the strips of cell rows the fluid passes run by, and the gears' own pair
// lists for conduction within a gear.

#include "sph/LeapFrog.H"
#include "sph/LeapFrogInternal.H"
#include "particles/Buffers.H"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

namespace gearSPH
{

using namespace leapFrogInternal;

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
    // A list's place is 32 bits, rank times its capacity: 107 million
    // particles, some 90 GB (1 KiB a particle at most, benchmarks).
    constexpr std::size_t most = std::numeric_limits<std::uint32_t>::max()/std::max(candidateCapacity, listCapacity);
    if (particles.size() > most)
    {
        throw FatalError(std::to_string(particles.size()) + " particles: the solver's neighbour lists hold at most "
                         + std::to_string(most), {}, "coarsen dx in system/particleGenDict");
    }
    const std::vector<std::size_t>& order = cells_.build(particles.x);
    particles.permute(order);
    if (!settling_.empty()) permuteField(settling_, order);
    fields_.resize(particles.size(), scene_.sph.particleShifting > 0, strainRateViscosity_);
    const std::size_t n = particles.size();
    // The passes of a sort (indexByKind's, listSolidsNearFluid's,
    // resetSortedFields') run on every thread, each over about the chunk of
    // the particles it permuted: on one thread they read what the other
    // threads had just written, and took longer on two threads than on one.
    const std::size_t fluid = indexByKind(particles);
    for (std::size_t g = 0; g < scene_.gears.size(); ++g) angleAtSort_[g] = scene_.gears[g].angle(gearsPlacedAt_);
    fluidIndexed_ = n;
    const std::size_t nearFluid = listSolidsNearFluid();
    solidFluid_.resize(nearFluid*solidFluidCapacity);
    solidFluidCount_.resize(nearFluid);
    solidFluidListed_ = false;
    solidPressuresStale_ = true;
    resetSortedFields(particles);
    followGearParticles(particles, order);
    listed_.resize(fluid*listCapacity);
    listedF_.resize(fluid*listCapacity);
    listedCount_.resize(fluid);
    cutStrips(n, fluid);
    listedBegin_.resize(fluid);

    candidates_.resize(fluid*candidateCapacity);
    candidateCount_.resize(fluid);
    candidateBegin_.resize(fluid);
    candidatesListed_ = false;
}

std::size_t LeapFrog::indexByKind(const ParticleSet& particles)
{
    const std::size_t n = particles.size();
    fluidBefore_.resize(n + 1);
    fluidBefore_[0] = 0;
    if (lagRigidOnly_) markRigidOnly(particles);
    auto moved = [&](std::size_t i) { return !lagRigidOnly_ || !rigidOnly_[i]; };
    return scanInChunks<4>(n,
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
}

std::size_t LeapFrog::listSolidsNearFluid()
{
    const std::size_t cells = cells_.cellCount();
    refill(cellNearFluid_, cells, 0);
    return scanInChunks<1>(cells,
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
}

void LeapFrog::resetSortedFields(const ParticleSet& particles)
{
    const std::size_t n = particles.size();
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
}

void LeapFrog::cutStrips(std::size_t n, std::size_t fluid)
{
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
        stripDone_ = std::vector<std::atomic<std::uint64_t>>(room);
        stripPass_ = 0;
    }
    weighStrips([&](std::size_t b, std::size_t e) { return fluidBefore_[e] - fluidBefore_[b]; });
    refill(opensStrip_, fluid, 0);
    for (int k = 0; k < strips; ++k)
    {
        if (fluidBefore_[strips_[k + 1]] > fluidBefore_[strips_[k]]) opensStrip_[fluidBefore_[strips_[k]]] = 1;
    }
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

bool LeapFrog::fluidNear(int c) const
{
    bool any = false;
    cells_.forEachRangeAround(c, [&](std::size_t b, std::size_t e)
    {
        any = any || fluidBefore_[e] > fluidBefore_[b];
    });
    return any;
}

}  // namespace gearSPH
