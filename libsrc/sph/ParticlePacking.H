#pragma once
// Packs the fluid against curved solids before t = 0 (particleGen).
//
// A square lattice cut by a curved outline leaves fluid particles unevenly
// spaced next to it. The SPH pressure gradient is exact for a uniform
// pressure only where sum_b V_b grad W_ab = 0, so under the hydrostatic
// pressure such particles start with accelerations of 10-20 g; settling them
// in the solver moves oil through the narrow gaps between gears and the
// tank, slowly, with sloshing after it. Packing moves them instead, without
// dynamics, down the gradient of the kernel sum (the particle shifting of
// Lind et al. 2012, iterated as in the relaxation of Zhu, Zhang & Adams
// 2021), with every other particle fixed, until each sees an even
// neighbourhood.

#include "dictionary/Vector2.H"
#include "sph/Kernel.H"

#include <functional>
#include <vector>

namespace gearSPH
{

struct PackingResult
{
    int iterations = 0;
    // max |h sum_b V_b grad W_ab| over the moving particles, before and
    // after (0 for an even neighbourhood).
    double initialResidual = 0;
    double finalResidual = 0;
    double maxDisplacement = 0;   // [m] of any particle from its start
};

// Moves the particles with moving[i] set; the others (solids, far fluid,
// the air lattice above a free surface) are fixed neighbours. volume[i] is
// each particle's area [m^2 per m depth]. allowed(x) says whether a moving
// particle may stand at x (outside solids, clear of them); a step to a
// place that is not allowed is not taken. Stops after `iterations`, when
// the residual is below `tolerance`, or when no particle moves more than
// h/20000 (what is left is held by `allowed`). The same result on any
// thread count.
PackingResult packParticles(std::vector<Vector2>& x, const std::vector<double>& volume,
                            const std::vector<char>& moving, const Kernel& kernel,
                            const std::function<bool(const Vector2&)>& allowed,
                            int iterations, double tolerance);

}  // namespace gearSPH
