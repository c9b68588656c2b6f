#pragma once
// system/sphDict: the numerical choices of the solver (model.md §2, §5).

#include "dictionary/Dictionary.H"
#include "sph/CellList.H"
#include "sph/Kernel.H"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gearSPH
{

// How the tank walls and wall regions take part in conduction.
enum class WallHeat
{
    adiabatic,         // no heat crosses them (default)
    fixedTemperature,  // held at their own temperature (particleGen's
                       // wallTemperature), exchanging heat as the oil would
    conducting         // solids of constant/gearProperties, warming and cooling
};

// The physical viscous term (model.md §2).
enum class ViscousForm
{
    Morris,     // Morris et al. (1997), as the paper (default)
    strainRate  // the same on the strain part of v_ab: conserves angular
                // momentum to leading order (torque on turning bodies)
};

struct SphParameters
{
    KernelType kernel = KernelType::wendlandC2;  // kernel  WendlandC2 | cubicSpline
    double hOverDx = 1.2;           // hOverDx               h/dx [-]
    // kernelGradient latticeNormalised | analytic (sph/Kernel.H).
    KernelGradient kernelGradient = KernelGradient::latticeNormalised;
    ViscousForm viscousForm = ViscousForm::Morris;  // viscousForm  Morris | strainRate
    // continuity midpoint | endOfDrift: where the continuity equation takes
    // a pair's separation. midpoint (default): half the last drift back,
    // r - dt/2 v_ab, where the velocity v_ab lived, so that density follows
    // the kernel along the drift. endOfDrift: at the drift's end, r, which
    // adds an expansion dt/2 |v_ab|^2 per pair: it spins up splash pairs
    // until they burst, and cushions oil striking a solid, which the pool
    // tutorial's c0 (17 m/s) needs where the mesh throws oil onto the teeth
    // at 1.2-1.4 m/s (docs/hardCases.md).
    bool continuityAtMidpoint = true;
    double alpha = 0.01;            // artificialViscosity   Monaghan alpha [-] (0 = off)
    double delta = 0.1;             // densityDiffusion      delta-SPH delta [-] (0 = off)
    std::optional<double> c0;       // c0                    [m/s]; else c0Factor x V_max
    double c0Factor = 10;           // c0Factor              [-]
    bool c0FactorUnused = false;    // c0Factor given beside c0, which sets the sound speed (the log says so)
    double backgroundPressure = 0;  // backgroundPressure    [Pa] only for flows without a free surface
    double referenceVelocity = 0;   // referenceVelocity     [m/s] extra velocity scale for c0
    double maxCo = 0.1;             // maxCo                 acoustic Courant number
    double maxViscousNumber = 0.125;// maxViscousNumber      dt nu/h^2
    double maxForceNumber = 0.25;   // maxForceNumber        dt sqrt(|a|/h)
    double maxHeatNumber = 0.1;     // maxHeatNumber         dt k/(rho c_p h^2)
    // particleShifting [-]: A of Lind et al.'s (2012) shifting, each step
    // dr = -A h V_max dt grad C (Sun et al. 2017 take A = 4), which keeps
    // particles from clumping where the flow strains the lattice; at a
    // free surface (sum_b V_b r.grad W < 1.5) only along the surface (Sun
    // et al. 2017). 0 = off.
    double particleShifting = 0;
    bool heatTransfer = true;       // heatTransfer          on | off
    // heatInterval [steps]: conduction is advanced every N flow steps by the
    // time since it was last advanced (explicit Euler with that step; the
    // pair terms stay antisymmetric, so heat is conserved exactly). Heat's
    // stable step is ~1000 flow steps in oil with steel gears, so N of 10
    // to 100 changes little but the cost of the gears' inner conduction.
    int heatInterval = 1;
    WallHeat wallHeat = WallHeat::adiabatic;  // wallHeat  adiabatic | fixedTemperature | conducting
    // solidPressureFloor none | ambient: with ambient, the pressure of gear
    // and wall particles (extrapolated from the oil) is never below the
    // ambient pressure (backgroundPressure, 0 for a free surface), so oil
    // cannot pull on a solid: a film a tooth lifts out of the pool otherwise
    // holds a tension of up to c0^2 times its expansion (README, "Oil
    // against solids").
    bool solidPressureFloor = false;
    bool hydrostaticStart = true;   // hydrostaticStart      resting fluid starts at hydrostatic density
    // settleTime [s]: before t = 0, the resting fluid settles with damped
    // motion for this pseudo-time while gears stand still, so that it closes
    // the gaps a lattice leaves against curved solids (gaps under pressure
    // drive a violent start otherwise). 0 = off.
    double settleTime = 0;
    double maxDensityVariation = 0.05; // maxDensityVariation  compression rho/rho0 - 1 that stops the run
    // warnDensityVariation: a run warns, once, when more than
    // warnedFluidFraction of its fluid is compressed past this (model.md:
    // the density should stay within about 1 %). A share, not the most
    // compressed particle: splash striking a tooth compresses a few
    // particles 2-3.4 % at any c0 (the quick jet's asked for c0 872 m/s).
    double warnDensityVariation = 0.01;
    static constexpr double warnedFluidFraction = 0.01;
    // maxExpansion [-]: fluid expanded by more than this, 1 - rho/rho0, is
    // removed and counted (DualSPHysics's RhopOutMin). A guard: splash pairs
    // got there, circling alone until they burst, with continuity endOfDrift
    // (docs/hardCases.md). Absent: never.
    std::optional<double> maxExpansion;
    // domain { min (x y); max (x y); periodic (x y); }: fluid leaving it is
    // removed and counted; periodic directions wrap.
    std::optional<Vector2> domainMin, domainMax;
    Periodicity periodicity;

    // "sphDict: key value" for every entry not given (its default taken).
    std::vector<std::string> defaultsUsed;

    static SphParameters read(const std::filesystem::path& sphDict);
    // sphDict's hOverDx (default 1.2), checked: particleGen lays the walls by it.
    static double readHOverDx(const Dictionary& sphDict);
};

}  // namespace gearSPH
