#pragma once
// 2D smoothing kernels with support radius 2h. The pair loops need the
// kernel value W and F = (1/r) dW/dr, so that grad_a W_ab = x_ab F.

#include <cmath>

namespace gearSPH
{

enum class KernelType { wendlandC2, cubicSpline };

class Kernel
{
public:
    Kernel(KernelType type, double h)
    :
        type_(type), h_(h),
        // 2D normalisations: Wendland (1995) 7/(4 pi h^2); Monaghan &
        // Lattanzio (1985) cubic spline 10/(7 pi h^2).
        alpha_(type == KernelType::wendlandC2
            ? 7.0/(4.0*M_PI*h*h) : 10.0/(7.0*M_PI*h*h)),
        // Divisions done once: the kernel is evaluated for every pair.
        invH_(1/h),
        gradScale_(alpha_/(h*h))
    {}

    KernelType type() const { return type_; }
    double h() const { return h_; }
    double support() const { return 2*h_; }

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

    // (1/r) dW/dr, finite at r = 0 for the Wendland kernel.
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
        if (r <= 0) return 0;
        const double s = 2 - q;
        return -0.75*alpha_*s*s/(h_*r);
    }

private:
    KernelType type_;
    double h_;
    double alpha_;
    double invH_;       // 1/h
    double gradScale_;  // alpha/h^2
};

}  // namespace gearSPH
