// The involute gear outline on its own: radii, tooth thickness, the
// generated fillet and undercut, and the fast containment test.

#include "geometry/GearParticles.H"
#include "geometry/GearTrain.H"
#include "geometry/InvoluteGear.H"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace gearSPH;

namespace
{

constexpr double deg = pi/180;

InvoluteGearParameters paperGear(int teeth)
{
    InvoluteGearParameters p;
    p.teeth = teeth;
    p.module = 4e-3;
    p.pressureAngle = 20*deg;
    return p;
}

double invol(double a) { return std::tan(a) - a; }

// Crossing-number test against the outline polygon, and the distance to it.
bool insidePolygon(const std::vector<Vector2>& poly, const Vector2& x)
{
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    {
        const Vector2& a = poly[i];
        const Vector2& b = poly[j];
        if ((a[1] > x[1]) != (b[1] > x[1])
            && x[0] < (b[0] - a[0])*(x[1] - a[1])/(b[1] - a[1]) + a[0])
        {
            in = !in;
        }
    }
    return in;
}

double distanceToPolygon(const std::vector<Vector2>& poly, const Vector2& x)
{
    double d = 1e300;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    {
        const Vector2 e = poly[i] - poly[j];
        const double t = std::clamp((x - poly[j]).dot(e)/e.squaredNorm(), 0.0, 1.0);
        d = std::min(d, (poly[j] + t*e - x).norm());
    }
    return d;
}

double signedArea(const std::vector<Vector2>& poly)
{
    double a = 0;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    {
        a += poly[j][0]*poly[i][1] - poly[i][0]*poly[j][1];
    }
    return 0.5*a;
}

}  // namespace

TEST(InvoluteGear, hasTheStandardPitchBaseTipAndRootRadii)
{
    const InvoluteGear wheel(paperGear(60));
    EXPECT_NEAR(wheel.pitchRadius(), 0.120, 1e-15);
    EXPECT_NEAR(wheel.baseRadius(), 0.120*std::cos(20*deg), 1e-15);
    EXPECT_NEAR(wheel.tipRadius(), 0.120 + 4e-3, 1e-15);
    EXPECT_NEAR(wheel.rootRadius(), 0.120 - 1.25*4e-3, 1e-15);

    InvoluteGearParameters p = paperGear(45);
    p.profileShift = 0.3;
    const InvoluteGear shifted(p);
    EXPECT_NEAR(shifted.tipRadius(), 0.090 + 1.3*4e-3, 1e-15);
    EXPECT_NEAR(shifted.rootRadius(), 0.090 - 0.95*4e-3, 1e-15);
}

TEST(InvoluteGear, outlineHasOneTipArcPerTooth)
{
    for (int z : {12, 45, 60})
    {
        const InvoluteGear gear(paperGear(z));
        const std::vector<Vector2>& o = gear.outline();
        int tips = 0;
        for (std::size_t i = 0; i < o.size(); ++i)
        {
            const bool atTip = std::abs(o[i].norm() - gear.tipRadius()) < 1e-12;
            const bool previousAtTip =
                std::abs(o[(i + o.size() - 1) % o.size()].norm() - gear.tipRadius()) < 1e-12;
            tips += atTip && !previousAtTip;
        }
        EXPECT_EQ(tips, z) << z << " teeth";
        EXPECT_EQ(gear.teeth(), z);
    }
}

TEST(InvoluteGear, pitchThicknessIsHalfThePitchLessHalfTheBacklash)
{
    for (int z : {45, 60})
    {
        for (double backlash : {0.0, 0.1e-3, 0.4e-3})
        {
            InvoluteGearParameters p = paperGear(z);
            p.backlash = backlash;
            const InvoluteGear gear(p);
            EXPECT_NEAR(gear.toothThicknessAtRadius(gear.pitchRadius()),
                        pi*4e-3/2 - backlash/2, 1e-9)
                << z << " teeth, backlash " << backlash;
        }
    }
}

TEST(InvoluteGear, profileShiftThickensTheToothByTwoXmTanAlpha)
{
    InvoluteGearParameters p = paperGear(20);
    p.profileShift = 0.4;
    const InvoluteGear gear(p);
    EXPECT_NEAR(gear.toothThicknessAtRadius(gear.pitchRadius()),
                4e-3*(pi/2 + 2*0.4*std::tan(20*deg)), 1e-9);
}

TEST(InvoluteGear, flankAboveTheFormCircleIsTheInvolute)
{
    const InvoluteGear gear(paperGear(45));
    const double rp = gear.pitchRadius(), rb = gear.baseRadius();
    const double s = pi*4e-3/2;
    for (int i = 0; i <= 20; ++i)
    {
        const double r = gear.formRadius() + (gear.tipRadius() - gear.formRadius())*i/20;
        const double ar = std::acos(rb/r);
        const double expected = 2*r*(s/(2*rp) + invol(20*deg) - invol(ar));
        EXPECT_NEAR(gear.toothThicknessAtRadius(r), expected, 1e-10) << "r = " << r;
    }
}

