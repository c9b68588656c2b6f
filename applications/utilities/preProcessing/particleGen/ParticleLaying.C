#include "ParticleLaying.H"

#include "dictionary/FatalError.H"
#include "geometry/Lattice.H"
#include "sph/Kernel.H"
#include "sph/Scene.H"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

namespace gearSPH::particleGen
{

namespace
{

// Particles at points, all of one velocity, density, temperature, mass,
// kind and body (the walls, the jet's column).
void addAll(ParticleSet& particles, const std::vector<Vector2>& points, const Vector2& velocity,
            double rho, double T, double mass, Kind kind, int body)
{
    for (const Vector2& x : points) particles.add(x, velocity, rho, T, mass, kind, body);
}

}  // namespace

ParticleLaying::ParticleLaying(const ParticleGenInputs& in)
    : in_(in), layout_(in.layout), dx_(in.layout.dx), fluidMass_(in.oil.rho*dx_*dx_),
      occupied_(std::max(layout_.clearance, dx_)), gearGrid_(std::max(layout_.gearClearance, dx_)),
      created_(dx_), outlineKeepOut_(0.5*dx_*(1 - 1e-9)), keepOut_(layout_.clearance*(1 - 1e-9)),
      gearKeepOut_(layout_.gearClearance*(1 - 1e-9))
{
    laySolids();
    layJet();
    layRegions();
    layPool();
    packAgainstGears();
}

void ParticleLaying::laySolids()
{
    const Material& oil = in_.oil;
    if (layout_.tank) walls_ = tankWallLattice(layout_.width, layout_.height, dx_, in_.wallLayers);
    addAll(particles_, walls_, Vector2::Zero(), oil.rho, layout_.wallTemperature.value_or(oil.T),
           fluidMass_, Kind::wall, -1);

    const int surfaceLayers = gearSurfaceLayers(in_.hOverDx);
    for (const Gear& g : in_.gears)
    {
        gearPoints_.push_back(gearParticles(g, dx_, surfaceLayers));
        const GearParticles& points = gearPoints_.back();
        const double omega0 = g.angularVelocity(0);
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            const Vector2 r = points.x[i] - g.centre;
            const double rho = in_.gearMaterials[g.body].rho;
            particles_.add(points.x[i], omega0*perpendicular(r), rho, g.temperature,
                           rho*points.area[i], Kind::gear, g.body);
        }
    }

    occupied_.insert(walls_);
    for (const auto& points : gearPoints_) gearGrid_.insert(points.x);
    created_.insert(walls_);
    for (const auto& points : gearPoints_) created_.insert(points.x);
    // Fluid starts neither inside a gear's outline nor within dx/2 of it.
    for (const Gear& g : in_.gears) outlines_.emplace_back(g, dx_);
}

const Gear* ParticleLaying::insideGear(const Vector2& x) const
{
    for (const Gear& g : in_.gears)
    {
        if (g.outlineContains(x, 0)) return &g;
    }
    return nullptr;
}

const Gear* ParticleLaying::nearOutline(const Vector2& x) const
{
    for (const GearOutlineDistance& o : outlines_)
    {
        if (o(x) < outlineKeepOut_) return &o.gear();
    }
    return nullptr;
}

bool ParticleLaying::keptOut(const Vector2& x) const
{
    return nearOutline(x) || occupied_.anyCloserThan(x, keepOut_) || gearGrid_.anyCloserThan(x, gearKeepOut_);
}

// A lattice site stands for the cell around it, so a site outside a gear
// but within dx/2 of its outline is moved out along the outline's normal
// to dx/2 rather than dropped: dropping them left a strip dx/2 wide empty
// along every gear (about 3 % of the oil round the paper's gears), which
// the oil closed after t = 0 with a pressure drop of ~1 kPa and slow
// sloshing through the narrow gaps. Returns the site (moved or not), or
// nothing if it is in a gear or in a gap narrower than dx.
std::optional<Vector2> ParticleLaying::againstGears(const Vector2& site) const
{
    Vector2 x = site;
    for (const GearOutlineDistance& o : outlines_)
    {
        const double d = o(x);
        if (d >= outlineKeepOut_) continue;
        const std::optional<Vector2> c = o.closestPoint(x);
        if (d <= 0 || !c) return std::nullopt;
        x = *c + 0.5*dx_*(x - *c)/d;
    }
    if (insideGear(x) || keptOut(x)) return std::nullopt;
    return x;
}

