// Meshing pairs: centre distance, phase, contact ratio, the overlap check
// through a tooth pass, the prescribed rotation, and reading gearDict.

#include "geometry/GearTrain.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace gearSPH;

namespace
{

constexpr double deg = pi/180;
constexpr double rpm = 2*pi/60;

InvoluteGearParameters paperGear(int teeth, double shift = 0, double backlash = 0)
{
    InvoluteGearParameters p;
    p.teeth = teeth;
    p.module = 4e-3;
    p.pressureAngle = 20*deg;
    p.profileShift = shift;
    p.backlash = backlash;
    return p;
}

// Gear b placed and phased against a as readGears does for meshWith.
std::pair<Gear, Gear> meshedPair(const InvoluteGearParameters& pa, const InvoluteGearParameters& pb,
                                 const Vector2& direction, double phaseA, double shorten = 0)
{
    Gear a{"a", 0, InvoluteGear(pa)};
    a.centre = Vector2(0.28, 0.14);
    a.phase = phaseA;
    Gear b{"b", 1, InvoluteGear(pb)};
    const Vector2 e = direction.normalized();
    b.centre = a.centre + (workingCentreDistance(a.shape, b.shape) - shorten)*e;
    b.phase = meshingPhase(a.shape, a.phase, e, b.shape);
    return {a, b};
}

std::string header(const std::string& object)
{
    return "FoamFile { version 2.0; format ascii; class dictionary; object " + object + "; }\n";
}

const std::string& paperPair = test::paperGears;

std::vector<Gear> read(const std::string& body)
{
    return readGears(Dictionary::parse(header("gearDict") + body, "system/gearDict"));
}

// The report of the FatalError that reading throws ("" if none).
std::string readError(const std::string& body)
{
    try { read(body); }
    catch (const FatalError& e) { return e.report(); }
    return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to)
{
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the text");
    return text.replace(at, from.size(), to);
}

}  // namespace

TEST(GearTrain, unshiftedPairMeshesAtHalfTheTeethSumTimesTheModule)
{
    const InvoluteGear a(paperGear(60)), b(paperGear(45));
    EXPECT_NEAR(workingCentreDistance(a, b), 4e-3*(60 + 45)/2, 1e-12);
}

TEST(GearTrain, positiveShiftsMoveThePairApartByAboutTheirSum)
{
    const InvoluteGear a(paperGear(60, 0.3)), b(paperGear(45, 0.2));
    const double distance = workingCentreDistance(a, b);
    // (x1 + x2) m less the small tip-clearance reduction of ISO 21771.
    EXPECT_GT(distance, 0.210 + 0.45*4e-3);
    EXPECT_LT(distance, 0.210 + 0.50*4e-3);
}

TEST(GearTrain, contactRatioOfThePaperPairFollowsFromThePathOfContact)
{
    const InvoluteGear a(paperGear(60)), b(paperGear(45));
    const double ra1 = 0.124, rb1 = 0.12*std::cos(20*deg), ra2 = 0.094, rb2 = 0.09*std::cos(20*deg);
    const double expected = (std::sqrt(ra1*ra1 - rb1*rb1) + std::sqrt(ra2*ra2 - rb2*rb2)
                             - 0.21*std::sin(20*deg))/(pi*4e-3*std::cos(20*deg));
    EXPECT_NEAR(contactRatio(a, b, 0.21), expected, 1e-12);
    EXPECT_NEAR(contactRatio(a, b, 0.21), 1.76, 0.01);
}

TEST(GearTrain, meshingPairNeverOverlapsOverAToothPass)
{
    struct Case { int z1, z2; double x1, x2, backlash; Vector2 direction; double phase; };
    const Case cases[] = {
        {60, 45, 0, 0, 0, Vector2(1, 0), 0},
        {60, 45, 0, 0, 0, Vector2(1, 0.4), 0.1},
        {60, 45, 0.3, 0.2, 0, Vector2(-1, 1), 0.37},
        {45, 60, 0, 0, 0.2e-3, Vector2(0, 1), 0.05},
        {20, 17, 0.1, 0.1, 0, Vector2(1, -1), 0.0},
    };
    for (const Case& c : cases)
    {
        const auto [a, b] = meshedPair(paperGear(c.z1, c.x1, c.backlash),
                                       paperGear(c.z2, c.x2, c.backlash), c.direction, c.phase);
        EXPECT_FALSE(overlapOverToothPass(a, b)) << c.z1 << "/" << c.z2 << " teeth";
    }
}

