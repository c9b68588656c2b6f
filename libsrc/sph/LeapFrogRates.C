// LeapFrog's rate passes over the fluid's pairs: continuity with density
// diffusion, the vorticity (viscousForm strainRate), and momentum, heat and
// the gear and wall loads (summed in the steps the outputs ask for).

#include "sph/LeapFrog.H"
#include "sph/LeapFrogInternal.H"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace gearSPH
{

using namespace leapFrogInternal;

namespace
{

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

}  // namespace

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
    const Vector2 gHydrostatic = scene_.hydrostaticGravity();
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

// What the momentum, heat and load passes of a step share: the scene's
// constants and the terms this step computes.
struct LeapFrog::RateTerms
{
    explicit RateTerms(const LeapFrog& leapFrog)
    :
        support2(leapFrog.kernel_.support()*leapFrog.kernel_.support()),
        eta2(0.01*leapFrog.kernel_.h()*leapFrog.kernel_.h()),
        mu(leapFrog.scene_.oil.mu),
        alphaC0h(leapFrog.scene_.sph.alpha*leapFrog.eos_.c0*leapFrog.kernel_.h()),
        heat(leapFrog.heatDeltaT_ > 0),
        kOil(leapFrog.scene_.oil.kappa),
        cpOil(leapFrog.scene_.oil.Cp),
        gearMaterial(leapFrog.scene_.gearMaterials.data()),
        wallHeat(leapFrog.scene_.sph.wallHeat),
        wallsConduct(heat && wallHeat == WallHeat::conducting),
        // Walls: no conductivity when adiabatic; the oil's when held at a
        // fixed temperature (the wall surface is then at that temperature);
        // their material's when they conduct.
        kWall(!heat || wallHeat == WallHeat::adiabatic ? 0
              : wallHeat == WallHeat::fixedTemperature ? kOil : leapFrog.scene_.wallMaterial->kappa),
        rhoWall(wallsConduct ? leapFrog.scene_.wallMaterial->rho : 1),
        cpWall(wallsConduct ? leapFrog.scene_.wallMaterial->Cp : 1),
        g(leapFrog.scene_.g),
        gearLoadsDue(leapFrog.gearLoadsDue_),
        wallLoadDue(leapFrog.wallLoadDue_),
        strainRate(leapFrog.strainRateViscosity_),
        gearPairsListed(!leapFrog.gearRank_.empty())
    {}

    // A solid particle's conductivity: its gear's material's, or the walls'.
    double solidKappa(const ParticleSet& particles, Kind kind, std::size_t b) const
    {
        return kind == Kind::gear ? gearMaterial[particles.body[b]].kappa : kWall;
    }
    // The physical viscous term of sphDict's viscousForm (mu > 0); omegaSum
    // is only read by the strain-rate form (the fluid pass gives its
    // constant, the solids' loads strainRate).
    Vector2 viscous(bool strainRateForm, double mB, double rhoA, double rhoB, const Vector2& vab,
                    const Vector2& r, double omegaSum, double r2, double inv, double F) const
    {
        return strainRateForm ? strainRateViscosity(mB, mu, mu, rhoA, rhoB, vab, r, omegaSum, r2, inv, F)
                              : laminarViscosity(mB, mu, mu, rhoA, rhoB, vab, r2, inv, F);
    }

    double support2, eta2, mu, alphaC0h;
    bool heat;  // this step advances heat
    double kOil, cpOil;
    const Material* gearMaterial;  // each gear's, by body id
    WallHeat wallHeat;
    bool wallsConduct;
    double kWall, rhoWall, cpWall;
    Vector2 g;
    bool gearLoadsDue, wallLoadDue, strainRate;
    bool gearPairsListed;  // a gear's inner pairs (pairGearParticles)
};

void LeapFrog::computeRates(const ParticleSet& particles)
{
    const RateTerms terms(*this);
    computeFluidRates(particles, terms);
    computeSolidRates(particles, terms);
    if (terms.gearLoadsDue || terms.wallLoadDue) sumLoads(particles, terms);
}

// The fluid's acceleration and, in a heat step, its temperature rate.
// terms by value: a local of the pair loop, which its stores into the
// fields cannot change (as the constants of one function were), where
// through a reference each would be read again after every store.
void LeapFrog::computeFluidRates(const ParticleSet& particles, const RateTerms terms)
{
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
                const double inv = 1/(r2 + terms.eta2);
                const Kind kindB = particles.kind[b];
                const Vector2 vB = particles.v[b];
                if (kindB == Kind::fluid)
                {
                    const double mB = particles.mass[b], rhoB = particles.rho[b];
                    Vector2 pair = pressureAcceleration(1, pOverRho2A, fields_.pOverRho2[b], r, F);
                    if constexpr (viscousOn)
                    {
                        const double omegaB = strainRateOn ? fields_.vorticity[b] : 0;
                        pair += terms.viscous(strainRateOn, 1, rhoA, rhoB, vA - vB, r, omegaA + omegaB, r2, inv,
                                              F);
                    }
                    if constexpr (artificialOn)
                    {
                        pair += artificialViscosity(1, terms.alphaC0h, rhoA, rhoB, vA - vB, r, inv, F);
                    }
                    dv += mB*pair;
                    fields_.dvdt[b] -= mA*pair;
                    if constexpr (heatOn)
                    {
                        const double q = conduction(1, rhoA, rhoB, terms.kOil, terms.kOil, TA, particles.T[b],
                                                    F);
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
                    const double kB = terms.solidKappa(particles, kindB, b);
                    if (kB > 0)
                    {
                        // m_b/rho_b: the particle's volume, for walls too.
                        const double TB = kindB == Kind::wall && terms.wallHeat == WallHeat::fixedTemperature
                                        ? fields_.ghostTemperature[b] : particles.T[b];
                        cpDT += conduction(particles.mass[b], rhoA, particles.rho[b], terms.kOil, kB, TA, TB,
                                           F);
                    }
                }
                dv += pressureAcceleration(mB, pOverRho2A, fields_.pOverRho2[b], r, F);
                if constexpr (viscousOn)
                {
                    dv += terms.viscous(strainRateOn, mB, rhoA, rhoB, vA - fields_.ghostVelocity[b], r,
                                        2*omegaA, r2, inv, F);
                }
                if constexpr (artificialOn)
                {
                    dv += artificialViscosity(mB, terms.alphaC0h, rhoA, rhoB, vA - vB, r, inv, F);
                }
            });
            fields_.dvdt[a] += dv;
            fields_.dTdt[a] += cpDT;
            fields_.nearGear[a] = nearGear;
        });
    };
    withConstants(fluidPass, terms.mu > 0, terms.strainRate, terms.alphaC0h > 0, terms.heat);
    #pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < fluid.size(); ++k)
    {
        const std::size_t a = fluid[k];
        fields_.dvdt[a] += terms.g;
        fields_.dTdt[a] /= terms.cpOil;
    }
}