void ParticleLaying::layJet()
{
    if (!in_.jet) return;
    const Jet& jet = *in_.jet;
    const std::vector<Vector2> column = jetColumn(jet, dx_);
    // The worst first: inside a gear, inside a wall, beside the tank, too
    // close. The walls as the solver tests them (Scene's Tank), on the
    // layers laid here.
    const Tank tank{layout_.width, layout_.height, in_.wallLayers*dx_};
    auto inWalls = [&](const Vector2& x) { return layout_.tank && tank.behindWall(x); };
    // Each says what is wrong with a particle there ("" if nothing).
    const std::vector<std::function<std::string(const Vector2&)>> checks{
        [&](const Vector2& x)
        {
            const Gear* g = insideGear(x);
            return g ? "inside gear '" + g->name + "'" : std::string();
        },
        [&](const Vector2& x)
        {
            return inWalls(x) ? std::string("inside the tank's walls") : std::string();
        },
        // Beside the tank, its oil would fall past it.
        [&](const Vector2& x)
        {
            return layout_.tank ? tank.besideIt(x, jet.direction) : std::string();
        },
        [&](const Vector2& x)
        {
            const Gear* g = nearOutline(x);
            return g ? "within dx/2 (" + str(0.5*dx_) + " m) of the outline of gear '" + g->name + "'"
                     : std::string();
        },
        [&](const Vector2& x)
        {
            return occupied_.anyCloserThan(x, keepOut_)
                ? "closer than the clearance (" + str(layout_.clearance) + " m) to a wall particle"
                : std::string();
        },
        [&](const Vector2& x)
        {
            return gearGrid_.anyCloserThan(x, gearKeepOut_)
                ? "closer than the gear clearance (" + str(layout_.gearClearance) + " m) to a gear particle"
                : std::string();
        },
    };
    for (const auto& check : checks)
    {
        for (const Vector2& x : column)
        {
            const std::string what = check(x);
            if (!what.empty()) refuseJetColumnAt(*in_.jetDict, jet, x, what);
        }
    }
    addAll(particles_, column, jet.velocity(), in_.oil.rho, jet.temperature, fluidMass_, Kind::fluid, -1);
    occupied_.insert(column);
    created_.insert(column);
    counts_.jet = column.size();
}