TEST(GearTrain, pairOverlapsWhenCentreDistanceIsHalfAModuleShort)
{
    const auto [a, b] = meshedPair(paperGear(60), paperGear(45), Vector2(1, 0), 0, 0.5*4e-3);
    EXPECT_TRUE(overlapOverToothPass(a, b));
    // Its own tip clearance is 0.25 module: already a tenth of a module
    // brings flanks into each other.
    const auto [c, d] = meshedPair(paperGear(60), paperGear(45), Vector2(1, 0), 0, 0.1*4e-3);
    EXPECT_TRUE(overlapOverToothPass(c, d));
}

TEST(GearTrain, pairOverlapsWhenToothFacesTooth)
{
    auto [a, b] = meshedPair(paperGear(60), paperGear(45), Vector2(1, 0), 0);
    b.phase += 0.5*b.shape.angularPitch();
    EXPECT_TRUE(overlapOverToothPass(a, b));
}

TEST(GearTrain, backlashLeavesPlayBetweenTheFlanks)
{
    // A negative tolerance grows the outlines: do the flanks come within
    // 0.1 mm of each other? Without backlash they touch; 0.4 mm of backlash
    // leaves 0.4 cos(alpha) = 0.38 mm of play along the line of action.
    const auto [a, b] = meshedPair(paperGear(60), paperGear(45), Vector2(1, 0), 0);
    EXPECT_TRUE(overlapOverToothPass(a, b, 200, -0.1e-3));
    const auto [c, d] = meshedPair(paperGear(60, 0, 0.4e-3), paperGear(45, 0, 0.4e-3), Vector2(1, 0), 0);
    EXPECT_FALSE(overlapOverToothPass(c, d, 200, -0.1e-3));
}

TEST(GearTrain, angleRampsUpQuadraticallyThenTurnsUniformly)
{
    Gear g{"g", 0, InvoluteGear(paperGear(45))};
    g.omega = 2.0;
    g.rampTime = 0.1;
    EXPECT_DOUBLE_EQ(g.angle(0), 0);
    EXPECT_DOUBLE_EQ(g.angle(0.05), 2.0*0.05*0.05/(2*0.1));
    EXPECT_DOUBLE_EQ(g.angle(0.3), 2.0*(0.3 - 0.05));
    EXPECT_DOUBLE_EQ(g.angularVelocity(0.05), 1.0);
    EXPECT_DOUBLE_EQ(g.angularVelocity(0.3), 2.0);
    EXPECT_DOUBLE_EQ(g.angularAcceleration(0.05), 20.0);
    EXPECT_DOUBLE_EQ(g.angularAcceleration(0.3), 0);
    g.rampTime = 0;
    EXPECT_DOUBLE_EQ(g.angle(0.3), 0.6);
    EXPECT_DOUBLE_EQ(g.angularVelocity(0), 2.0);
}

TEST(GearTrain, containsFollowsTheRotation)
{
    Gear g{"g", 0, InvoluteGear(paperGear(45))};
    g.centre = Vector2(0.5, 0.2);
    g.phase = 0.1;
    g.omega = 1.0;
    const double r = g.shape.tipRadius() - 0.5e-3;
    const double pitch = g.shape.angularPitch();
    // Tooth 0 at the phase angle; one pitch later the next tooth is there;
    // half a pitch later a space.
    const Vector2 x = g.centre + r*Vector2(std::cos(0.1), std::sin(0.1));
    EXPECT_TRUE(g.contains(x, 0));
    EXPECT_TRUE(g.contains(x, pitch));
    EXPECT_FALSE(g.contains(x, 0.5*pitch));
}