TEST(InvoluteGear, filletMeetsTheInvoluteWithoutAStepAndReachesTheRootCircle)
{
    const InvoluteGear gear(paperGear(60));
    EXPECT_GT(gear.formRadius(), gear.rootRadius());
    EXPECT_LT(gear.formRadius(), gear.pitchRadius());
    const double eps = 1e-6;
    EXPECT_NEAR(gear.toothHalfAngle(gear.formRadius() - eps),
                gear.toothHalfAngle(gear.formRadius() + eps), 1e-4);
    // The fillet widens the tooth towards the root; below the root it is solid.
    EXPECT_GT(gear.toothHalfAngle(gear.rootRadius() + eps), gear.toothHalfAngle(gear.formRadius()));
    EXPECT_DOUBLE_EQ(gear.toothHalfAngle(gear.rootRadius() - eps), pi/60);
    EXPECT_DOUBLE_EQ(gear.toothHalfAngle(gear.tipRadius() + eps), 0);
    // The thickness falls monotonically from the root to the tip.
    double previous = 1e9;
    for (int i = 1; i <= 200; ++i)
    {
        const double r = gear.rootRadius() + (gear.tipRadius() - gear.rootRadius())*i/200;
        const double psi = gear.toothHalfAngle(r);
        EXPECT_LE(psi, previous + 1e-12) << "r = " << r;
        previous = psi;
    }
}

TEST(InvoluteGear, fewerThanSeventeenTeethAreUndercutUnlessShifted)
{
    const InvoluteGear twelve(paperGear(12));
    EXPECT_TRUE(twelve.undercut());
    // 2 h / sin^2(alpha), h the cutter's straight-flank depth:
    // 1.25 - 0.38 (1 - sin(alpha)) = 1.0 module.
    const double h = 1.25 - 0.38*(1 - std::sin(20*deg));
    EXPECT_NEAR(twelve.undercutLimitTeeth(), 2*h/std::pow(std::sin(20*deg), 2), 1e-9);
    EXPECT_NEAR(twelve.undercutLimitTeeth(), 17.1, 0.01);
    EXPECT_FALSE(InvoluteGear(paperGear(18)).undercut());
    InvoluteGearParameters p = paperGear(12);
    p.profileShift = 0.35;
    EXPECT_FALSE(InvoluteGear(p).undercut());
    // The undercut necks the tooth: below the base circle it is thinner
    // than on it, where an uncut tooth only ever widens towards the root.
    const double rb = twelve.baseRadius(), rf = twelve.rootRadius();
    double thinnest = 1e9;
    for (int i = 1; i < 100; ++i)
    {
        thinnest = std::min(thinnest, twelve.toothHalfAngle(rf + (rb - rf)*i/100));
    }
    EXPECT_LT(thinnest, twelve.toothHalfAngle(rb) - 1e-3);
    // and cut into the involute just above it.
    const double r = rb*1.002, rp = twelve.pitchRadius();
    const double involuteOnly = 2*r*(pi*4e-3/(4*rp) + invol(20*deg) - invol(std::acos(rb/r)));
    EXPECT_LT(twelve.toothThicknessAtRadius(r), involuteOnly - 1e-6);
}

TEST(InvoluteGear, containsAgreesWithItsOutlinePolygon)
{
    for (int z : {12, 45})
    {
        const InvoluteGear gear(paperGear(z));
        std::mt19937 random(z);
        std::uniform_real_distribution<double> radius(gear.rootRadius() - 1e-3, gear.tipRadius() + 1e-3);
        std::uniform_real_distribution<double> angle(-pi, pi);
        int disagree = 0, checked = 0;
        for (int i = 0; i < 20000; ++i)
        {
            const double r = radius(random), a = angle(random);
            const Vector2 x(r*std::cos(a), r*std::sin(a));
            if (gear.contains(x) != insidePolygon(gear.outline(), x))
            {
                // Only within the polygon's chord error of the true outline
                // (a few um on the fillet of a 4 mm module).
                if (distanceToPolygon(gear.outline(), x) > 5e-6) ++disagree;
            }
            ++checked;
        }
        EXPECT_EQ(disagree, 0) << z << " teeth, " << checked << " points";
    }
}

TEST(InvoluteGear, binnedDistanceToTheOutlineIsExactWithinItsReach)
{
    // What particleGen lays the gears' surface layers and keeps fluid out by.
    for (int z : {12, 45})
    {
        const InvoluteGear gear(paperGear(z));
        const double reach = 6e-3;
        const PolygonDistance distance(gear.outline(), reach);
        EXPECT_NEAR(polygonArea(gear.outline()), signedArea(gear.outline()), 1e-15);
        std::mt19937 random(z);
        std::uniform_real_distribution<double> radius(gear.rootRadius() - 8e-3, gear.tipRadius() + 8e-3);
        std::uniform_real_distribution<double> angle(-pi, pi);
        for (int i = 0; i < 5000; ++i)
        {
            const double r = radius(random), a = angle(random);
            const Vector2 x(r*std::cos(a), r*std::sin(a));
            const double exact = distanceToPolygon(gear.outline(), x);
            ASSERT_NEAR(distance(x), std::min(exact, reach), 1e-15) << x.transpose();
        }
    }
}

