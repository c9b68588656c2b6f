#pragma once
// The 2D shape of an external spur gear as a rack cutter generates it: an
// involute flank from the form circle to the tip, a root fillet (the envelope
// of the cutter's tip rounding, trochoidal) down to the root circle, and the
// undercut that a cutter makes on gears with too few teeth.
//
// Geometry follows the usual gear-cutting construction (e.g. Litvin & Fuentes,
// "Gear Geometry and Applied Theory", 2nd ed., 2004, ch. 10-11; ISO 21771):
//   pitch radius   r  = m z / 2
//   base radius    rb = r cos(alpha)
//   tip radius     ra = r + (addendum + x) m          (no tip shortening)
//   root radius    rf = r - (dedendum - x) m
//   pitch thickness s  = m (pi/2 + 2 x tan(alpha)) - backlash/2
//   involute half-angle at radius R: s/(2r) + inv(alpha) - inv(alpha_R),
//   inv(a) = tan(a) - a, cos(alpha_R) = rb/R.
//
// Frame: gear centre at the origin, angle 0; tooth 0 is centred on the +x
// axis, tooth k on the polar angle 2 pi k / z.

#include "dictionary/FatalError.H"
#include "dictionary/Vector2.H"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace gearSPH
{

// v turned counter-clockwise by angle [rad].
inline Vector2 rotated(const Vector2& v, double angle)
{
    const double c = std::cos(angle), s = std::sin(angle);
    return {c*v[0] - s*v[1], s*v[0] + c*v[1]};
}

struct InvoluteGearParameters
{
    int teeth = 0;              // z
    double module = 0;          // m [m]
    double pressureAngle = 0;   // alpha [rad] of the generating rack
    double addendum = 1.0;      // tip height above the pitch circle / m
    double dedendum = 1.25;     // root depth below the pitch circle / m
    double rootFillet = 0.38;   // radius of the cutter's tip rounding / m
    double profileShift = 0;    // x: cutter moved outward by x m
    // Circumferential backlash [m] on the pitch circle of the pair; this gear
    // is thinned by half of it (the partner takes the other half when it is
    // given the same value).
    double backlash = 0;
};

// A parameter set that gives no gear. parameter() is the name of the
// offending member of InvoluteGearParameters, which is also its gearDict
// keyword, so that a reader can locate the error at the entry.
class InvoluteGearError : public FatalError
{
public:
    // parameters: those that set what is wrong, the likeliest first; a
    // reader points at the first of them its input states.
    InvoluteGearError(std::vector<std::string> parameters, const std::string& message)
        : FatalError(message), parameters_(std::move(parameters)) {}
    InvoluteGearError(std::string parameter, const std::string& message)
        : InvoluteGearError(std::vector<std::string>{std::move(parameter)}, message) {}
    const std::string& parameter() const { return parameters_.front(); }
    const std::vector<std::string>& parameters() const { return parameters_; }
private:
    std::vector<std::string> parameters_;
};

class InvoluteGear
{
public:
    // Throws InvoluteGearError (no location; readers add theirs) when the
    // parameters give no gear: non-positive teeth or module, a pressure angle
    // outside (0, 45) deg, a root circle at or below the centre, a fillet too
    // large for the cutter's tip, or pointed teeth (no thickness at the tip).
    explicit InvoluteGear(const InvoluteGearParameters& parameters);

    // A plain cylinder of the given radius: no teeth (teeth() is 0), its
    // tip, root, pitch, base and form circles all at the radius, one
    // "tooth" spanning the full turn. For turning parts without teeth
    // (rollers, shafts, the Taylor-Couette rotor). Radius must be > 0.
    static InvoluteGear cylinder(double radius);
    bool isCylinder() const { return parameters_.teeth == 0; }

    const InvoluteGearParameters& parameters() const { return parameters_; }
    int teeth() const { return parameters_.teeth; }
    double module() const { return parameters_.module; }
    double pressureAngle() const { return parameters_.pressureAngle; }

    double pitchRadius() const { return pitchRadius_; }
    double baseRadius() const { return baseRadius_; }
    double tipRadius() const { return tipRadius_; }
    double rootRadius() const { return rootRadius_; }
    // Lowest radius of the involute flank (where the root fillet, or the
    // undercut, begins).
    double formRadius() const { return formRadius_; }
    // Angular pitch 2 pi / z [rad] (2 pi for a cylinder).
    double angularPitch() const;

    // The rack cutter's straight flank reaches inside the base circle:
    // the involute is cut away near its foot (Litvin & Fuentes §10.6).
    bool undercut() const { return undercut_; }
    // Fewest teeth without undercut at this gear's profile shift (not an
    // integer): 2 (h - x) / sin^2(alpha), h the depth of the cutter's
    // straight flank below its datum line / m.
    double undercutLimitTeeth() const;

    // Half the angle a tooth subtends at radius r [rad]: pi/z below the
    // root circle (all solid), 0 above the tip.
    double toothHalfAngle(double r) const;
    // The tooth's arc thickness at radius r [m] (2 r toothHalfAngle(r)):
    // on the pitch circle, m (pi/2 + 2 x tan(alpha)) - backlash/2.
    double toothThicknessAtRadius(double r) const;

    // Closed polygon (last vertex not repeated), counter-clockwise, gear
    // frame: per tooth, its right flank root to tip, tip arc, left flank,
    // then the root arc to the next tooth.
    const std::vector<Vector2>& outline() const { return outline_; }

    // A point (gear frame, angle 0) inside the solid outline. Uses the polar
    // angle modulo the tooth pitch and the radius, not a polygon scan.
    bool contains(const Vector2& xInGearFrame) const;
    // Inside the outline shrunk by about `inset` [m] (radially at the tip and
    // root, tangentially on the flanks): tolerant tests of overlap.
    bool contains(const Vector2& xInGearFrame, double inset) const;

private:
    InvoluteGear() = default;
    double involuteHalfAngle(double r) const;
    double tableHalfAngle(double r) const;
    // The fillet's (and an undercut's) half-angle at each radius from the
    // root, traced from the cutter, and the form radius from it.
    void tabulateFillet();
    // Its parts after the tracing: a radius below the involute that no
    // traced segment reached takes its neighbour's angle; the form radius.
    void fillUnreachedFilletRadii();
    void findFormRadius();
    void buildOutline();

    InvoluteGearParameters parameters_;
    double pitchRadius_ = 0, baseRadius_ = 0, tipRadius_ = 0, rootRadius_ = 0;
    double formRadius_ = 0;
    double involuteLow_ = 0;  // lowest radius the straight flank generates
    double pitchHalfAngle_ = 0;  // involute constant s/(2r) + inv(alpha)
    double rootFlatHalfAngle_ = 0;  // half the root arc of a space [rad]
    bool undercut_ = false;
    // toothHalfAngle on a uniform radial table over [rf, ra], from the
    // fillet's envelope and the undercut; +inf where only the involute acts.
    std::vector<double> filletTable_;
    double tableStep_ = 0;
    std::vector<Vector2> outline_;
};

}  // namespace gearSPH