TEST(GearTrain, boreAndRimHollowTheSolidButNotTheOutline)
{
    Gear g{"g", 0, InvoluteGear(paperGear(60))};
    g.boreRadius = 0.03;
    EXPECT_FALSE(g.contains(g.centre + Vector2(0.02, 0), 0));
    EXPECT_TRUE(g.contains(g.centre + Vector2(0.05, 0), 0));
    EXPECT_TRUE(g.outlineContains(g.centre + Vector2(0.02, 0), 0));
    g.rimThickness = 0.02;  // inside of the rim at 0.115 - 0.02 m
    EXPECT_DOUBLE_EQ(g.innerRadius(), 0.095);
    EXPECT_FALSE(g.contains(g.centre + Vector2(0.09, 0), 0));
    EXPECT_TRUE(g.contains(g.centre + Vector2(0.10, 0), 0));
}

TEST(GearTrain, readsThePaperPairAndMeshesThePinionAgainstTheWheel)
{
    const std::vector<Gear> gears = read(paperPair);
    ASSERT_EQ(gears.size(), 2u);
    const Gear& wheel = gears[0];
    const Gear& pinion = gears[1];
    EXPECT_EQ(wheel.name, "wheel");
    EXPECT_EQ(wheel.body, 0);
    EXPECT_EQ(pinion.body, 1);
    EXPECT_EQ(pinion.meshesWith, 0);
    EXPECT_NEAR(wheel.omega, -15*rpm, 1e-12);
    // Omega1 z1 = Omega2 z2, opposite senses: 15 x 60/45 = 20 rpm.
    EXPECT_NEAR(pinion.omega, 20*rpm, 1e-12);
    EXPECT_NEAR((pinion.centre - Vector2(0.49, 0.14)).norm(), 0, 1e-12);
    EXPECT_NEAR(pinion.centreDistance, 0.21, 1e-12);
    EXPECT_DOUBLE_EQ(pinion.temperature, 333);
    EXPECT_FALSE(overlapOverToothPass(wheel, pinion));
}

TEST(GearTrain, centreDistanceAndLineOfCentresOverrideThePlacement)
{
    const std::vector<Gear> gears = read(replace(paperPair, "meshWith    wheel;",
        "meshWith wheel; centreDistance 0.2105; lineOfCentres (0 1 0);"));
    EXPECT_NEAR((gears[1].centre - Vector2(0.28, 0.14 + 0.2105)).norm(), 0, 1e-12);
    EXPECT_FALSE(overlapOverToothPass(gears[0], gears[1]));
}

TEST(GearTrain, warnsWhenTheUserSpeedDoesNotMeshKinematically)
{
    testing::internal::CaptureStderr();
    const std::vector<Gear> gears =
        read(replace(paperPair, "meshWith    wheel;", "meshWith wheel; speed 40;"));
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("does not mesh kinematically"), std::string::npos) << err;
    EXPECT_NE(err.find("system/gearDict"), std::string::npos) << err;
    EXPECT_NEAR(gears[1].omega, 40*rpm, 1e-12);  // the user's speed, the sense of meshing

    testing::internal::CaptureStderr();
    read(replace(paperPair, "meshWith    wheel;", "meshWith wheel; speed 20; sense counterClockwise;"));
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(GearTrain, warnsAboutUndercutBelowTheLimitWithoutShift)
{
    testing::internal::CaptureStderr();
    read(replace(paperPair, "teeth       45;", "teeth 12;"));
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("undercut"), std::string::npos) << err;
    EXPECT_NE(err.find("profileShift"), std::string::npos) << err;
}

TEST(GearTrain, rejectsNonPositiveModuleAndTeethAtTheirKeyword)
{
    std::string e = readError(replace(paperPair, "module      4e-3;\n        pressureAngle",
                                      "module      -4e-3;\n        pressureAngle"));
    EXPECT_NE(e.find("system/gearDict, line 8"), std::string::npos) << e;
    EXPECT_NE(e.find("module"), std::string::npos) << e;
    e = readError(replace(paperPair, "teeth       45;", "teeth       0;"));
    EXPECT_NE(e.find("line 17"), std::string::npos) << e;
    EXPECT_NE(e.find("teeth"), std::string::npos) << e;
}