void ParticleLaying::layRegions()
{
    const Material& oil = in_.oil;
    std::vector<Vector2> regionPoints;
    regionsBegin_ = particles_.size();
    const double half = 0.5*dx_*(1 + 1e-9);
    for (const Region& r : layout_.regions)
    {
        RegionCount c;
        std::vector<Vector2> placed;
        const bool fluid = r.kind == RegionKind::fluid;
        const double T = r.temperature.value_or(oil.T);
        for (const RegionSite& site : regionLattice(r, dx_))
        {
            const Vector2& x = site.x;
            if (created_.anyCloserThan(x, half))
            {
                ++c.overlapped;
                continue;
            }
            if (fluid && keptOut(x))
            {
                ++c.keptOut;
                continue;
            }
            double rho = oil.rho, p = 0;
            if (r.pressure)
            {
                p = r.pressure->at(x, oil.rho);
                if (!(1 + p/in_.eos->B() > 0))
                {
                    in_.genDict.subDict("regions").subDict(r.name).fail("pressure",
                        "region '" + r.name + "': the pressure " + str(p) + " Pa at " + str(x)
                        + " is below -rho0 c0^2/7 = " + str(-in_.eos->B())
                        + " Pa, where the Tait equation of state has no density",
                        "raise c0 in system/sphDict");
                }
                rho = in_.eos->density(p);
            }
            particles_.add(x, r.velocity.at(x), rho, T, rho*site.area, fluid ? Kind::fluid : Kind::wall, -1);
            particles_.p.back() = p;
            placed.push_back(x);
            ++c.count;
            c.mass += rho*site.area;
        }
        if (c.count == 0)
        {
            std::string why = std::to_string(c.overlapped) + " lie within dx/2 of particles made "
                              "before it (tank walls, gears, jet, earlier regions)";
            if (c.keptOut > 0)
            {
                why += " and " + std::to_string(c.keptOut) + " inside a gear or within the "
                       "clearance (" + str(layout_.clearance) + " m) of tank wall or jet particles, "
                       "the gear clearance (" + str(layout_.gearClearance) + " m) of gear particles "
                       "or dx/2 of a gear's outline";
            }
            in_.genDict.subDict("regions").fail(r.name,
                "region '" + r.name + "' holds no particle: of its "
                + std::to_string(c.overlapped + c.keptOut) + " lattice sites, " + why,
                "move or enlarge it, or leave it out (regions are laid out in file order)");
        }
        created_.insert(placed);
        regionPoints.insert(regionPoints.end(), placed.begin(), placed.end());
        counts_.regions.push_back(c);
    }
    occupied_.insert(regionPoints);
    regionsEnd_ = particles_.size();
}

void ParticleLaying::layPool()
{
    if (!layout_.depth) return;
    PointGrid moved(dx_);
    for (const Vector2& site : poolLattice(layout_.width, *layout_.depth, dx_))
    {
        const std::optional<Vector2> x = againstGears(site);
        // Two sites moved onto nearly one point keep one.
        if (!x || (*x != site && moved.anyCloserThan(*x, 0.5*dx_)))
        {
            ++counts_.poolDropped;
            continue;
        }
        if (*x != site)
        {
            moved.insert(*x);
            ++counts_.poolMoved;
        }
        particles_.add(*x, Vector2::Zero(), in_.oil.rho, in_.oil.T, fluidMass_, Kind::fluid, -1);
        ++counts_.pool;
    }
    // A pool asked for and none made would churn gears in no oil.
    if (counts_.pool == 0)
    {
        const std::string why = counts_.poolDropped == 0
            ? "its depth " + str(*layout_.depth) + " m lays no row of particles at dx " + str(dx_) + " m"
            : "all " + std::to_string(counts_.poolDropped) + " sites of its lattice lie in a gear or too near "
              "one (gearClearance), or within the clearance (" + str(layout_.clearance) + " m) of the "
              "tank walls, the jet or a region";
        in_.genDict.subDict("pool").fail("depth", "the pool holds no oil: " + why,
            "a pool is at least dx deep and reaches above the gears' clearance; without one, "
            "leave out the pool dictionary and give the oil as a fluid region or a jet");
    }
}

// The resting fluid within three kernel supports of a gear outline is
// packed against it (sph/ParticlePacking.H); everything else, and a
// lattice of air sites continuing the pool above its surface (so that the
// surface does not pull the oil up), stays fixed.
void ParticleLaying::packAgainstGears()
{
    if (in_.gears.empty()) return;
    // The analytic gradient whatever sphDict's kernelGradient: the
    // packing drives sum_b V_b grad W_ab to 0, which a constant
    // factor does not move.
    const Kernel kernel(KernelType::wendlandC2, in_.hOverDx*dx_);
    const double reach = 3*kernel.support();
    std::vector<GearOutlineDistance> near;
    for (const Gear& g : in_.gears) near.emplace_back(g, reach);
    PointGrid laid(dx_);
    laid.insert(particles_.x);
    std::vector<Vector2> x = particles_.x;
    std::vector<double> volume(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) volume[i] = particles_.mass[i]/particles_.rho[i];
    std::vector<char> moving = fluidToPack(kernel, near, reach, laid);
    addAirAbovePool(x, volume, moving, reach, laid);
    const PointGrid keptClear = keptClearOfPacking(moving);
    const double wallKeepOut = 0.75*dx_, gearParticleKeepOut = 0.6*dx_;
    auto allowed = [&](const Vector2& to)
    {
        return !insideGear(to) && !nearOutline(to) && !keptClear.anyCloserThan(to, wallKeepOut)
            && !gearGrid_.anyCloserThan(to, gearParticleKeepOut);
    };
    // The residual falls within ~100 iterations; after that it only
    // creeps (particles held in the gaps between meshing teeth).
    counts_.packing = packParticles(x, volume, moving, kernel, allowed, 200, 1e-3);
    for (std::size_t i = 0; i < particles_.size(); ++i) particles_.x[i] = particles_.x0[i] = x[i];
}

