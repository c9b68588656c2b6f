#pragma once
// The particles of t = 0, laid from particleGen's inputs in the order of
// particleGen.C's list (walls, gears, jet, regions, pool), each kind kept
// clear of those laid before it, and the resting fluid near the gears then
// packed against them.

#include "ParticleGenInputs.H"

#include "geometry/GearParticles.H"
#include "geometry/PointGrid.H"
#include "particles/ParticleSet.H"
#include "sph/Kernel.H"
#include "sph/ParticlePacking.H"

#include <cstddef>
#include <optional>
#include <vector>

namespace gearSPH::particleGen
{

// A region's sites, as laid.
struct RegionCount
{
    std::size_t count = 0;
    std::size_t overlapped = 0;   // within dx/2 of an earlier particle
    std::size_t keptOut = 0;      // fluid: in a gear or within the clearance (keptOut)
    double mass = 0;              // [kg/m]
};

// What was laid, for the log.
struct LaidCounts
{
    std::size_t jet = 0;
    std::vector<RegionCount> regions;  // in file order
    std::size_t pool = 0;
    std::size_t poolDropped = 0;  // sites kept out (keptOut, a gap narrower than dx) or moved onto another
    std::size_t poolMoved = 0;    // sites moved out to dx/2 from a gear's outline
    std::size_t packed = 0;       // resting fluid packed against the gears
    std::size_t heldBySurface = 0;  // region fluid near a gear held: its reach not filled
    PackingResult packing;
};

class ParticleLaying
{
public:
    explicit ParticleLaying(const ParticleGenInputs& in);
    // It keeps the inputs it was laid from: they must outlive it.
    explicit ParticleLaying(const ParticleGenInputs&&) = delete;

    const ParticleSet& particles() const { return particles_; }
    // By body id.
    const std::vector<GearParticles>& gearPoints() const { return gearPoints_; }
    const LaidCounts& counts() const { return counts_; }

private:
    void laySolids();
    void layJet();
    void layRegions();
    void layPool();
    void packAgainstGears();
    // packAgainstGears' parts. Which particles pack (1): the resting fluid
    // within reach (three supports) of a gear's outline, but region fluid
    // whose kernel's reach is open; laid holds every particle laid.
    std::vector<char> fluidToPack(const Kernel& kernel, const std::vector<GearOutlineDistance>& near,
                                  double reach, const PointGrid& laid);
    // The fixed air sites continuing the pool above its surface to reach
    // [m], appended to the packing's points.
    void addAirAbovePool(std::vector<Vector2>& x, std::vector<double>& volume, std::vector<char>& moving,
                         double reach, const PointGrid& laid) const;
    // The particles the packed ones keep 0.75 dx from.
    PointGrid keptClearOfPacking(const std::vector<char>& moving) const;
    bool inRegion(std::size_t i) const { return i >= regionsBegin_ && i < regionsEnd_; }

    // The gear whose outline holds x; nullptr if none.
    const Gear* insideGear(const Vector2& x) const;
    // The gear whose outline x is within dx/2 of; nullptr if none.
    const Gear* nearOutline(const Vector2& x) const;
    // Fluid may not be laid at x: within dx/2 of a gear's outline, the
    // clearance of wall and jet (and, for the pool, region) particles, or
    // the gear clearance of gear particles.
    bool keptOut(const Vector2& x) const;
    std::optional<Vector2> againstGears(const Vector2& site) const;

    const ParticleGenInputs& in_;
    const Layout& layout_;
    const double dx_;
    const double fluidMass_;  // rho0 dx^2
    ParticleSet particles_;
    std::vector<Vector2> walls_;
    std::vector<GearParticles> gearPoints_;
    std::vector<GearOutlineDistance> outlines_;  // exact to dx
    // Tank walls and jet, from which the pool and region fluid keep the
    // clearance (the pool also from region particles), and the gear
    // particles, from which they keep the gear clearance.
    PointGrid occupied_;
    PointGrid gearGrid_;
    // Every particle made so far: a region's site within dx/2 of one is
    // left empty.
    PointGrid created_;
    // The allowances keep fluid that continues the walls' lattice exactly
    // (at clearance = dx) from being dropped by round-off.
    const double outlineKeepOut_, keepOut_, gearKeepOut_;
    std::size_t regionsBegin_ = 0, regionsEnd_ = 0;  // the regions' particles
    LaidCounts counts_;
};

}  // namespace gearSPH::particleGen