TEST(GearTrain, pointsAtTheProfileShiftThatMakesNoGear)
{
    // The root circle or the tip's thickness depends on several keys: the
    // error points at the one written, the shift before the defaults.
    std::string e = readError(replace(paperPair, "temperature 333;\n    }\n    pinion",
                                      "temperature 333;\n        profileShift -50;\n    }\n    pinion"));
    EXPECT_NE(e.find("line 14"), std::string::npos) << e;
    EXPECT_NE(e.find("root circle"), std::string::npos) << e;
    e = readError(replace(paperPair, "teeth       60;", "teeth       60; profileShift 20;"));
    EXPECT_NE(e.find("line 7"), std::string::npos) << e;
    EXPECT_NE(e.find("pointed"), std::string::npos) << e;
    e = readError(replace(paperPair, "teeth       45;", "teeth       45; dedendum 30;"));
    EXPECT_NE(e.find("dedendum"), std::string::npos) << e;
    EXPECT_NE(e.find("root circle"), std::string::npos) << e;
}

TEST(GearTrain, rejectsGearsThatOverlap)
{
    const std::string e = readError(replace(paperPair, "meshWith    wheel;",
                                            "meshWith wheel; centreDistance 0.208;"));
    EXPECT_NE(e.find("overlap"), std::string::npos) << e;
    EXPECT_NE(e.find("centreDistance"), std::string::npos) << e;
    EXPECT_NE(e.find("0.21 m"), std::string::npos) << e;  // the working distance, as a hint
    // Two gears placed by hand, one inside the other.
    const std::string f = readError(replace(paperPair, "meshWith    wheel;", "centre (0.3 0.14 0); speed 20; sense counterClockwise;"));
    EXPECT_NE(f.find("overlap"), std::string::npos) << f;
}

TEST(GearTrain, rejectsAMeshWithPartnerThatIsNotAbove)
{
    const std::string e = readError(replace(paperPair, "meshWith    wheel;", "meshWith    wheeel;"));
    EXPECT_NE(e.find("did you mean 'wheel'"), std::string::npos) << e;
    const std::string f = readError(replace(paperPair, "centre      (0.28 0.14 0);", "meshWith pinion;"));
    EXPECT_NE(f.find("must come before"), std::string::npos) << f;
}

TEST(GearTrain, rejectsAPhaseOnAMeshedGearAndUnknownKeywords)
{
    std::string e = readError(replace(paperPair, "meshWith    wheel;", "meshWith wheel; phase 3;"));
    EXPECT_NE(e.find("follows from its partner"), std::string::npos) << e;
    e = readError(replace(paperPair, "temperature 333;\n    }\n    pinion",
                          "temperature 333; colour red;\n    }\n    pinion"));
    EXPECT_NE(e.find("colour"), std::string::npos) << e;
}

TEST(GearTrain, rejectsABoreThatReachesTheRoot)
{
    const std::string e = readError(replace(paperPair, "temperature 333;\n    }\n    pinion",
                                            "temperature 333; bore 0.12;\n    }\n    pinion"));
    EXPECT_NE(e.find("bore"), std::string::npos) << e;
    EXPECT_NE(e.find("root circle"), std::string::npos) << e;
}

// faceWidth: the pinion takes its partner's unless it gives its own; absent
// on both, neither has one (no axial leak); it must be positive.
TEST(GearTrain, faceWidthIsInheritedFromThePartnerAndMustBePositive)
{
    std::vector<Gear> gears = read(replace(paperPair, "temperature 333;\n    }\n    pinion",
                                           "temperature 333; faceWidth 0.04;\n    }\n    pinion"));
    ASSERT_EQ(gears.size(), 2u);
    EXPECT_EQ(gears[0].faceWidth, 0.04);
    EXPECT_EQ(gears[1].faceWidth, 0.04);
    gears = read(replace(replace(paperPair, "temperature 333;\n    }\n    pinion",
                                 "temperature 333; faceWidth 0.04;\n    }\n    pinion"),
                         "meshWith    wheel;", "meshWith wheel; faceWidth 0.03;"));
    EXPECT_EQ(gears[1].faceWidth, 0.03);
    gears = read(paperPair);
    EXPECT_FALSE(gears[0].faceWidth.has_value());
    EXPECT_FALSE(gears[1].faceWidth.has_value());
    const std::string e = readError(replace(paperPair, "temperature 333;\n    }\n    pinion",
                                            "temperature 333; faceWidth -0.04;\n    }\n    pinion"));
    EXPECT_NE(e.find("'faceWidth' must be positive"), std::string::npos) << e;
}

