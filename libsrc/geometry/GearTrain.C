#include "geometry/GearTrain.H"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

namespace gearSPH
{

namespace
{

constexpr double degree = pi/180;
constexpr double rpm = 2*pi/60;  // [rad/s] per revolution per minute

// A FatalError's report, printed as a warning: same place, same form.
void warn(const Dictionary& dict, const std::string& key,
          const std::string& message, const std::string& hint = {})
{
    std::cerr << FatalError(message, dict.where(key), hint).reportAs("--> gearSPH WARNING") << std::endl;
}

double involuteFunction(double a) { return std::tan(a) - a; }

// "'wheel' turns 15 rpm clockwise (x 60 teeth = 900)": for kinematic warnings.
std::string motion(const Gear& g)
{
    return "'" + g.name + "' turns " + speedInWords(g.omega) + " (x " + std::to_string(g.shape.teeth())
         + " teeth = " + str(std::abs(g.omega)/rpm*g.shape.teeth()) + ")";
}

// A number that must be > 0 when given, else the default (recorded).
double positiveOrDefault(const Dictionary& d, const std::string& key, double fallback)
{
    const double v = d.getOrDefault<double>(key, fallback);
    if (!(v > 0)) d.fail(key, "'" + key + "' must be positive, got " + str(v));
    return v;
}

double nonNegativeOrDefault(const Dictionary& d, const std::string& key, double fallback)
{
    const double v = d.getOrDefault<double>(key, fallback);
    if (!(v >= 0)) d.fail(key, "'" + key + "' must not be negative, got " + str(v));
    return v;
}

// The gear above this one in gears that meshWith places it against, and
// what meshing forbids beside it (a centre, a phase); nullptr where the
// gear has no meshWith.
const Gear* meshPartner(const Dictionary& d, const std::string& name, const std::vector<std::string>& keys,
                        const std::vector<Gear>& above)
{
    if (!d.found("meshWith")) return nullptr;
    const std::string partnerName = d.get<std::string>("meshWith");
    const std::vector<std::string> names = gearNames(above);
    const auto at = std::find(names.begin(), names.end(), partnerName);
    if (at == names.end())
    {
        if (partnerName == name)
        {
            d.fail("meshWith", "gear '" + name + "' cannot mesh with itself");
        }
        if (std::find(keys.begin(), keys.end(), partnerName) != keys.end())
        {
            d.fail("meshWith", "gear '" + partnerName + "' must come before '" + name
                   + "' in gears: a gear meshes with one defined above it");
        }
        const std::string near = Dictionary::nearest(partnerName, names);
        d.fail("meshWith", "no gear '" + partnerName + "' above '" + name + "' in gears",
               near.empty() ? std::string() : "did you mean '" + near + "'?");
    }
    const Gear* partner = &above[at - names.begin()];
    if (d.found("centre"))
    {
        d.fail("centre", "gear '" + name + "' has both centre and meshWith",
               "give meshWith (and optionally centreDistance, lineOfCentres) "
               "or centre, not both");
    }
    if (d.found("phase"))
    {
        d.fail("phase", "the phase of gear '" + name + "' follows from its partner '"
               + partner->name + "': its teeth must sit in the partner's spaces",
               "remove phase (or place the gear with centre instead of meshWith)");
    }
    return partner;
}

// A plain cylinder's shape (radius), where no entry of teeth is given.
InvoluteGear readCylinder(const Dictionary& d, const std::string& name, const Gear* partner)
{
    if (d.found("teeth"))
    {
        d.fail("radius", "gear '" + name + "' has both teeth and radius",
               "teeth (with module) make a toothed gear; radius alone a plain cylinder");
    }
    if (partner)
    {
        d.fail("meshWith", "'" + name + "' is a plain cylinder (radius): it has no teeth "
               "to mesh with", "place it with centre");
    }
    for (const char* key : {"module", "pressureAngle", "addendum", "dedendum", "rootFillet",
                            "profileShift", "backlash"})
    {
        if (d.found(key))
        {
            d.fail(key, "'" + name + "' is a plain cylinder (radius): '" + key
                   + "' describes teeth, which it has not", "remove it, or give teeth");
        }
    }
    return InvoluteGear::cylinder(d.getPositive("radius"));   // [m]
}

// A gear with neither teeth nor radius: a misspelt teeth or radius is the
// likeliest cause, named at its line.
[[noreturn]] void refuseShapeless(const Dictionary& gears, const Dictionary& d, const std::string& name)
{
    for (const std::string& key : d.keys())
    {
        const std::string near = Dictionary::nearest(key, {"teeth", "radius"});
        if (!near.empty())
        {
            d.fail(key, "gear '" + name + "' has neither teeth nor radius: unknown keyword '" + key
                   + "'; did you mean '" + near + "'?");
        }
    }
    gears.fail(name, "gear '" + name + "' has neither teeth nor radius",
           "give teeth and module for a toothed gear, or radius for a plain cylinder");
}

// The teeth's parameters: angles written in degrees, lengths in metres,
// the tooth proportions in modules; module and pressure angle the
// partner's unless given.
InvoluteGearParameters readTeeth(const Dictionary& d, const Gear* partner)
{
    InvoluteGearParameters p;
    p.teeth = d.get<int>("teeth");                         // [-]
    if (p.teeth <= 0)
    {
        d.fail("teeth", "'teeth' must be a positive whole number, got " + std::to_string(p.teeth));
    }
    // The outline holds some 140 points a tooth, made when it is read:
    // 10^5 teeth took 10 s and 440 MB, 2^31 ran out of memory.
    constexpr int mostTeeth = 10000;
    if (p.teeth > mostTeeth)
    {
        d.fail("teeth", "'teeth' " + std::to_string(p.teeth) + " is more than gearSPH's "
               + std::to_string(mostTeeth) + " (each tooth's outline is made point by point)",
               "is it a gear's tooth count? Spur gears have tens to a few hundred");
    }
    if (partner)
    {
        p.module = d.found("module") ? d.getPositive("module")       // [m]
                                     : partner->shape.module();
        p.pressureAngle = d.getOrDefault<double>("pressureAngle",    // [deg]
                              partner->shape.pressureAngle()/degree)*degree;
    }
    else
    {
        p.module = d.getPositive("module");                          // [m]
        p.pressureAngle = d.getOrDefault<double>("pressureAngle", 20.0)*degree;  // [deg]
    }
    // Gears are cut at 14.5 to 30 deg; under 10, the value is most
    // likely radians (0.349 for 20 deg), which laid a tooth that
    // undercut or asked for a finer dx.
    if (!(p.pressureAngle >= 10*degree && p.pressureAngle < 45*degree))
    {
        const double given = p.pressureAngle/degree;
        d.fail("pressureAngle", "the pressure angle must lie between 10 and 45 deg, not " + str(given)
               + " deg", given > 0 && given < 1 ? "pressureAngle is in degrees: " + str(given)
               + " rad is " + str(given*180/pi, 3) + " deg (20 is the standard value)"
               : std::string("20 is the standard value"));
    }
    p.addendum = positiveOrDefault(d, "addendum", 1.0);          // [module]
    p.dedendum = positiveOrDefault(d, "dedendum", 1.25);         // [module]
    p.rootFillet = nonNegativeOrDefault(d, "rootFillet", 0.38);  // [module]
    p.profileShift = d.getOrDefault<double>("profileShift", 0.0);  // [module]
    p.backlash = nonNegativeOrDefault(d, "backlash", 0.0);       // [m] on the pitch circle
    return p;
}

// Meshing gears have one module and one pressure angle.
void checkMeshes(const Dictionary& d, const std::string& name, const InvoluteGearParameters& p,
                 const Gear& partner)
{
    const InvoluteGear& q = partner.shape;
    if (std::abs(p.module - q.module()) > 1e-9*q.module())
    {
        d.fail(d.found("module") ? "module" : "meshWith",
               "gear '" + name + "' (module " + str(p.module) + " m) cannot mesh with '"
               + partner.name + "' (module " + str(q.module()) + " m)",
               p.module > 0.1 ? "meshing gears have one module, and it is in metres: "
                                + str(p.module) + " mm would be " + str(p.module/1000) + " m"
                              : std::string("meshing gears have one module"));
    }
    if (std::abs(p.pressureAngle - q.pressureAngle()) > 1e-9)
    {
        d.fail(d.found("pressureAngle") ? "pressureAngle" : "meshWith",
               "gear '" + name + "' (pressure angle " + str(p.pressureAngle/degree)
               + " deg) cannot mesh with '" + partner.name + "' ("
               + str(q.pressureAngle()/degree) + " deg)",
               "meshing gears have one pressure angle");
    }
}

// The toothed shape, made here, where its error names the entry; an
// undercut tooth warned of.
InvoluteGear toothedShape(const Dictionary& d, const std::string& name, const InvoluteGearParameters& p)
{
    std::optional<InvoluteGear> shape;
    try
    {
        shape.emplace(p);
    }
    catch (const InvoluteGearError& e)
    {
        const auto& keys = e.parameters();
        const auto written = std::find_if(keys.begin(), keys.end(),
            [&](const std::string& k) { return d.found(k); });
        d.fail(written != keys.end() ? *written : keys.front(),
               "gear '" + name + "': " + e.message());
    }
    if (shape->undercut())
    {
        std::ostringstream m;
        m << "gear '" << name << "' has " << p.teeth << " teeth, fewer than the undercut limit "
          << str(shape->undercutLimitTeeth(), 3) << " at profileShift " << p.profileShift
          << ": the cutter undercuts the tooth roots (thin, weak roots; shorter contact)";
        const double xMin = p.profileShift
            + 0.5*std::pow(std::sin(p.pressureAngle), 2)*(shape->undercutLimitTeeth() - p.teeth);
        warn(d, "teeth", m.str(), "a profileShift of at least " + str(xMin, 3) + " avoids it");
    }
    return *shape;
}

// The gear's shape: a plain cylinder (radius), or involute teeth, whose
// module and pressure angle a meshing gear takes from its partner unless
// given (and must then share).
InvoluteGear readShape(const Dictionary& gears, const Dictionary& d, const std::string& name, const Gear* partner)
{
    if (partner && partner->shape.isCylinder())
    {
        d.fail("meshWith", "'" + partner->name + "' is a plain cylinder (radius): it has no "
               "teeth to mesh with", "place '" + name + "' with centre");
    }
    if (d.found("radius")) return readCylinder(d, name, partner);
    if (!d.found("teeth")) refuseShapeless(gears, d, name);
    const InvoluteGearParameters p = readTeeth(d, partner);
    if (partner) checkMeshes(d, name, p, *partner);
    return toothedShape(d, name, p);
}

// Where the gear is and its phase: against its partner at the working (or
// a given) centre distance, its teeth in the partner's spaces; or at its
// centre.
void placeGear(Gear& g, const Dictionary& d, const Gear* partner)
{
    const std::string& name = g.name;
    if (partner)
    {
        Vector2 direction = d.getOrDefault<Vector2>("lineOfCentres", Vector2(1, 0));
        if (!(direction.norm() > 0))
        {
            d.fail("lineOfCentres", "the line of centres needs a non-zero direction");
        }
        direction.normalize();
        const double working = workingCentreDistance(partner->shape, g.shape);
        g.centreDistance = d.found("centreDistance")
            ? d.getPositive("centreDistance")                    // [m]
            : working;
        // A pair said to mesh whose tip circles do not reach would turn
        // in the kinematic ratio with no tooth ever in contact.
        const double tips = partner->shape.tipRadius() + g.shape.tipRadius();
        if (g.centreDistance >= tips)
        {
            d.fail("centreDistance", "gear '" + name + "' is set to mesh with '" + partner->name
                   + "' (meshWith), but at centreDistance " + str(g.centreDistance)
                   + " m their tip circles (radii " + str(partner->shape.tipRadius()) + " + "
                   + str(g.shape.tipRadius()) + " m) do not reach: no tooth would ever touch",
                   "leave centreDistance out for the working centre distance, " + str(working)
                   + " m; for gears that do not mesh, place this one by centre instead of meshWith");
        }
        g.centre = partner->centre + g.centreDistance*direction;
        g.phase = meshingPhase(partner->shape, partner->phase, direction, g.shape);
        g.meshesWith = partner->body;
    }
    else
    {
        g.centre = d.get<Vector2>("centre");                     // [m]
        const double phase = d.getOrDefault<double>("phase", 0.0);  // [deg]
        // Beyond a turn an angle says nothing more, and far beyond it
        // loses its digits (1e300 deg placed the teeth anywhere).
        if (!(std::abs(phase) <= 360))
        {
            d.fail("phase", "the phase of gear '" + name + "' (" + str(phase) + " deg) is more than a turn",
                   "give the angle of tooth 0's centre line from +x within -360 to 360 deg");
        }
        g.phase = phase*degree;
    }
}

// Its speed in rpm and sense seen from +z, ramp and temperature: a
// meshing gear's by default its partner's, in the meshing ratio.
void readMotion(Gear& g, const Dictionary& d, const Gear* partner)
{
    const std::string& name = g.name;
    const std::vector<std::string> senses{"clockwise", "counterClockwise"};
    if (partner)
    {
        const double kinematic = -partner->omega*partner->shape.teeth()/g.shape.teeth();
        const double speed = d.found("speed") ? d.getNonNegative("speed")*rpm  // [rpm]
                                              : std::abs(kinematic);
        const double defaultSign = kinematic > 0 ? 1 : -1;
        double sign = defaultSign;
        if (d.found("sense"))
        {
            sign = d.getWord("sense", senses) == "counterClockwise" ? 1 : -1;
        }
        g.omega = sign*speed;
        if (std::abs(g.omega - kinematic) > 1e-9*std::max(std::abs(kinematic), 1e-12)
            && (d.found("speed") || d.found("sense")))
        {
            const std::string m = "the pair '" + partner->name + "'-'" + name
                + "' does not mesh kinematically: " + motion(*partner) + ", " + motion(g)
                + "; meshing needs Omega1 z1 = Omega2 z2 in opposite senses";
            warn(d, d.found("speed") ? "speed" : "sense", m,
                 "the gears are rigid and their motion prescribed, so their teeth will pass "
                 "through each other; leave speed and sense out to take "
                 + str(std::abs(kinematic)/rpm) + " rpm "
                 + (kinematic > 0 ? "counterClockwise" : "clockwise"));
        }
        g.rampTime = nonNegativeOrDefault(d, "rampTime", partner->rampTime);  // [s]
        if (std::abs(g.rampTime - partner->rampTime) > 1e-12)
        {
            warn(d, "rampTime", "the pair '" + partner->name + "'-'" + name
                 + "' does not mesh kinematically while the speeds ramp up: rampTime "
                 + str(partner->rampTime) + " s and " + str(g.rampTime) + " s",
                 "give both gears the same rampTime");
        }
        g.temperature = d.found("temperature") ? d.getTemperature("temperature")  // [K]
                                               : partner->temperature;
    }
    else
    {
        const double speed = d.getNonNegative("speed")*rpm;      // [rpm]
        const double sign = d.getWord("sense", senses) == "counterClockwise" ? 1 : -1;
        g.omega = sign*speed;
        g.rampTime = nonNegativeOrDefault(d, "rampTime", 0.0);   // [s]
        g.temperature = d.getTemperature("temperature");         // [K]
    }
}

// Its face width (a meshing gear's by default its partner's), material,
// bore and rim.
void readSolid(Gear& g, const Dictionary& d, const Gear* partner)
{
    const std::string& name = g.name;
    if (d.found("faceWidth"))
    {
        g.faceWidth = d.getPositive("faceWidth");   // [m]
        // Gearboxes' faces stay under a metre: 40 for 40 mm is other units.
        if (*g.faceWidth > 1)
        {
            d.fail("faceWidth", "a face width of " + str(*g.faceWidth) + " m is more than 1 m",
                   "faceWidth is in metres: " + str(*g.faceWidth) + " mm would be "
                   + str(*g.faceWidth/1000) + " m");
        }
    }
    else if (partner) g.faceWidth = partner->faceWidth;
    // Named in constant/gearProperties (readSolidMaterials); none: its own.
    if (d.found("material"))
    {
        g.material = d.get<std::string>("material");
        if (g.material.empty()) d.fail("material", "'material' is empty", "name a material of constant/gearProperties, or remove it");
    }

    // Solid: a disc, or a rim of given thickness, optionally with a bore.
    g.boreRadius = nonNegativeOrDefault(d, "bore", 0.0);         // [m] radius
    g.rimThickness = nonNegativeOrDefault(d, "rim", 0.0);        // [m] below the root circle
    if (g.boreRadius >= g.shape.rootRadius())
    {
        d.fail("bore", "the bore (radius " + str(g.boreRadius) + " m) of gear '" + name
               + "' reaches its root circle (radius " + str(g.shape.rootRadius()) + " m)",
               "bore is a radius, not a diameter");
    }
    if (g.rimThickness >= g.shape.rootRadius())
    {
        d.fail("rim", "the rim of gear '" + name + "' (" + str(g.rimThickness)
               + " m) is thicker than its root radius (" + str(g.shape.rootRadius()) + " m)",
               "rim 0 makes a full disc");
    }
    // A rim reaching into the bore would be the bore alone, silently.
    if (g.rimThickness > 0 && g.boreRadius > 0 && g.shape.rootRadius() - g.rimThickness <= g.boreRadius)
    {
        d.fail("rim", "the rim of gear '" + name + "' (" + str(g.rimThickness) + " m below its root circle, "
               "radius " + str(g.shape.rootRadius()) + " m) reaches into its bore (radius " + str(g.boreRadius)
               + " m): the gear would be the bored disc alone",
               "give the rim or the bore: a rim leaves the gear hollow inside its inner edge anyway");
    }
}

// Gears whose tip circles cross must mesh: no overlap through a tooth
// pass, and speeds in the meshing ratio. dicts: each gear's entry.
void checkPairs(const std::vector<Gear>& result, const std::vector<Dictionary>& dicts)
{
    for (std::size_t j = 0; j < result.size(); ++j)
    {
        const Gear& b = result[j];
        const Dictionary& d = dicts[j];
        const std::string placeKey = d.found("centreDistance") ? "centreDistance"
            : d.found("centre") ? "centre" : "meshWith";
        for (std::size_t i = 0; i < j; ++i)
        {
            const Gear& a = result[i];
            const double distance = (b.centre - a.centre).norm();
            if (distance >= a.shape.tipRadius() + b.shape.tipRadius()) continue;
            if (a.shape.isCylinder() || b.shape.isCylinder())
            {
                d.fail(placeKey, "'" + a.name + "' and '" + b.name + "' overlap: centre distance "
                       + str(distance) + " m, less than their outer radii "
                       + str(a.shape.tipRadius()) + " + " + str(b.shape.tipRadius()) + " m",
                       "a plain cylinder meshes with nothing: keep it clear of every gear");
            }
            if (const std::optional<double> turn = overlapOverToothPass(a, b))
            {
                std::ostringstream m;
                m << "gears '" << a.name << "' and '" << b.name << "' overlap: at centre distance "
                  << str(distance) << " m their teeth enter each other when '" << a.name
                  << "' has turned " << str(*turn/degree, 3) << " deg from its start";
                std::string hint;
                if (a.shape.module() == b.shape.module())
                {
                    hint = "their working centre distance is "
                         + str(workingCentreDistance(a.shape, b.shape))
                         + " m; meshWith places and phases a gear against its partner";
                }
                d.fail(placeKey, m.str(), hint);
            }
            if (b.meshesWith != static_cast<int>(i)
                && std::abs(a.omega*a.shape.teeth() + b.omega*b.shape.teeth())
                   > 1e-9*std::abs(a.omega*a.shape.teeth()) + 1e-12)
            {
                warn(d, d.found("speed") ? "speed" : placeKey,
                     "the pair '" + a.name + "'-'" + b.name + "' does not mesh kinematically: "
                     "their tip circles cross but " + motion(a) + ", " + motion(b)
                     + "; meshing needs Omega1 z1 = Omega2 z2 in opposite senses",
                     "the teeth will pass through each other");
            }
        }
    }
}

}  // namespace

std::string speedInWords(double omega)
{
    return str(std::abs(omega)/rpm) + " rpm" + (omega > 0 ? " counterClockwise" : omega < 0 ? " clockwise" : "");
}

double Gear::angleFromRest(double t) const
{
    if (t <= 0) return 0;
    if (t < rampTime) return 0.5*omega*t*t/rampTime;
    return omega*(t - 0.5*rampTime);
}

double Gear::angle(double t) const { return angleOffset + angleFromRest(t); }

double Gear::angularVelocity(double t) const
{
    // At rest before t = 0 (angle's 0 there), whatever the ramp.
    if (t < 0 || (t <= 0 && rampTime > 0)) return 0;
    if (t < rampTime) return omega*t/rampTime;
    return omega;
}

double Gear::flankNormalSpeed() const
{
    return shape.isCylinder() ? 0 : std::abs(omega)*shape.baseRadius();
}

double Gear::angularAcceleration(double t) const
{
    return t >= 0 && t < rampTime ? omega/rampTime : 0;
}

double Gear::innerRadius() const
{
    const double rim = rimThickness > 0 ? shape.rootRadius() - rimThickness : 0;
    return std::max(boreRadius, rim);
}

bool Gear::solidContains(const Vector2& p) const
{
    const double inner = innerRadius();
    return p.squaredNorm() >= inner*inner && shape.contains(p);
}

Vector2 Gear::toGearFrame(const Vector2& x, double t) const
{
    return rotated(x - centre, -(phase + angle(t)));
}

Vector2 Gear::toWorld(const Vector2& p, double t) const
{
    return centre + rotated(p, phase + angle(t));
}

bool Gear::contains(const Vector2& x, double t) const
{
    return solidContains(toGearFrame(x, t));
}

bool Gear::outlineContains(const Vector2& x, double t) const
{
    return shape.contains(toGearFrame(x, t));
}

double workingCentreDistance(const InvoluteGear& a, const InvoluteGear& b)
{
    const double alpha = a.pressureAngle();
    const double target = involuteFunction(alpha)
        + 2*std::tan(alpha)*(a.parameters().profileShift + b.parameters().profileShift)
          /(a.teeth() + b.teeth());
    // Newton on inv(alpha_w) = target; inv'(a) = tan^2(a).
    double aw = alpha;
    for (int i = 0; i < 50; ++i)
    {
        const double f = involuteFunction(aw) - target;
        const double t = std::tan(aw);
        const double step = f/(t*t);
        aw -= step;
        aw = std::clamp(aw, 1e-6, 0.5*pi - 1e-6);
        if (std::abs(step) < 1e-15) break;
    }
    return (a.baseRadius() + b.baseRadius())/std::cos(aw);
}

double meshingPhase(const InvoluteGear& a, double phaseA, const Vector2& direction,
                    const InvoluteGear& b)
{
    const double beta = std::atan2(direction[1], direction[0]);
    const double ratio = static_cast<double>(a.teeth())/b.teeth();
    double phase = beta + pi - ratio*(phaseA + 0.5*a.angularPitch() - beta);
    // The smallest equivalent angle: any multiple of b's pitch is the same.
    const double pitch = b.angularPitch();
    phase -= pitch*std::floor(phase/pitch);
    return phase;
}

double contactRatio(const InvoluteGear& a, const InvoluteGear& b, double centreDistance)
{
    const double rb = a.baseRadius() + b.baseRadius();
    if (centreDistance <= rb) return 0;
    const double alphaW = std::acos(rb/centreDistance);
    const double pathLength =
        std::sqrt(a.tipRadius()*a.tipRadius() - a.baseRadius()*a.baseRadius())
      + std::sqrt(b.tipRadius()*b.tipRadius() - b.baseRadius()*b.baseRadius())
      - centreDistance*std::sin(alphaW);
    const double basePitch = pi*a.module()*std::cos(a.pressureAngle());
    return std::max(pathLength, 0.0)/basePitch;
}

bool outlinesOverlap(const InvoluteGear& a, const Vector2& centreA, double angleA,
                     const InvoluteGear& b, const Vector2& centreB, double angleB,
                     double tolerance)
{
    auto enters = [tolerance](const InvoluteGear& from, const Vector2& cFrom, double aFrom,
                              const InvoluteGear& into, const Vector2& cInto, double aInto)
    {
        const double reach = into.tipRadius();
        for (const Vector2& v : from.outline())
        {
            const Vector2 world = cFrom + rotated(v, aFrom);
            if ((world - cInto).squaredNorm() > reach*reach) continue;
            if (into.contains(rotated(world - cInto, -aInto), tolerance)) return true;
        }
        return false;
    };
    return enters(a, centreA, angleA, b, centreB, angleB)
        || enters(b, centreB, angleB, a, centreA, angleA);
}

std::optional<double> overlapOverToothPass(const Gear& a, const Gear& b, int steps,
                                           std::optional<double> given)
{
    // Conjugate flanks touch exactly: a tolerance far below any particle
    // spacing keeps round-off from reading as overlap.
    const double tolerance = given ? *given : 1e-6*std::min(a.shape.module(), b.shape.module());
    const double pitch = a.shape.angularPitch();
    const double ratio = static_cast<double>(a.shape.teeth())/b.shape.teeth();
    for (int s = 0; s <= steps; ++s)
    {
        const double turn = pitch*s/steps;
        if (outlinesOverlap(a.shape, a.centre, a.phase + turn,
                            b.shape, b.centre, b.phase - ratio*turn, tolerance))
        {
            return turn;
        }
    }
    return std::nullopt;
}

std::vector<std::string> gearNames(const std::vector<Gear>& gears)
{
    std::vector<std::string> names;
    for (const Gear& gear : gears) names.push_back(gear.name);
    return names;
}

std::vector<Gear> readGears(const Dictionary& gearDict)
{
    const Dictionary gears = gearDict.subDict("gears");
    std::vector<Gear> result;
    std::vector<Dictionary> dicts;
    const std::vector<std::string> keys = gears.keys();
    if (keys.empty())
    {
        gearDict.fail("gears", "gears lists no gear",
                      "a case without gears has no system/gearDict");
    }
    for (const std::string& name : keys)
    {
        if (!gears.isDict(name))
        {
            gears.fail(name, "'" + name + "' in gears is not a gear's sub-dictionary",
                       "write each gear as  " + name + " { teeth 60; module 4e-3; ... }");
        }
        const Dictionary d = gears.subDict(name);
        // Into result: good until the push_back below.
        const Gear* partner = meshPartner(d, name, keys, result);
        Gear g{name, static_cast<int>(result.size()), readShape(gears, d, name, partner)};
        placeGear(g, d, partner);
        readMotion(g, d, partner);
        readSolid(g, d, partner);
        result.push_back(std::move(g));
        dicts.push_back(d);
    }
    checkPairs(result, dicts);
    gearDict.rejectUnknownKeys();
    return result;
}

}  // namespace gearSPH
