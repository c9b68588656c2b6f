#pragma once
// Per-particle work arrays of one time step, kept between steps so that the
// step allocates nothing once the particle count settles.

#include "dictionary/Vector2.H"

#include <vector>

namespace gearSPH
{

struct StepFields
{
    // Solid particles: the fluid state extrapolated onto them (Adami et al.
    // 2012). active = has fluid within the kernel support; an inactive
    // solid's other fields are left as they were (no fluid pair reads them).
    std::vector<double> solidDensity;     // rho_w from p_w by the EOS [kg/m^3]
    std::vector<double> pOverRho2;        // p/rho^2, solids p_w/rho_w^2 [m^5/(kg s^2)]
    std::vector<Vector2> ghostVelocity;   // 2 v_wall - v~ (no-slip) [m/s]
    std::vector<double> ghostTemperature; // 2 T_wall - T~ (walls held at T_wall) [K]
    std::vector<char> active;

    // Rates.
    std::vector<double> drhodt;           // fluid [kg/m^3/s]
    std::vector<Vector2> dvdt;            // [m/s^2]
    std::vector<double> dTdt;             // [K/s]
    std::vector<Vector2> fluidForce;      // on solid particles [N/m]
    std::vector<double> fluidCouple;      // sum of (x_f - x_w) x f over its fluid pairs [N]
    std::vector<double> vorticity;        // fluid, viscousForm strainRate [1/s]
    // Fluid: a gear particle within the support in the momentum pass, so
    // that the return from the gears need test no other fluid
    // (LeapFrog::returnFluidFromGears says when).
    std::vector<char> nearGear;

    // Particle shifting: grad C, the position divergence sum_b V_b
    // r_ab . grad_a W_ab (2 inside the fluid, about 1 at a free surface),
    // and the plain kernel gradient sum_b V_b grad_a W_ab over fluid and
    // solid neighbours (where a free surface cuts the support it points
    // across the surface into the fluid; not normalised). Fluid only: a
    // solid's entries hold whatever they held.
    std::vector<Vector2> concentrationGradient;  // [1/m]
    std::vector<double> positionDivergence;      // [-]
    std::vector<Vector2> kernelGradientSum;      // [1/m]
    std::vector<Eigen::Matrix2d> velocityGradient; // grad v, (i, j) = d v_j/d x_i [1/s]

    void resize(std::size_t n, bool shifting, bool vorticityNeeded)
    {
        solidDensity.resize(n);
        pOverRho2.resize(n);
        ghostVelocity.resize(n);
        ghostTemperature.resize(n);
        active.resize(n);
        drhodt.resize(n);
        dvdt.resize(n);
        dTdt.resize(n);
        fluidForce.resize(n);
        fluidCouple.resize(n);
        vorticity.resize(vorticityNeeded ? n : 0);
        nearGear.resize(n);
        concentrationGradient.resize(shifting ? n : 0);
        positionDivergence.resize(shifting ? n : 0);
        kernelGradientSum.resize(shifting ? n : 0);
        velocityGradient.resize(shifting ? n : 0);
    }
};

}  // namespace gearSPH