// ------------------------------------------------------------ plain cylinders

TEST(GearTrain, radiusInsteadOfTeethMakesAPlainCylinder)
{
    const std::vector<Gear> gears = read(
        "gears { rotor { radius 0.5; centre (0 0 0); speed 9.549296586; sense counterClockwise;"
        " temperature 293; bore 0.35; } }");
    ASSERT_EQ(gears.size(), 1u);
    const InvoluteGear& c = gears[0].shape;
    EXPECT_TRUE(c.isCylinder());
    EXPECT_EQ(c.teeth(), 0);
    EXPECT_DOUBLE_EQ(c.tipRadius(), 0.5);
    EXPECT_DOUBLE_EQ(c.rootRadius(), 0.5);
    EXPECT_NEAR(gears[0].omega, 1.0, 1e-9);
    // Solid between the bore and the radius, at any angle.
    EXPECT_TRUE(gears[0].contains(Vector2(0, 0.45), 0.3));
    EXPECT_TRUE(gears[0].contains(Vector2(-0.49, 0), 1.7));
    EXPECT_FALSE(gears[0].contains(Vector2(0, 0.51), 0));
    EXPECT_FALSE(gears[0].contains(Vector2(0.3, 0), 0));  // the bore
    // The outline: a circle, counter-clockwise, vertices on the radius.
    const std::vector<Vector2>& o = c.outline();
    ASSERT_GT(o.size(), 100u);
    double area = 0;
    for (std::size_t i = 0; i < o.size(); ++i)
    {
        EXPECT_NEAR(o[i].norm(), 0.5, 1e-12);
        const Vector2& a = o[i];
        const Vector2& b = o[(i + 1)%o.size()];
        area += 0.5*(a[0]*b[1] - b[0]*a[1]);
    }
    EXPECT_NEAR(area, pi*0.25, 1e-4);
}

TEST(GearTrain, rejectsACylinderWithTeethDataOrAMeshingPartner)
{
    const std::string cylinder = "roller { radius 0.05; centre (0.1 0.1 0); speed 10; sense clockwise; temperature 300; }";
    std::string e = readError("gears { roller { radius 0.05; teeth 20; centre (0 0 0); speed 10;"
                              " sense clockwise; temperature 300; } }");
    EXPECT_NE(e.find("both teeth and radius"), std::string::npos) << e;
    e = readError("gears { roller { radius 0.05; module 4e-3; centre (0 0 0); speed 10;"
                  " sense clockwise; temperature 300; } }");
    EXPECT_NE(e.find("'module' describes teeth"), std::string::npos) << e;
    e = readError("gears { roller { centre (0 0 0); speed 10; sense clockwise; temperature 300; } }");
    EXPECT_NE(e.find("neither teeth nor radius"), std::string::npos) << e;
    e = readError("gears { roller { radius -0.05; centre (0 0 0); speed 10; sense clockwise; temperature 300; } }");
    EXPECT_NE(e.find("radius"), std::string::npos) << e;
    e = readError("gears { " + cylinder + " gear { teeth 20; module 4e-3; meshWith roller; temperature 300; } }");
    EXPECT_NE(e.find("no teeth to mesh with"), std::string::npos) << e;
    EXPECT_NE(e.find("meshWith"), std::string::npos) << e;
    // A gear whose tips reach into the cylinder.
    e = readError("gears { " + cylinder + " gear { teeth 20; module 4e-3; centre (0.18 0.1 0); speed 10;"
                  " sense counterClockwise; temperature 300; } }");
    EXPECT_NE(e.find("overlap"), std::string::npos) << e;
    EXPECT_NE(e.find("meshes with nothing"), std::string::npos) << e;
}