// The fluid particle f's acceleration due to solid particle w, r = x_w -
// x_f: the fluid's pair acceleration is linear in r, so the fluid's own
// loop (with -r) gives its negative.
Vector2 LeapFrog::fluidAccelerationBySolid(const ParticleSet& particles, const RateTerms& terms, std::size_t f,
                                           std::size_t w, const Vector2& r, double r2, double F) const
{
    const double inv = 1/(r2 + terms.eta2);
    const double rhoW = fields_.solidDensity[w], rhoF = particles.rho[f];
    const double mW = rhoW*particles.mass[w]/particles.rho[w];
    Vector2 a = pressureAcceleration(mW, fields_.pOverRho2[f], fields_.pOverRho2[w], -r, F);
    if (terms.mu > 0)
    {
        // The solid continues the fluid's field: its vorticity is the fluid's.
        const double omegaSum = terms.strainRate ? 2*fields_.vorticity[f] : 0;
        a += terms.viscous(terms.strainRate, mW, rhoF, rhoW, particles.v[f] - fields_.ghostVelocity[w], -r,
                           omegaSum, r2, inv, F);
    }
    if (terms.alphaC0h > 0)
    {
        a += artificialViscosity(mW, terms.alphaC0h, rhoF, rhoW, particles.v[f] - particles.v[w],
                                 -r, inv, F);
    }
    return a;
}

