#pragma once
// Private to the LeapFrog*.C files: what more than one of them needs. A
// vector helper, the axial leak's count and its keys, and the loops the
// passes run over neighbours and strips (LeapFrog's member templates).

#include "sph/LeapFrog.H"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gearSPH
{

namespace leapFrogInternal
{

// The mass and heat content [J/m] the axial leak has taken since t = 0.
inline constexpr const char* leakedMassKey = "axialLeak.mass";
inline constexpr const char* leakedHeatKey = "axialLeak.heat";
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

}  // namespace leapFrogInternal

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
    const std::uint64_t pass = ++stripPass_;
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

}  // namespace gearSPH