TEST(InvoluteGear, nearestPointOfTheOutlineKnowsWhichSideItIsOn)
{
    // What fluid is put back out of a gear by and counted inside one by: the
    // same polygon, so that fluid put back is never counted.
    const InvoluteGear gear(paperGear(12));
    std::vector<Vector2> reversed(gear.outline().rbegin(), gear.outline().rend());
    // An L: five convex corners and one reflex (at (1, 1)).
    const std::vector<Vector2> ell{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    for (const auto& [polygon, reach, spread] :
         {std::tuple{gear.outline(), 6e-3, 8e-3}, std::tuple{reversed, 6e-3, 8e-3},
          std::tuple{ell, 0.5, 0.0}})
    {
        const PolygonDistance distance(polygon, reach);
        std::mt19937 random(7);
        std::uniform_real_distribution<double> radius(gear.rootRadius() - spread, gear.tipRadius() + spread);
        std::uniform_real_distribution<double> angle(-pi, pi), square(-0.3, 2.3);
        int inside = 0, outside = 0;
        for (int i = 0; i < 20000; ++i)
        {
            const double r = radius(random), a = angle(random);
            const Vector2 x = spread > 0 ? Vector2(r*std::cos(a), r*std::sin(a))
                                         : Vector2(square(random), square(random));
            const std::optional<PolygonDistance::Nearest> near = distance.nearest(x);
            if (!near) continue;
            ASSERT_EQ(near->inside, insidePolygon(polygon, x)) << x.transpose();
            ASSERT_NEAR((near->point - x).norm(), distance(x), 1e-15);
            ++(near->inside ? inside : outside);
        }
        EXPECT_GT(inside, 1000);
        EXPECT_GT(outside, 1000);
    }
}

TEST(InvoluteGear, gearSolidIsItsOutlinePolygonLessTheBore)
{
    Gear gear{"g", 0, InvoluteGear(paperGear(12))};
    gear.boreRadius = 5e-3;
    const double reach = 6e-3;
    const GearSolid solid(gear, reach);
    std::mt19937 random(12);
    std::uniform_real_distribution<double> radius(0, gear.shape.tipRadius() + 2e-3);
    std::uniform_real_distribution<double> angle(-pi, pi);
    int inside = 0;
    for (int i = 0; i < 20000; ++i)
    {
        const double r = radius(random), a = angle(random);
        const Vector2 x(r*std::cos(a), r*std::sin(a));
        const bool expected = r >= gear.boreRadius && insidePolygon(gear.shape.outline(), x);
        const std::optional<GearSolid::Intrusion> in = solid.intrusion(x);
        ASSERT_EQ(in.has_value(), expected) << x.transpose();
        ASSERT_EQ(solid.contains(x, 0), expected);
        if (!in) continue;
        ++inside;
        const double depth = std::min({distanceToPolygon(gear.shape.outline(), x), r - gear.boreRadius, reach});
        ASSERT_NEAR(in->depth, depth, 1e-15);
        ASSERT_EQ(in->surface.has_value(), distanceToPolygon(gear.shape.outline(), x) < reach);
    }
    EXPECT_GT(inside, 1000);
}

TEST(InvoluteGear, outlineIsCounterClockwiseWithToothZeroOnPlusX)
{
    const InvoluteGear gear(paperGear(45));
    const double area = signedArea(gear.outline());
    EXPECT_GT(area, pi*std::pow(gear.rootRadius(), 2));
    EXPECT_LT(area, pi*std::pow(gear.tipRadius(), 2));
    EXPECT_TRUE(gear.contains(Vector2(gear.tipRadius() - 1e-5, 0)));
    const double space = 0.5*gear.angularPitch();
    const double r = gear.tipRadius() - 1e-5;
    EXPECT_FALSE(gear.contains(Vector2(r*std::cos(space), r*std::sin(space))));
    EXPECT_TRUE(gear.contains(Vector2::Zero()));
}

TEST(InvoluteGear, rejectsParametersThatGiveNoGear)
{
    auto parameterOf = [](InvoluteGearParameters p) -> std::string
    {
        try { InvoluteGear g(p); }
        catch (const InvoluteGearError& e) { return e.parameter(); }
        return "none";
    };
    InvoluteGearParameters p = paperGear(20);
    p.teeth = 0;
    EXPECT_EQ(parameterOf(p), "teeth");
    p = paperGear(20);
    p.module = -1e-3;
    EXPECT_EQ(parameterOf(p), "module");
    p = paperGear(20);
    p.pressureAngle = 50*deg;
    EXPECT_EQ(parameterOf(p), "pressureAngle");
    p = paperGear(20);
    p.rootFillet = 1.0;
    EXPECT_EQ(parameterOf(p), "rootFillet");
    p = paperGear(8);
    p.profileShift = 1.0;  // the flanks meet below the tip circle
    EXPECT_EQ(parameterOf(p), "profileShift");
    p = paperGear(1);
    EXPECT_EQ(parameterOf(p), "dedendum");  // then teeth: no shift to blame
    p.profileShift = -0.1;
    EXPECT_EQ(parameterOf(p), "profileShift");  // a negative shift lowers the root
}