namespace
{

// A solid's rank among the solids near fluid where it has none (its
// neighbours then come from the cell search).
constexpr std::size_t unranked = std::numeric_limits<std::size_t>::max();

// A pair force f on solid particle w from fluid at x_w - r: summed, and its
// couple (x_f - x_w) x f, so that the torque takes the fluid's arm.
void addLoad(Vector2& force, double& couple, const Vector2& f, const Vector2& r)
{
    force += f;
    couple -= cross(r, f);
}

}  // namespace

// Solid a's neighbours: where only the fluid adds (no conduction), its
// fluid list (rank: its place among the solids near fluid), else the cell
// search.
template<class Pair>
void LeapFrog::forEachAroundSolid(const ParticleSet& particles, std::size_t rank, std::size_t a, bool fluidOnly,
                                  Pair&& f)
{
    if (fluidOnly && rank != unranked) forEachFluidNearSolid(particles, rank, a, f);
    else cells_.forEachNeighbour(particles.x[a], f);
}

// Gear particle a: conduction (within and between gears, with the oil, and
// with walls that are not adiabatic), each gear of its own material, and,
// where active, the fluid's force on it, -m_f times the fluid's
// acceleration due to this particle. Within its gear from the pair lists
// (pairGearParticles), summed before (sumConductionWithinGears).
void LeapFrog::gearParticleRates(const ParticleSet& particles, const RateTerms& terms, std::size_t rank,
                                 std::size_t a, bool active)
{
    const bool listed = terms.gearPairsListed;
    const double rhoA = particles.rho[a], TA = particles.T[a];
    const Material& materialA = terms.gearMaterial[particles.body[a]];
    const double kA = materialA.kappa;
    double cpDT = terms.heat && listed ? rigidSum_[gearNumber_[a]] : 0, couple = 0;
    Vector2 force = Vector2::Zero();
    if (!(listed && rigidOnly_[a])) forEachAroundSolid(particles, rank, a, !terms.heat,
                                                       [&](std::size_t b, const Vector2& r)
    {
        const Kind kindB = particles.kind[b];
        if ((kindB == Kind::wall && terms.kWall == 0) || b == a) return;
        if (listed && kindB == Kind::gear && particles.body[b] == particles.body[a]) return;
        const double r2 = r.squaredNorm();
        if (r2 >= terms.support2) return;
        const double F = kernel_.gradFactor(std::sqrt(r2));
        if (kindB == Kind::fluid)
        {
            const double mF = particles.mass[b], rhoF = particles.rho[b];
            if (terms.heat)
            {
                cpDT += conduction(mF, rhoA, rhoF, kA, terms.kOil, TA, particles.T[b], F);
            }
            if (active) addLoad(force, couple, -mF*fluidAccelerationBySolid(particles, terms, b, a, r, r2, F), r);
        }
        else if (terms.heat)
        {
            cpDT += conduction(particles.mass[b], rhoA, particles.rho[b], kA,
                               terms.solidKappa(particles, kindB, b), TA, particles.T[b], F);
        }
    });
    fields_.dTdt[a] = cpDT/materialA.Cp;
    fields_.fluidForce[a] = force;
    fields_.fluidCouple[a] = couple;
}

