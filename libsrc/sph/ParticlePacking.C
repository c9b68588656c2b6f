#include "sph/ParticlePacking.H"

#include "sph/CellList.H"

#include <algorithm>
#include <cmath>

namespace gearSPH
{

PackingResult packParticles(std::vector<Vector2>& x, const std::vector<double>& volume,
                            const std::vector<char>& moving, const Kernel& kernel,
                            const std::function<bool(const Vector2&)>& allowed,
                            int iterations, double tolerance)
{
    PackingResult result;
    std::vector<std::size_t> movers;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
        if (moving[i]) movers.push_back(i);
    }
    if (movers.empty()) return result;

    const double h = kernel.h(), support2 = kernel.support()*kernel.support();
    // Shift = -D grad C with D = h^2/4, at most h/20 a step: stable, and a
    // particle crosses its neighbourhood in about 40 steps.
    const double D = 0.25*h*h, maxStep = 0.05*h, stalled = 1e-3*maxStep;
    const std::vector<Vector2> start = x;
    CellList cells(kernel.support());
    std::vector<Vector2> sorted(x.size());
    std::vector<double> sortedVolume(x.size());
    std::vector<Vector2> gradient(movers.size());

    for (int it = 0; it <= iterations; ++it)
    {
        const std::vector<std::size_t>& order = cells.build(x);
        for (std::size_t k = 0; k < order.size(); ++k)
        {
            sorted[k] = x[order[k]];
            sortedVolume[k] = volume[order[k]];
        }
        cells.build(sorted);  // the ranges now refer to `sorted`
        double residual = 0;
        #pragma omp parallel for schedule(static) reduction(max:residual)
        for (std::size_t m = 0; m < movers.size(); ++m)
        {
            const Vector2& xa = x[movers[m]];
            Vector2 g = Vector2::Zero();
            cells.forEachNeighbour(xa, [&](std::size_t b, const Vector2& r)
            {
                const double r2 = r.squaredNorm();
                if (r2 >= support2 || r2 == 0) return;
                g += sortedVolume[b]*kernel.gradFactor(std::sqrt(r2))*r;
            });
            gradient[m] = g;
            residual = std::max(residual, h*g.norm());
        }
        if (it == 0) result.initialResidual = residual;
        result.finalResidual = residual;
        result.iterations = it;
        if (residual < tolerance || it == iterations) break;
        double largestStep = 0;
        for (std::size_t m = 0; m < movers.size(); ++m)
        {
            Vector2 step = -D*gradient[m];
            const double length = step.norm();
            if (length > maxStep) step *= maxStep/length;
            const Vector2 to = x[movers[m]] + step;
            if (!allowed(to)) continue;
            x[movers[m]] = to;
            largestStep = std::max(largestStep, std::min(length, maxStep));
        }
        // What is left is held by the constraint (a particle in a gap).
        if (largestStep < stalled) break;
    }
    for (std::size_t i : movers)
    {
        result.maxDisplacement = std::max(result.maxDisplacement, (x[i] - start[i]).norm());
    }
    return result;
}

}  // namespace gearSPH
