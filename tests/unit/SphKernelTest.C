// Kernels, equation of state and neighbour search: properties that hold for
// any correct implementation, checked numerically.

#include "sph/CellList.H"
#include "sph/Equations.H"
#include "sph/Kernel.H"

#include "TestSupport.H"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <string>

using namespace gearSPH;
using gearSPH::test::RestoreThreads;

namespace
{

// Integral of W over the plane, and of x dW/dx (= -1 for a normalised kernel
// in 2D by parts: integral of x d/dx W = -integral of W).
void checkNormalisation(KernelType type)
{
    const double h = 0.37;
    const Kernel kernel(type, h);
    const int n = 400;
    const double d = 2*kernel.support()/n;
    double sumW = 0, sumXGrad = 0;
    for (int i = 0; i < n; ++i)
    {
        for (int j = 0; j < n; ++j)
        {
            const double x = -kernel.support() + (i + 0.5)*d;
            const double y = -kernel.support() + (j + 0.5)*d;
            const double r = std::hypot(x, y);
            sumW += kernel.w(r)*d*d;
            sumXGrad += x*x*kernel.gradFactor(r)*d*d;
        }
    }
    EXPECT_NEAR(sumW, 1.0, 2e-4);
    EXPECT_NEAR(sumXGrad, -1.0, 2e-3);
}

}  // namespace

TEST(Kernel, wendlandIsNormalisedAndConsistentWithItsGradient)
{
    checkNormalisation(KernelType::wendlandC2);
}

TEST(Kernel, cubicSplineIsNormalisedAndConsistentWithItsGradient)
{
    checkNormalisation(KernelType::cubicSpline);
}

TEST(Kernel, gradientFactorMatchesFiniteDifference)
{
    for (KernelType type : {KernelType::wendlandC2, KernelType::cubicSpline})
    {
        const Kernel kernel(type, 1.0);
        for (double r : {0.3, 0.9, 1.1, 1.7})
        {
            const double e = 1e-6;
            const double dWdr = (kernel.w(r + e) - kernel.w(r - e))/(2*e);
            EXPECT_NEAR(kernel.gradFactor(r)*r, dWdr, 1e-6) << "r = " << r;
        }
        EXPECT_EQ(kernel.w(2.0), 0.0);
        EXPECT_EQ(kernel.gradFactor(2.5), 0.0);
    }
}

namespace
{

// -sum_b V_b x_ab (x) grad_a W_ab over particles at the points given (x_b,
// with x_a = 0), each of the volume given: the identity where exact.
Eigen::Matrix2d gradientMoment(const Kernel& kernel, const std::vector<Vector2>& points, double volume)
{
    Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
    for (const Vector2& x : points) m -= volume*kernel.gradFactor(x.norm())*x*x.transpose();
    return m;
}

std::vector<Vector2> squareLattice(double dx)
{
    std::vector<Vector2> points;
    for (int i = -8; i <= 8; ++i)
    {
        for (int j = -8; j <= 8; ++j) points.emplace_back(i*dx, j*dx);
    }
    return points;
}

}  // namespace

TEST(Kernel, latticeNormalisedGradientIsExactOnTheLattice)
{
    const double dx = 3e-3;
    for (KernelType type : {KernelType::wendlandC2, KernelType::cubicSpline})
    {
        for (double hOverDx : {1.0, 1.2, 1.5, 2.0, 3.0})
        {
            const Kernel kernel(type, hOverDx*dx, dx, KernelGradient::latticeNormalised);
            const Eigen::Matrix2d m = gradientMoment(kernel, squareLattice(dx), dx*dx);
            EXPECT_NEAR(m(0, 0), 1, 1e-12) << "h/dx " << hOverDx;
            EXPECT_NEAR(m(1, 1), 1, 1e-12) << "h/dx " << hOverDx;
            EXPECT_NEAR(m(0, 1), 0, 1e-12) << "h/dx " << hOverDx;
            // The value is the analytic kernel's.
            EXPECT_EQ(kernel.w(0.7*dx), Kernel(type, hOverDx*dx).w(0.7*dx));
        }
    }
    const Kernel analytic(KernelType::wendlandC2, 1.2*dx, dx, KernelGradient::analytic);
    EXPECT_NEAR(gradientMoment(analytic, squareLattice(dx), dx*dx)(0, 0), 0.9638, 1e-4);
    EXPECT_NEAR(Kernel::squareLatticeGradientSum(KernelType::wendlandC2, 1.5), 0.9974, 1e-4);
}

