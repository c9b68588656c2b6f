// LeapFrog and the solids: the walls' and gears' dummy particles (their
// pressure, density and velocity from the fluid), the gears' motion, and
// fluid a step carried into a solid, put back out.

#include "sph/LeapFrog.H"
#include "sph/LeapFrogInternal.H"
#include "particles/Buffers.H"

#include <algorithm>
#include <cmath>

namespace gearSPH
{

using namespace leapFrogInternal;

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
    const Vector2 gHydrostatic = scene_.hydrostaticGravity();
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
            const Vector2 ga = gHydrostatic - solidAcceleration(particles, i, t);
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

void LeapFrog::publishSolidPressures(ParticleSet& particles)
{
    if (solidPressuresStale_)
    {
        #pragma omp parallel for schedule(static)
        for (std::size_t k = 0; k < solidIndex_.size(); ++k) particles.p[solidIndex_[k]] = eos_.background;
        solidPressuresStale_ = false;
    }
    forEachSolidNearFluid(particles, true, [&](std::size_t, std::size_t i)
    {
        const double rho = fields_.solidDensity[i];
        particles.p[i] = fields_.active[i] ? fields_.pOverRho2[i]*rho*rho : eos_.background;
    });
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

}  // namespace gearSPH
