#pragma once
// The equations of model.md, each a small named function of one pair.
// Notation: a is the particle updated, b its neighbour, r = x_a - x_b,
// F = (1/r) dW/dr so that grad_a W_ab = r F; invR2Eta2 = 1/(r^2 + eta^2),
// eta^2 = 0.01 h^2, computed once per pair.

#include "dictionary/Vector2.H"

#include <cmath>

namespace gearSPH
{

// Tait equation of state, gamma = 7 (model.md §2), plus an optional
// background pressure for confined flows without a free surface (it keeps
// the pressure positive, where SPH particles would otherwise clump:
// the tensile instability).
struct TaitEquationOfState
{
    double rho0;
    double c0;
    double background = 0;  // [Pa]

    double B() const { return c0*c0*rho0/7.0; }

    double pressure(double rho) const
    {
        const double s = rho/rho0;
        const double s2 = s*s, s4 = s2*s2;
        return B()*(s4*s2*s - 1) + background;
    }

    double density(double p) const
    {
        return rho0*std::pow(1 + (p - background)/B(), 1.0/7.0);
    }
};

// Continuity: m_b v_ab . grad_a W_ab.
inline double continuity(double mb, const Vector2& vab, const Vector2& r, double F)
{
    return mb*vab.dot(r)*F;
}

// delta-SPH density diffusion with the hydrostatic-consistent correction of
// Fourtakas et al. (2019): the part of rho_a - rho_b that the hydrostatic
// pressure explains is not diffused, so a pool at rest stays at rest.
//   D = delta h c0 V_b 2 (rho_ab - rho_ab^H) (r . grad W)/(r^2 + eta^2)
// rho_ab^H = rho0 ((1 + rho0 g.r/B)^(1/7) - 1)  (g.r: hydrostatic p_a - p_b)
inline double densityDiffusion(double deltaHc0, double Vb, double rhoA, double rhoB,
                               double rhoHab, double r2, double invR2Eta2, double F)
{
    return deltaHc0*Vb*2*((rhoA - rhoB) - rhoHab)*r2*F*invR2Eta2;
}

// Linearised: (1 + x)^(1/7) - 1 = x/7 to within 1e-6 for |x| < 1e-2, so
// rho_ab^H = rho0^2/(7 B) g.r; the coefficient is the pass's constant.
inline double hydrostaticCoefficient(const TaitEquationOfState& eos)
{
    return eos.rho0*eos.rho0/(7.0*eos.B());
}

inline double hydrostaticDensityDifference(double coefficient, const Vector2& g, const Vector2& r)
{
    return coefficient*g.dot(r);
}

// Particle shifting (Lind et al. 2012): b's part of the concentration gradient that shifting moves a
// down, V_b (1 + R (W_ab/W(dx))^n) grad_a W_ab with R = 0.2, n = 4; the
// second term repels pairs closer than dx (tensile instability).
inline Vector2 concentrationGradient(double Vb, double wRatio, const Vector2& r, double F)
{
    const double w2 = wRatio*wRatio;
    return Vb*(1 + 0.2*w2*w2)*F*r;
}

// A shift at a free surface keeps only its part along the
// surface (Sun et al. 2017's delta+-SPH): the part across it, from the
// neighbours missing above the surface, would pull the particle out of the
// fluid. kernelGradientSum is sum_b V_b grad_a W_ab, across the surface into
// the fluid; an isolated particle (no neighbours) is not shifted.
inline Vector2 alongFreeSurface(const Vector2& shift, const Vector2& kernelGradientSum)
{
    const double g2 = kernelGradientSum.squaredNorm();
    if (g2 == 0) return Vector2::Zero();
    return shift - shift.dot(kernelGradientSum)/g2*kernelGradientSum;
}

// Pressure gradient: -m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a W_ab, with
// each particle's p/rho^2 computed once per step, not once per pair.
inline Vector2 pressureAcceleration(double mb, double pOverRho2A, double pOverRho2B,
                                    const Vector2& r, double F)
{
    return -mb*(pOverRho2A + pOverRho2B)*F*r;
}

// Morris et al. (1997) laminar viscosity in the form of model.md §2:
//   4 m_b (mu_a + mu_b)/(rho_a + rho_b)^2 (r . grad W)/(r^2 + eta^2) v_ab
inline Vector2 laminarViscosity(double mb, double muA, double muB, double rhoA,
                                double rhoB, const Vector2& vab, double r2,
                                double invR2Eta2, double F)
{
    const double rs = rhoA + rhoB;
    return 4*mb*(muA + muB)/(rs*rs)*r2*F*invR2Eta2*vab;
}

// Morris's form on the strain part of v_ab only, doubled (viscousForm
// strainRate): the pair's rigid rotation (omega_a + omega_b)/4 e_z x r
// carries no viscous stress (the stress is 2 mu S, and div(2 S) = lap v for
// incompressible flow), so fluid turning as a body puts no torque into
// itself or onto a gear. Morris's own form gives lap v as div(S + W): its
// rotation half is not central and does not conserve angular momentum.
inline Vector2 strainRateViscosity(double mb, double muA, double muB, double rhoA,
                                   double rhoB, const Vector2& vab, const Vector2& r,
                                   double omegaSum, double r2, double invR2Eta2, double F)
{
    const Vector2 rotation = 0.25*omegaSum*perpendicular(r);
    return 2*laminarViscosity(mb, muA, muB, rhoA, rhoB, vab - rotation, r2, invR2Eta2, F);
}

// Monaghan (1992) artificial viscosity, only for approaching pairs:
//   -m_b Pi_ab grad_a W_ab, Pi_ab = -alpha c0 h (v_ab . r)/(r^2 + eta^2)/rho_ab
inline Vector2 artificialViscosity(double mb, double alphaC0h, double rhoA,
                                   double rhoB, const Vector2& vab,
                                   const Vector2& r, double invR2Eta2, double F)
{
    const double vr = vab.dot(r);
    if (vr >= 0) return Vector2::Zero();
    const double Pi = -alphaC0h*vr*invR2Eta2/(0.5*(rhoA + rhoB));
    return -mb*Pi*F*r;
}

// Cleary & Monaghan (1999) conduction, b's part of c_p,a dT_a/dt:
//   4 m_b/(rho_a rho_b) k_a k_b/(k_a + k_b) (T_a - T_b) (r . grad W)/r^2
// with (r . grad W)/r^2 = F, finite at r = 0 for both kernels: the usual
// eta^2 = 0.01 h^2 in the denominator is not needed here, and it made the
// Laplacian 1.5 % small at h = 1.5 dx (coldSquare's centre error then stood
// at 0.0085 whatever dx). The harmonic mean keeps the flux continuous
// across a steel-oil interface; the arithmetic mean would overstate it
// about 80 times (model.md §4).
inline double conduction(double mb, double rhoA, double rhoB, double kA,
                         double kB, double TA, double TB, double F)
{
    return 4*mb/(rhoA*rhoB)*(kA*kB/(kA + kB))*(TA - TB)*F;
}

}  // namespace gearSPH
