#pragma once
// 2D smoothing kernels with support radius 2h. The pair loops need the
// kernel value W and F = (1/r) dW/dr, so that grad_a W_ab = x_ab F.

#include "dictionary/Vector2.H"

#include <cmath>

namespace gearSPH
{

enum class KernelType { wendlandC2, cubicSpline };

// How the gradient is scaled (sphDict kernelGradient).
enum class KernelGradient
{
    // dW/dr divided by its sum over the square lattice of spacing dx, so
    // that there sum_b V_b x_ab (x) grad_a W_ab = -I exactly. Particles keep
    // about that spacing wherever they are: at h = 1.2 dx the Wendland sum
    // is 0.964 on the square lattice, 0.963 on the hexagonal one and 0.962
    // (mean) with every particle moved by up to 0.1 dx, so the analytic
    // gradient puts every pressure force, divergence, viscous stress and
    // heat flux 3.6 % low at any resolution (0.26 % at 1.5 dx). Normalised,
    // the Wendland sum on the hexagonal lattice is within 2.2 % of 1 from
    // 1 to 2 dx (analytic: 4.5 % low at 1.1 dx). The cubic spline's sums
    // straddle 1 (0.991 square, 1.026 hexagonal at 1.2 dx): there the
    // normalisation gains nothing.
    latticeNormalised,
    analytic  // dW/dr as written, normalised over the continuum
};

// As sphDict spells them.
inline const char* kernelName(KernelType type)
{
    return type == KernelType::wendlandC2 ? "WendlandC2" : "cubicSpline";
}
inline const char* kernelGradientName(KernelGradient gradient)
{
    return gradient == KernelGradient::latticeNormalised ? "latticeNormalised" : "analytic";
}

class Kernel
{
public:
    // The analytic gradient.
    Kernel(KernelType type, double h)
    :
        type_(type), h_(h),
        // 2D normalisations: Wendland (1995) 7/(4 pi h^2); Monaghan &
        // Lattanzio (1985) cubic spline 10/(7 pi h^2).
        alpha_(type == KernelType::wendlandC2
            ? 7.0/(4.0*pi*h*h) : 10.0/(7.0*pi*h*h)),
        // Divisions done once: the kernel is evaluated for every pair.
        invH_(1/h),
        gradScale_(alpha_/(h*h))
    {}

    // The gradient as sphDict's kernelGradient says, for particles dx apart.
    Kernel(KernelType type, double h, double dx, KernelGradient gradient)
    :
        Kernel(type, h)
    {
        if (gradient == KernelGradient::latticeNormalised)
        {
            gradientFactor_ = 1/squareLatticeGradientSum(type, h/dx);
            gradScale_ *= gradientFactor_;
        }
    }

    // One diagonal entry of -sum_b V_b x_ab (x) grad_a W_ab over the square
    // lattice with the analytic gradient (1 over the continuum).
    static double squareLatticeGradientSum(KernelType type, double hOverDx)
    {
        const Kernel kernel(type, hOverDx);  // lattice spacing 1
        const int n = static_cast<int>(std::ceil(kernel.support()));
        double sum = 0;
        for (int i = -n; i <= n; ++i)
        {
            for (int j = -n; j <= n; ++j) sum -= i*i*kernel.gradFactor(std::hypot(i, j));
        }
        return sum;
    }

    double h() const { return h_; }
    double support() const { return 2*h_; }
    // What the analytic gradient is multiplied by (1 where analytic).
    double gradientFactor() const { return gradientFactor_; }

    double w(double r) const
    {
        const double q = r*invH_;
        if (q >= 2) return 0;
        if (type_ == KernelType::wendlandC2)
        {
            const double s = 1 - 0.5*q;
            return alpha_*s*s*s*s*(2*q + 1);
        }
        if (q < 1) return alpha_*(1 - 1.5*q*q + 0.75*q*q*q);
        const double s = 2 - q;
        return alpha_*0.25*s*s*s;
    }

    // (1/r) dW/dr, finite at r = 0 for both kernels.
    double gradFactor(double r) const
    {
        const double q = r*invH_;
        if (q >= 2) return 0;
        if (type_ == KernelType::wendlandC2)
        {
            const double s = 1 - 0.5*q;
            return -5*gradScale_*s*s*s;
        }
        if (q < 1) return gradScale_*(-3 + 2.25*q);
        const double s = 2 - q;
        return -0.75*gradScale_*h_*s*s/r;
    }

private:
    KernelType type_;
    double h_;
    double alpha_;
    double invH_;       // 1/h
    double gradScale_;  // alpha/h^2, times gradientFactor_
    double gradientFactor_ = 1;
};

}  // namespace gearSPH
