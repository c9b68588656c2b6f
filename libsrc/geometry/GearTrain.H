#pragma once
// The gears of a case (system/gearDict): shape, placement, prescribed
// rotation and start temperature, and the meshing rules that place a gear
// against its partner (model.md §3, §7).
//
//   gears
//   {
//       wheel  { teeth 60; module 4e-3; centre (0.28 0.14 0); speed 15;
//                sense clockwise; temperature 333; }
//       pinion { teeth 45; module 4e-3; meshWith wheel; temperature 333; }
//   }
//
// A plain cylinder (a roller, a shaft; no teeth) gives `radius` instead of
// teeth and module:   roller { radius 0.05; centre (0 0 0); speed 100;
// sense clockwise; temperature 333; }   It meshes with nothing.
//
// A gear with `meshWith` gets its centre at the working centre distance
// along `lineOfCentres` from its partner, a phase that puts its teeth into
// the partner's spaces, and by default the speed Omega2 = Omega1 z1/z2 in
// the opposite sense.

#include "dictionary/Dictionary.H"
#include "geometry/InvoluteGear.H"

#include <optional>
#include <string>
#include <vector>

namespace gearSPH
{

// A speed as gearDict writes it: "15 rpm clockwise" (omega in rad/s, + counter-clockwise).
std::string speedInWords(double omega);

struct Gear
{
    std::string name;
    int body = -1;             // index in gearDict order = particles' body id
    InvoluteGear shape;
    Vector2 centre = Vector2::Zero();  // [m]
    double phase = 0;          // [rad] angle of tooth 0 from +x at t = 0
    double omega = 0;          // [rad/s] full speed, + counter-clockwise
    double rampTime = 0;       // [s] speed rises linearly from 0 over it
    // [rad] added to the rotation where a restart's speed or rampTime is
    // not the run's before (continueGearRotations): the gear turns on from
    // the angle it had reached.
    double angleOffset = 0;
    double temperature = 0;    // [K] start temperature
    double boreRadius = 0;     // [m] 0 = no bore
    double rimThickness = 0;   // [m] below the root circle; 0 = full disc
    int meshesWith = -1;       // body of the partner given by meshWith, -1 none
    double centreDistance = 0; // [m] to the partner (0 without one)
    // [m] along the axis (a gear placed by meshWith takes its partner's
    // unless it gives its own). Oil sealed between this gear's teeth and
    // another's that has one too leaks axially across the narrower face
    // (LeapFrog's axial leak); absent: the 2D plane has no way out there.
    std::optional<double> faceWidth = std::nullopt;
    // gearDict's `material NAME;`: a material of constant/gearProperties
    // (sph/Material.H); empty: that file's own.
    std::string material = "";

    // Rotation [rad] from the t = 0 configuration: omega t^2/(2 ramp) during
    // the ramp, omega (t - ramp/2) after it, plus angleOffset.
    double angle(double t) const;
    // The same without angleOffset: as if omega and rampTime held since t = 0.
    double angleFromRest(double t) const;
    double angularVelocity(double t) const;      // [rad/s]
    double angularAcceleration(double t) const;  // [rad/s^2]
    // At full speed, how fast a flank moves along its normal [m/s]: Omega r_b
    // all over an involute flank; 0 for a cylinder, whose surface moves
    // along itself.
    double flankNormalSpeed() const;

    // The solid's inner radius: the bore, or the rim's inside (0 for a disc).
    double innerRadius() const;
    // A point of the gear frame (centre at the origin, tooth 0 on +x) in the
    // solid: inside the outline and outside the bore / inside the rim.
    bool solidContains(const Vector2& xInGearFrame) const;
    // The world point x in the gear frame at time t.
    Vector2 toGearFrame(const Vector2& x, double t) const;
    // The inverse: a gear-frame point in the world at time t.
    Vector2 toWorld(const Vector2& xInGearFrame, double t) const;
    // A world point inside the gear solid at time t.
    bool contains(const Vector2& x, double t) const;
    // A world point inside the gear's outline (bore and rim included) at t:
    // where no fluid may start.
    bool outlineContains(const Vector2& x, double t) const;
};

// Reads and validates gearDict's `gears` (errors at the offending keyword;
// warnings on stderr for undercut and for pairs that do not mesh
// kinematically). body = index in file order.
std::vector<Gear> readGears(const Dictionary& gearDict);

// The gears' names, by body id.
std::vector<std::string> gearNames(const std::vector<Gear>& gears);

// Centre distance at which two external gears of one module and pressure
// angle mesh without backlash from their profile shifts alone (their
// backlash thinning then shows as play):
//   inv(alpha_w) = inv(alpha) + 2 tan(alpha) (x1 + x2)/(z1 + z2),
//   a = (rb1 + rb2)/cos(alpha_w)   (ISO 21771 §5.2; = m (z1 + z2)/2 unshifted).
double workingCentreDistance(const InvoluteGear& a, const InvoluteGear& b);

// Phase of gear b (centre along `direction` from a's centre) that puts a
// tooth of b into a space of a on the line of centres, given a's phase:
//   phase_b = beta + pi - (z_a/z_b)(phase_a + pi/z_a - beta),  beta = arg(direction)
// (rolling pitch circles map a's space centres onto b's tooth centres).
double meshingPhase(const InvoluteGear& a, double phaseA, const Vector2& direction,
                    const InvoluteGear& b);

// Transverse contact ratio at centre distance a:
//   eps = (sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin(alpha_w))/(pi m cos(alpha)),
//   cos(alpha_w) = (rb1 + rb2)/a.  0 when the tip circles do not reach.
double contactRatio(const InvoluteGear& a, const InvoluteGear& b, double centreDistance);

// Two outlines, each at its centre and rotation angle: does a vertex of one
// lie inside the other by more than tolerance [m]?
bool outlinesOverlap(const InvoluteGear& a, const Vector2& centreA, double angleA,
                     const InvoluteGear& b, const Vector2& centreB, double angleB,
                     double tolerance);

// The check of a meshing pair: from the phases at t = 0, a turns through
// one tooth pitch and b through -(z_a/z_b) times as much (ideal meshing) in
// `steps` steps. Returns a's rotation [rad] at the first overlap (by more
// than tolerance [m], default 1e-6 module; a negative one asks whether they
// come that close), or nothing if they never overlap.
std::optional<double> overlapOverToothPass(const Gear& a, const Gear& b, int steps = 400,
                                           std::optional<double> tolerance = std::nullopt);

}  // namespace gearSPH