// Kernel.H's reason: the analytic sum's shortfall is the spacing's, not the
// square lattice's. On the hexagonal lattice of the same number density the
// normalised gradient is within 0.2 % of exact; the analytic one 3.7 % low.
TEST(Kernel, latticeNormalisedGradientHoldsOnTheHexagonalLattice)
{
    const double dx = 1e-3, h = 1.2*dx;
    const double a = dx*std::sqrt(2/std::sqrt(3.0));  // spacing with dx^2 per particle
    std::vector<Vector2> points;
    for (int i = -10; i <= 10; ++i)
    {
        for (int j = -10; j <= 10; ++j) points.emplace_back(a*(i + 0.5*j), a*j*std::sqrt(3.0)/2);
    }
    const Eigen::Matrix2d normalised = gradientMoment(
        Kernel(KernelType::wendlandC2, h, dx, KernelGradient::latticeNormalised), points, dx*dx);
    const Eigen::Matrix2d analytic = gradientMoment(Kernel(KernelType::wendlandC2, h), points, dx*dx);
    EXPECT_NEAR(normalised(0, 0), 1, 2e-3);
    EXPECT_NEAR(normalised(1, 1), 1, 2e-3);
    EXPECT_LT(analytic(0, 0), 0.965);
}

TEST(TaitEquationOfState, densityInvertsPressure)
{
    const TaitEquationOfState eos{800, 17};
    for (double rho : {790.0, 800.0, 808.0})
    {
        EXPECT_NEAR(eos.density(eos.pressure(rho)), rho, 1e-9);
    }
    EXPECT_EQ(eos.pressure(800), 0.0);
}

TEST(CellList, findsExactlyTheBruteForceNeighbours)
{
    const double support = 0.11;
    // An even and an odd number of cell rows, with and without periodicity,
    // and a period of only 6 cells (the 5 x 5 block nearly wraps onto itself).
    for (double height : {2.0, 1.95, 0.34})
    {
        std::mt19937 random(7);
        std::uniform_real_distribution<double> u(0, 1);
        std::vector<Vector2> x(2000);
        for (Vector2& p : x) p = Vector2(3*u(random), height*u(random));
        for (bool periodic : {false, true})
        {
            Periodicity box;
            if (periodic)
            {
                box.periodic = {true, true};
                box.min = Vector2(0, 0);
                box.max = Vector2(3, height);
            }
            CellList cells(support, box);
            std::vector<Vector2> sorted = x;
            const std::vector<std::size_t> order = cells.build(x);
            for (std::size_t i = 0; i < x.size(); ++i) sorted[i] = x[order[i]];
            cells.build(sorted);
            const std::string where = std::to_string(cells.rows()) + " rows" + (periodic ? ", periodic" : "");
            for (std::size_t i = 0; i < sorted.size(); i += 7)
            {
                std::set<std::size_t> found, expected;
                std::size_t visits = 0;
                cells.forEachNeighbour(sorted[i], [&](std::size_t j, const Vector2& r)
                {
                    if (r.norm() >= support) return;
                    found.insert(j);
                    ++visits;
                });
                for (std::size_t j = 0; j < sorted.size(); ++j)
                {
                    const Vector2 r = box.nearestImage(sorted[i] - sorted[j]);
                    if ((periodic ? r : Vector2(sorted[i] - sorted[j])).norm() < support) expected.insert(j);
                }
                EXPECT_EQ(found, expected) << "particle " << i << ", " << where;
                EXPECT_EQ(visits, found.size()) << "particle " << i << " visited twice, " << where;
            }
        }
    }
}

