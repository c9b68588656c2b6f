#include "geometry/InvoluteGear.H"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace gearSPH
{

namespace
{

constexpr double infinity = std::numeric_limits<double>::infinity();

// Radial table resolution of the fillet/undercut envelope: with a 9 mm
// deep tooth of m = 4 mm this is a 4 um step, far below any particle
// spacing, and linear interpolation adds an error of order step^2.
constexpr int tableIntervals = 2048;
// Rack positions sampled when tracing the envelope (per radian of roll).
constexpr int samplesPerRadian = 40000;

double involuteFunction(double a) { return std::tan(a) - a; }

// A point of the cutter (rack coordinates u along the rolling pitch line,
// w above it, away from the gear) at roll angle phi, in the gear frame
// where the cut space is centred on +y at phi = 0: the rack rolls without
// slip on the pitch circle (Litvin & Fuentes 2004, §10.3).
Vector2 rackToGear(double u, double w, double phi, double rp)
{
    const double c = std::cos(phi), s = std::sin(phi);
    const double X = u + rp*phi, Y = rp + w;
    return {c*X - s*Y, s*X + c*Y};
}

// Folds one traced curve into the fillet table (tableIntervals steps of
// step from rootRadius), point by point: point(phi, g) gives the curve's
// gear-frame point g at roll angle phi (false where it has none), and each
// segment updates the table radii it spans with its angle from
// toothCentre interpolated there, the least kept.
template<class Point>
void foldIntoFilletTable(std::vector<double>& table, double rootRadius, double step, double toothCentre,
                         Point&& point, double phiBegin, double phiEnd)
{
    const int n = std::max(16, static_cast<int>((phiEnd - phiBegin)*samplesPerRadian));
    Vector2 previous = Vector2::Zero();
    bool havePrevious = false;
    for (int i = 0; i <= n; ++i)
    {
        const double phi = phiBegin + (phiEnd - phiBegin)*i/n;
        Vector2 g;
        if (!point(phi, g)) { havePrevious = false; continue; }
        const Vector2 polar(g.norm(), std::atan2(g[1], g[0]) - toothCentre);
        if (havePrevious)
        {
            const double r0 = std::min(previous[0], polar[0]);
            const double r1 = std::max(previous[0], polar[0]);
            int j0 = static_cast<int>(std::ceil((r0 - rootRadius)/step));
            int j1 = static_cast<int>(std::floor((r1 - rootRadius)/step));
            j0 = std::max(j0, 0);
            j1 = std::min(j1, tableIntervals);
            for (int j = j0; j <= j1; ++j)
            {
                const double R = rootRadius + j*step;
                const double f = r1 > r0 ? (R - previous[0])/(polar[0] - previous[0]) : 0;
                const double psi = previous[1] + std::clamp(f, 0.0, 1.0)*(polar[1] - previous[1]);
                table[j] = std::min(table[j], psi);
            }
        }
        previous = polar;
        havePrevious = true;
    }
}

}  // namespace

InvoluteGear::InvoluteGear(const InvoluteGearParameters& p)
    : parameters_(p)
{
    if (p.teeth <= 0)
    {
        throw InvoluteGearError("teeth", "a gear needs a positive number of teeth, not "
                                + std::to_string(p.teeth));
    }
    if (!(p.module > 0))
    {
        throw InvoluteGearError("module", "the module must be positive, not " + str(p.module));
    }
    // Gearboxes' modules run from a fraction of a millimetre to some 50 mm:
    // 4 for 4 mm would be a gear tens of metres across.
    if (p.module > 0.1)
    {
        throw InvoluteGearError("module", "a module of " + str(p.module) + " m is more than 0.1 m: the module is "
                                "in metres (" + str(p.module) + " mm would be " + str(p.module/1000) + " m)");
    }
    if (!(p.pressureAngle > 0 && p.pressureAngle < pi/4))
    {
        throw InvoluteGearError("pressureAngle",
            "the pressure angle must lie between 0 and 45 deg, not "
            + str(p.pressureAngle*180/pi) + " deg");
    }
    if (!(p.addendum > 0))
    {
        throw InvoluteGearError("addendum", "the addendum must be positive, not " + str(p.addendum));
    }
    if (!(p.dedendum > 0))
    {
        throw InvoluteGearError("dedendum", "the dedendum must be positive, not " + str(p.dedendum));
    }
    if (!(p.rootFillet >= 0))
    {
        throw InvoluteGearError("rootFillet", "the root fillet radius must not be negative");
    }
    if (!(p.backlash >= 0))
    {
        throw InvoluteGearError("backlash", "the backlash must not be negative");
    }

    const double m = p.module, alpha = p.pressureAngle, x = p.profileShift;
    pitchRadius_ = 0.5*m*p.teeth;
    baseRadius_ = pitchRadius_*std::cos(alpha);
    tipRadius_ = pitchRadius_ + (p.addendum + x)*m;
    rootRadius_ = pitchRadius_ - (p.dedendum - x)*m;
    if (!(rootRadius_ > 0))
    {
        // A negative shift lowers the root circle; a positive one raises it.
        throw InvoluteGearError(x < 0 ? std::vector<std::string>{"profileShift", "dedendum", "teeth"}
                                      : std::vector<std::string>{"dedendum", "teeth"},
            "the root circle (radius " + str(rootRadius_) + " m = r - (dedendum - x) m) "
            "does not lie outside the centre: too few teeth for this dedendum and profile shift");
    }
    const double pitchThickness =
        m*(0.5*pi + 2*x*std::tan(alpha)) - 0.5*p.backlash;
    pitchHalfAngle_ = 0.5*pitchThickness/pitchRadius_ + involuteFunction(alpha);

    tabulateFillet();

    // Half the backlash comes off each tooth's thickness on the pitch
    // circle: where the teeth are pointed with it but not without, it is
    // the backlash that is wrong (a few hundredths of a module, in metres).
    const double backlashHalfAngle = 0.25*p.backlash/pitchRadius_;
    if (!(involuteHalfAngle(tipRadius_) > 0) && involuteHalfAngle(tipRadius_) + backlashHalfAngle > 0)
    {
        throw InvoluteGearError("backlash",
            "the teeth are pointed: the backlash of " + str(p.backlash) + " m thins each tooth by half of it on "
            "the pitch circle, so that their flanks meet below the tip circle (radius " + str(tipRadius_)
            + " m); the backlash is in metres, a few hundredths of the module (0.04 module is "
            + str(0.04*m) + " m)");
    }
    if (!(toothHalfAngle(tipRadius_) > 0))
    {
        // A positive shift thins the tip; a negative one thickens it.
        throw InvoluteGearError(x > 0 ? std::vector<std::string>{"profileShift", "addendum", "teeth", "pressureAngle"}
                                      : std::vector<std::string>{"addendum", "teeth", "pressureAngle"},
            "the teeth are pointed: their flanks meet below the tip circle (radius "
            + str(tipRadius_) + " m); lower the addendum or the profile shift");
    }
    buildOutline();
}

InvoluteGear InvoluteGear::cylinder(double radius)
{
    if (!(radius > 0))
    {
        throw InvoluteGearError("radius", "a cylinder's radius must be positive, not " + str(radius));
    }
    InvoluteGear c;
    c.pitchRadius_ = c.baseRadius_ = c.tipRadius_ = c.rootRadius_ = c.formRadius_ = radius;
    // Vertices 0.5 deg apart: the chord lies within 1e-5 radius of the arc.
    const int n = 720;
    c.outline_.reserve(n);
    for (int i = 0; i < n; ++i)
    {
        const double a = 2*pi*i/n;
        c.outline_.push_back(Vector2(radius*std::cos(a), radius*std::sin(a)));
    }
    return c;
}

double InvoluteGear::angularPitch() const
{
    return isCylinder() ? 2*pi : 2*pi/parameters_.teeth;
}

double InvoluteGear::undercutLimitTeeth() const
{
    const InvoluteGearParameters& p = parameters_;
    const double sinA = std::sin(p.pressureAngle);
    // Depth below the datum line of the cutter's straight flank: the
    // dedendum less what the tip rounding takes of it.
    const double flankDepth = p.dedendum - p.rootFillet*(1 - sinA);
    return 2*(flankDepth - p.profileShift)/(sinA*sinA);
}

double InvoluteGear::involuteHalfAngle(double r) const
{
    // inv(alpha_r) with cos(alpha_r) = rb/r: tan(alpha_r) = sqrt(r^2 - rb^2)/rb.
    const double rb = baseRadius_;
    const double invAr = std::sqrt(std::max(r*r - rb*rb, 0.0))/rb - std::acos(std::min(rb/r, 1.0));
    return pitchHalfAngle_ - invAr;
}

double InvoluteGear::tableHalfAngle(double r) const
{
    const double s = (r - rootRadius_)/tableStep_;
    const int j = std::clamp(static_cast<int>(std::floor(s)), 0, tableIntervals - 1);
    const double a = filletTable_[j], b = filletTable_[j + 1];
    if (std::isinf(a)) return b;
    if (std::isinf(b)) return a;
    const double f = std::clamp(s - j, 0.0, 1.0);
    return a + f*(b - a);
}

double InvoluteGear::toothHalfAngle(double r) const
{
    if (isCylinder()) return r <= tipRadius_ ? pi : 0;
    if (r < rootRadius_) return pi/parameters_.teeth;
    if (r > tipRadius_) return 0;
    double psi = tableHalfAngle(r);
    if (r >= involuteLow_) psi = std::min(psi, involuteHalfAngle(r));
    return std::clamp(psi, 0.0, pi/parameters_.teeth);
}

double InvoluteGear::toothThicknessAtRadius(double r) const
{
    return 2*r*toothHalfAngle(r);
}

// The cutter: a rack tooth (the gear's space) of half-width
// t(w) = td + (w - x m) tan(alpha) between its tip line w = (x - hf) m and
// the gear's tip, its two tip corners rounded with radius rho m. Its right
// flank cuts the left flank of the tooth centred on the polar angle
// pi/2 - pi/z. Every point of the cutter that touches the gear at some roll
// angle phi has its normal through the rolling point I = (-r phi, 0)
// (the envelope condition, Litvin & Fuentes 2004, §6.1); the space at radius
// R reaches as far as the most extreme of those points at R.
//   - Straight flank, contact above the base circle: the involute, computed
//     exactly by involuteHalfAngle, from the form radius up.
//   - Straight flank, contact beyond the base-circle tangent point (only
//     when the cutter undercuts): the reversed involute branch that cuts
//     into the flank's foot.
//   - The rounding: the trochoid's offset (the fillet), traced here with
//     the full circle, which lies inside the cutter, so that no traced point
//     ever cuts more than the cutter does.
void InvoluteGear::tabulateFillet()
{
    const InvoluteGearParameters& p = parameters_;
    const double m = p.module, alpha = p.pressureAngle, x = p.profileShift;
    const double rp = pitchRadius_, rho = p.rootFillet*m;
    const double cosA = std::cos(alpha), sinA = std::sin(alpha), tanA = std::tan(alpha);
    const double td = 0.25*pi*m + 0.25*p.backlash;  // half the cutter tooth on its datum line
    const double wTip = (x - p.dedendum)*m;
    const double wc = wTip + rho;
    const double uc = td + (wc - x*m)*tanA - rho/cosA;
    if (uc < 0)
    {
        throw InvoluteGearError("rootFillet",
            "the root fillet radius " + str(p.rootFillet) + " (in modules) is too large "
            "for the cutter's tip (its two roundings would overlap): at most "
            + str(p.rootFillet + uc*cosA/(m*(1 - sinA))));
    }
    // Lowest point of the straight flank (where the rounding takes over) and
    // its distance along the line of action from the rolling point.
    const double wTangent = wc - rho*sinA;
    const double lambdaTangent = -wTangent/sinA;
    const double lambdaBase = rp*sinA;  // the base circle's tangent point
    undercut_ = lambdaTangent > lambdaBase;
    involuteLow_ = undercut_
        ? baseRadius_
        : std::sqrt(baseRadius_*baseRadius_
                    + (lambdaBase - lambdaTangent)*(lambdaBase - lambdaTangent));

    const double toothCentre = 0.5*pi - pi/p.teeth;
    tableStep_ = (tipRadius_ - rootRadius_)/tableIntervals;
    filletTable_.assign(tableIntervals + 1, infinity);
    // The cutter's tip line cuts the root arc, pi/2 +- uc/r wide.
    rootFlatHalfAngle_ = uc/rp;
    filletTable_[0] = pi/p.teeth - rootFlatHalfAngle_;

    // Folds one traced curve into the table.
    auto trace = [&](auto&& point, double phiBegin, double phiEnd)
    {
        foldIntoFilletTable(filletTable_, rootRadius_, tableStep_, toothCentre, point, phiBegin, phiEnd);
    };

    // The rounding's far side from I (the side facing the gear).
    auto fillet = [&](double phi, Vector2& g)
    {
        const Vector2 c(uc, wc), I(-rp*phi, 0);
        const Vector2 e = (c - I).normalized();
        const Vector2 q = c + rho*e;
        g = rackToGear(q[0], q[1], phi, rp);
        return g.norm() <= tipRadius_ + tableStep_;
    };
    // Straight-flank contacts beyond the base tangent point (undercut).
    auto reversedInvolute = [&](double phi, Vector2& g)
    {
        const double lambda = (td - x*m*tanA + rp*phi)*cosA;
        if (lambda < lambdaBase || lambda > lambdaTangent) return false;
        g = rackToGear(-rp*phi + lambda*cosA, -lambda*sinA, phi, rp);
        return true;
    };
    // Roll angles: the rounding's bottom touches the root at phi = -uc/r and
    // its flank tangent point at the flank's own contact; a generous margin
    // each side costs little and traced points can never over-cut.
    const double phiBottom = -uc/rp;
    const double phiTangent = (lambdaTangent/cosA - td + x*m*tanA)/rp;
    const double margin = 0.5*angularPitch() + 4*m/rp;
    if (rho > 0) trace(fillet, phiBottom - margin, phiTangent + margin);
    if (undercut_)
    {
        const double phiBase = (lambdaBase/cosA - td + x*m*tanA)/rp;
        trace(reversedInvolute, phiBase, phiTangent);
    }
    if (rho == 0)
    {
        // A sharp cutter corner: its path (a trochoid) is the fillet.
        auto corner = [&](double phi, Vector2& g)
        {
            g = rackToGear(td + (wTip - x*m)*tanA, wTip, phi, rp);
            return g.norm() <= tipRadius_ + tableStep_;
        };
        trace(corner, phiBottom - margin, phiTangent + margin);
    }

    fillUnreachedFilletRadii();
    findFormRadius();
}

void InvoluteGear::fillUnreachedFilletRadii()
{
    // Below the involute's lowest radius the envelope must cover every
    // radius; a table radius that no traced segment reached takes its
    // neighbour's value.
    for (int j = 1; j <= tableIntervals; ++j)
    {
        const double R = rootRadius_ + j*tableStep_;
        if (R < involuteLow_ && std::isinf(filletTable_[j])) filletTable_[j] = filletTable_[j - 1];
    }
}

void InvoluteGear::findFormRadius()
{
    // The lowest radius from which the involute bounds the tooth all the
    // way to the tip.
    formRadius_ = tipRadius_;
    for (int j = tableIntervals; j >= 0; --j)
    {
        const double R = rootRadius_ + j*tableStep_;
        if (R < involuteLow_ || involuteHalfAngle(R) > filletTable_[j]) break;
        formRadius_ = R;
    }
    formRadius_ = std::max(formRadius_, involuteLow_);
}

void InvoluteGear::buildOutline()
{
    const int z = parameters_.teeth;
    const double pitch = angularPitch();
    // Radii of the flank vertices: the fillet and the involute each get
    // their own share, so that the fillet's curvature is resolved too.
    std::vector<double> radii;
    const int filletPoints = 24, involutePoints = 40;
    const double rForm = std::clamp(formRadius_, rootRadius_, tipRadius_);
    for (int i = 0; i < filletPoints; ++i)
    {
        // Denser near the root, where the fillet turns fastest.
        const double f = static_cast<double>(i)/filletPoints;
        radii.push_back(rootRadius_ + (rForm - rootRadius_)*f*f);
    }
    for (int i = 0; i <= involutePoints; ++i)
    {
        radii.push_back(rForm + (tipRadius_ - rForm)*i/involutePoints);
    }
    const int arcPoints = 6;
    const double psiTip = toothHalfAngle(tipRadius_);
    const double psiRoot = filletTable_[0];

    outline_.clear();
    outline_.reserve(z*(2*radii.size() + 2*arcPoints));
    auto polar = [](double r, double theta) { return Vector2(r*std::cos(theta), r*std::sin(theta)); };
    for (int k = 0; k < z; ++k)
    {
        const double centre = k*pitch;
        for (double r : radii) outline_.push_back(polar(r, centre - toothHalfAngle(r)));
        for (int i = 1; i < arcPoints; ++i)
        {
            outline_.push_back(polar(tipRadius_, centre - psiTip + 2*psiTip*i/arcPoints));
        }
        for (auto r = radii.rbegin(); r != radii.rend(); ++r)
        {
            outline_.push_back(polar(*r, centre + toothHalfAngle(*r)));
        }
        const double rootBegin = centre + psiRoot, rootEnd = centre + pitch - psiRoot;
        for (int i = 1; i < arcPoints; ++i)
        {
            outline_.push_back(polar(rootRadius_, rootBegin + (rootEnd - rootBegin)*i/arcPoints));
        }
    }
}

bool InvoluteGear::contains(const Vector2& xg) const { return contains(xg, 0); }

bool InvoluteGear::contains(const Vector2& xg, double inset) const
{
    const double r = xg.norm();
    if (r > tipRadius_ - inset) return false;
    if (r < rootRadius_ - inset || isCylinder()) return true;
    const double pitch = angularPitch();
    const double theta = std::atan2(xg[1], xg[0]);
    const double local = theta - pitch*std::round(theta/pitch);
    return std::abs(local) <= toothHalfAngle(std::max(r, rootRadius_)) - inset/r;
}

}  // namespace gearSPH