std::vector<char> ParticleLaying::fluidToPack(const Kernel& kernel, const std::vector<GearOutlineDistance>& near,
                                              double reach, const PointGrid& laid)
{
    // A region has no air laid beyond its free surface, as the pool
    // has (addAirAbovePool): its particle packs only where the kernel's
    // reach is closed, every lattice offset within the support holding a
    // particle, a gear or the gap at a gear's outline; else it would
    // be drawn out through the surface (6 dx, a box of oil round a
    // gear).
    const int offsets = static_cast<int>(std::floor(kernel.support()/dx_));
    auto reachClosed = [&](const Vector2& at)
    {
        for (int p = -offsets; p <= offsets; ++p)
        {
            for (int q = -offsets; q <= offsets; ++q)
            {
                const Vector2 y = at + dx_*Vector2(p, q);
                if ((p == 0 && q == 0) || (y - at).norm() >= kernel.support()) continue;
                if (laid.anyCloserThan(y, 0.8*dx_)) continue;
                const bool atGear = std::any_of(near.begin(), near.end(),
                                                [&](const GearOutlineDistance& o) { return o(y) < 1.5*dx_; });
                if (!atGear) return false;
            }
        }
        return true;
    };
    std::vector<char> moving(particles_.size(), 0);
    for (std::size_t i = 0; i < particles_.size(); ++i)
    {
        if (!atRest(particles_, i)) continue;
        for (const GearOutlineDistance& o : near)
        {
            if (o(particles_.x[i]) < reach) moving[i] = 1;
        }
        if (moving[i] && inRegion(i) && !reachClosed(particles_.x[i]))
        {
            moving[i] = 0;
            ++counts_.heldBySurface;
        }
        counts_.packed += moving[i];
    }
    return moving;
}

void ParticleLaying::addAirAbovePool(std::vector<Vector2>& x, std::vector<double>& volume,
                                     std::vector<char>& moving, double reach, const PointGrid& laid) const
{
    if (!layout_.depth) return;
    for (const Vector2& site : poolLattice(layout_.width, *layout_.depth + reach + dx_, dx_))
    {
        // (Not where a region or the jet already holds a particle.)
        if (site[1] < *layout_.depth || insideGear(site) || nearOutline(site)
            || laid.anyCloserThan(site, 0.5*dx_))
        {
            continue;
        }
        x.push_back(site);
        volume.push_back(dx_*dx_);
        moving.push_back(0);
    }
}

PointGrid ParticleLaying::keptClearOfPacking(const std::vector<char>& moving) const
{
    // The walls (tank and wall regions), the moving fluid (jet, moving
    // regions) and the region fluid not packed; not the pool's (the
    // packing spaces it). (All region particles once were, which held
    // every one where it was laid.)
    PointGrid keptClear(dx_);
    for (std::size_t i = 0; i < particles_.size(); ++i)
    {
        const Kind kind = particles_.kind[i];
        if (kind == Kind::wall || (kind == Kind::fluid && (!atRest(particles_, i) || (inRegion(i) && !moving[i]))))
        {
            keptClear.insert(particles_.x[i]);
        }
    }
    return keptClear;
}

}  // namespace gearSPH::particleGen