// The cell sort is the stable sort by cell for any number of threads (its
// bounding box and cells are found in parallel; the run's bits must not
// depend on the thread count).
TEST(CellList, orderIsTheStableSortByCellOnAnyNumberOfThreads)
{
    std::mt19937 random(11);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Vector2> x(5003);
    for (Vector2& p : x) p = Vector2(2*u(random), u(random));
    // Many particles in one cell, and one outside the limits.
    for (std::size_t i = 0; i < 600; ++i) x[i] = Vector2(0.5 + 0.001*(i % 3), 0.5);
    x[7] = Vector2(-5, 9);
    RestoreThreads restore;
    for (int threads : {1, 2, 3, 7})
    {
        omp_set_num_threads(threads);
        CellList cells(0.05);
        cells.limitTo(Vector2(0, 0), Vector2(2, 1));
        const std::vector<std::size_t> order = cells.build(x);
        std::vector<std::size_t> expected(x.size());
        std::iota(expected.begin(), expected.end(), std::size_t(0));
        std::stable_sort(expected.begin(), expected.end(), [&](std::size_t i, std::size_t j)
        {
            return cells.cellOf(x[i]) < cells.cellOf(x[j]);
        });
        EXPECT_EQ(order, expected) << threads << " threads";
        for (std::size_t c = 0; c < cells.cellCount(); ++c)
        {
            for (std::size_t k = cells.begin(c); k < cells.end(c); ++k)
            {
                ASSERT_EQ(std::size_t(cells.cellOf(x[order[k]])), c) << threads << " threads";
            }
        }
    }
}

// The strain-rate viscous form: a rigidly turning pair feels no viscous
// force; on a lattice, for a linear velocity field v = G x, it gives what
// Morris's form gives for the strain part (G + G^T)/2 doubled, so that a
// pure shear (whose strain and rotation halves are equal) gets Morris's force.
TEST(Viscosity, strainRateFormIgnoresRigidRotationAndMatchesMorrisOnShear)
{
    const Kernel kernel(KernelType::wendlandC2, 1.2);
    const double eta2 = 0.01*1.44, omega = 3.0;
    for (const Vector2& r : {Vector2(0.7, 0.3), Vector2(-1.1, 0.9), Vector2(0.2, -1.8)})
    {
        const double r2 = r.squaredNorm(), F = kernel.gradFactor(r.norm());
        const Vector2 rigid = omega*Vector2(-r[1], r[0]);  // v_a - v_b for rotation at omega
        const Vector2 f = strainRateViscosity(1.0, 0.1, 0.1, 1.0, 1.0, rigid, r, 2*2*omega, r2, 1/(r2 + eta2), F);
        EXPECT_NEAR(f.norm(), 0, 1e-15) << r.transpose();
        // Shear v = (gamma y, 0): vorticity -gamma; strain part of v_ab is
        // (gamma r_y/2, gamma r_x/2).
        const double gamma = 2.0;
        const Vector2 shear(gamma*r[1], 0);
        const Vector2 strainPart(0.5*gamma*r[1], 0.5*gamma*r[0]);
        const Vector2 g = strainRateViscosity(1.0, 0.1, 0.1, 1.0, 1.0, shear, r, -2*gamma, r2, 1/(r2 + eta2), F);
        const Vector2 expected = 2*laminarViscosity(1.0, 0.1, 0.1, 1.0, 1.0, strainPart, r2, 1/(r2 + eta2), F);
        EXPECT_NEAR((g - expected).norm(), 0, 1e-12) << r.transpose();
    }
}

// A shift at a free surface keeps its part along the surface, whatever the
// length of the kernel gradient sum across it; no neighbours, no shift.
TEST(ParticleShifting, atAFreeSurfaceOnlyTheShiftAlongItIsKept)
{
    const Vector2 shift(0.3, -0.4);
    for (const Vector2& g : {Vector2(0, 5.0), Vector2(0, -0.01), Vector2(3.0, 4.0)})
    {
        const Vector2 along = alongFreeSurface(shift, g);
        EXPECT_NEAR(along.dot(g), 0, 1e-12*g.norm()) << g.transpose();
        EXPECT_NEAR((shift - along).dot(Vector2(-g[1], g[0])), 0, 1e-12*g.norm()) << g.transpose();
    }
    EXPECT_EQ(alongFreeSurface(shift, Vector2(0, 5.0)), Vector2(0.3, 0));
    EXPECT_EQ(alongFreeSurface(shift, Vector2::Zero()), Vector2::Zero());
}