// Wall particle a of gearProperties' own material: conduction with
// everything within reach, its own density the material's (its mass and
// rho fields hold the oil's for the pressure extrapolation); and, where
// active, the fluid's force on it.
void LeapFrog::wallParticleRates(const ParticleSet& particles, const RateTerms& terms, std::size_t rank,
                                 std::size_t a, bool active)
{
    const double TA = particles.T[a];
    double cpDT = 0, couple = 0;
    Vector2 force = Vector2::Zero();
    forEachAroundSolid(particles, rank, a, !terms.wallsConduct, [&](std::size_t b, const Vector2& r)
    {
        const double r2 = r.squaredNorm();
        if (r2 >= terms.support2 || b == a) return;
        const Kind kindB = particles.kind[b];
        const double F = kernel_.gradFactor(std::sqrt(r2));
        if (terms.wallsConduct)
        {
            const double kB = kindB == Kind::fluid ? terms.kOil : terms.solidKappa(particles, kindB, b);
            cpDT += conduction(particles.mass[b], terms.rhoWall, particles.rho[b], terms.kWall, kB, TA,
                               particles.T[b], F);
        }
        if (active && kindB == Kind::fluid)
        {
            addLoad(force, couple, -particles.mass[b]*fluidAccelerationBySolid(particles, terms, b, a, r, r2, F),
                    r);
        }
    });
    fields_.dTdt[a] = cpDT/terms.cpWall;
    fields_.fluidForce[a] = force;
    fields_.fluidCouple[a] = couple;
}

// Each gear particle's conduction within its gear, in number (x0) order,
// from the temperatures gathered so: the same sum in the same order as the
// pair list. By particle, each pair read two arrays scattered over the
// gears (half the jet's solids loop); the gathered temperatures summed in
// the solids' loop order took 2.4-2.5 ms a jet heat step against 2.0-2.1.
void LeapFrog::sumConductionWithinGears(const ParticleSet& particles)
{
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

// The solids' temperature rates in a heat step (all of them: conduction
// reaches every solid), and the fluid's force on those near it in a step
// whose loads are due.
void LeapFrog::computeSolidRates(const ParticleSet& particles, const RateTerms& terms)
{
    auto solidRates = [&](std::size_t rank, std::size_t a)
    {
        const Kind kindA = particles.kind[a];
        // The fluid's force on it, where its kind's load is summed this step.
        const bool active = fields_.active[a] && (kindA == Kind::gear ? terms.gearLoadsDue : terms.wallLoadDue);
        if (kindA == Kind::gear && (terms.heat || active))
        {
            gearParticleRates(particles, terms, rank, a, active);
        }
        else if (kindA == Kind::wall && (terms.wallsConduct || active))
        {
            wallParticleRates(particles, terms, rank, a, active);
        }
        else
        {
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
    if (terms.heat)
    {
        if (terms.gearPairsListed) sumConductionWithinGears(particles);
        requireCurrentSort(particles, false);
        const std::size_t solids = solidIndex_.size();
        #pragma omp parallel for schedule(dynamic, 128)
        for (std::size_t k = 0; k < solids; ++k) solidRates(unranked, solidIndex_[k]);
    }
    else if (terms.gearLoadsDue || terms.wallLoadDue)
    {
        forEachSolidNearFluid(particles, true, solidRates);
    }
}

void LeapFrog::sumLoads(const ParticleSet& particles, const RateTerms& terms)
{
    // Loads per gear, summed in particle order: the same bits on any number
    // of threads. Only solids near the oil carry a force, and
    // solidsNearFluid_ is in particle order (the others' zeros would add
    // nothing).
    if (terms.gearLoadsDue)
    {
        for (std::size_t k = 0; k < gearLoads_.size(); ++k)
        {
            gearLoads_[k] = GearLoad{};
            gearLoads_[k].omega = scene_.gears[k].angularVelocity(time_);
        }
    }
    if (terms.wallLoadDue) wallLoad_ = GearLoad{};
    forEachSolidNearFluid(particles, false, [&](std::size_t, std::size_t i)
    {
        const Vector2& f = fields_.fluidForce[i];
        if (particles.kind[i] == Kind::wall)
        {
            if (!terms.wallLoadDue) return;
            wallLoad_.force += f;
            wallLoad_.torque += cross(particles.x[i], f) + fields_.fluidCouple[i];
            return;
        }
        if (!terms.gearLoadsDue) return;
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

}  // namespace gearSPH
