// The speed of sound the solver derives when the case gives none: c0Factor
// times the scene's fastest velocity, and, where a jet strikes what it lands
// on, at least the c0 that holds that strike within maxDensityVariation.

#include "sph/Scene.H"
#include "particles/ParticleSet.H"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

using namespace gearSPH;

namespace
{

// A 20 deg gear of 30 teeth, module 4 mm, turning so that its flanks move
// at flankSpeed along their normal (Omega r_b).
Gear gearWithFlankSpeed(double flankSpeed, const std::string& name = "wheel")
{
    InvoluteGearParameters p;
    p.teeth = 30;
    p.module = 4e-3;
    p.pressureAngle = 20*pi/180;
    Gear gear{name, 0, InvoluteGear(p)};
    gear.omega = flankSpeed/gear.shape.baseRadius();
    return gear;
}

Jet jetAt(double speed)
{
    Jet jet;
    jet.inlet = Vector2(0, 0.1);
    jet.width = 4e-3;
    jet.length = 8e-3;
    jet.speed = speed;
    return jet;
}

// Two oil particles, the jet's front at y = 0 and its inlet at 0.1 m.
ParticleSet jetColumn()
{
    ParticleSet particles;
    particles.add(Vector2(0, 0.1), Vector2(0, -1), 1000, 300, 1e-3, Kind::fluid, -1);
    particles.add(Vector2(0, 0), Vector2(0, -1), 1000, 300, 1e-3, Kind::fluid, -1);
    return particles;
}

Scene sceneWith(double c0Factor, std::vector<Gear> gears, std::optional<Jet> jet)
{
    Scene scene;
    scene.sph.c0Factor = c0Factor;
    scene.sph.maxDensityVariation = 0.05;
    scene.gears = std::move(gears);
    scene.jet = std::move(jet);
    return scene;
}

}  // namespace

// A 3 m/s jet onto flanks that come towards it at 2 m/s strikes at 5 m/s:
// 1.25 x 5/0.05 = 125 m/s, where 20 x the fastest velocity (the jet; the
// tips move at r_tip/r_b x 2 = 2.27 m/s) would be 60 m/s.
TEST(SoundSpeed, aJetOnTurningTeethTakesTheCThatHoldsItsStrike)
{
    const Scene scene = sceneWith(20, {gearWithFlankSpeed(2)}, jetAt(3));
    const SoundSpeed c = soundSpeed(scene, jetColumn());
    EXPECT_NEAR(c.c0, 125, 1e-9);
    EXPECT_NE(c.reason.find("c0 = 125 m/s: the larger of 20 x max("), std::string::npos) << c.reason;
    EXPECT_NE(c.reason.find("1.25 x (jet on landing 3 m/s + wheel flank Omega r_b 2 m/s)/"
                            "maxDensityVariation 0.05 = 125 m/s"), std::string::npos) << c.reason;
}

// Where the factor rule already gives more, it stands.
TEST(SoundSpeed, theFactorRuleStandsWhereItHoldsTheStrikeAlready)
{
    const Scene scene = sceneWith(50, {gearWithFlankSpeed(2)}, jetAt(3));
    const SoundSpeed c = soundSpeed(scene, jetColumn());
    EXPECT_NEAR(c.c0, 150, 1e-9);  // 50 x the jet
    EXPECT_NE(c.reason.find("c0 = 150 m/s: the larger of 50 x max("), std::string::npos) << c.reason;
}

// A cylinder's surface moves along itself: the jet strikes it at its own
// speed. Without a jet nothing strikes: gears alone keep the factor rule
// (their flanks' strike at a sudden start is refused up front instead).
TEST(SoundSpeed, onlyAJetAndTheFlanksItMeetsSetTheStrike)
{
    Gear roller{"roller", 0, InvoluteGear::cylinder(0.05)};
    roller.omega = 40;  // surface at 2 m/s
    const SoundSpeed onRoller = soundSpeed(sceneWith(20, {roller}, jetAt(3)), jetColumn());
    EXPECT_NEAR(onRoller.c0, 1.25*3/0.05, 1e-9);

    const Gear gear = gearWithFlankSpeed(2);
    const double tip = gear.omega*gear.shape.tipRadius();
    const SoundSpeed noJet = soundSpeed(sceneWith(20, {gear}, std::nullopt), jetColumn());
    EXPECT_NEAR(noJet.c0, 20*tip, 1e-9);
    EXPECT_EQ(noJet.reason.rfind("c0 = ", 0), 0u) << noJet.reason;
    EXPECT_NE(noJet.reason.find(" m/s = 20 x max(wheel tip "), std::string::npos) << noJet.reason;
}

// The fastest flank counts, in whichever order the gears come; a gear at
// rest strikes nothing.
TEST(SoundSpeed, theFastestFlankSetsTheStrike)
{
    const Gear slow = gearWithFlankSpeed(1, "slow"), fast = gearWithFlankSpeed(2, "fast"),
               still = gearWithFlankSpeed(0, "still");
    for (const std::vector<Gear>& gears : {std::vector<Gear>{slow, fast}, std::vector<Gear>{fast, slow}})
    {
        const SoundSpeed c = soundSpeed(sceneWith(20, gears, jetAt(3)), jetColumn());
        EXPECT_NEAR(c.c0, 125, 1e-9);
        EXPECT_NE(c.reason.find("fast flank Omega r_b 2 m/s"), std::string::npos) << c.reason;
    }
    const SoundSpeed atRest = soundSpeed(sceneWith(20, {still}, jetAt(3)), jetColumn());
    EXPECT_NEAR(atRest.c0, 75, 1e-9);
    EXPECT_EQ(atRest.reason.find("flank"), std::string::npos) << atRest.reason;
}

// Under gravity the jet lands after falling from its highest particle to
// the lowest: sqrt(v^2 + 2 g H).
TEST(SoundSpeed, theJetStrikesAtItsSpeedAfterTheFall)
{
    Scene scene = sceneWith(10, {gearWithFlankSpeed(0.5)}, jetAt(1));
    scene.g = Vector2(0, -9.81);
    const double arrival = std::sqrt(1 + 2*9.81*0.1);
    const SoundSpeed c = soundSpeed(scene, jetColumn());
    EXPECT_NEAR(c.c0, 1.25*(arrival + 0.5)/0.05, 1e-9);
    EXPECT_NE(c.reason.find("jet on landing 1.7"), std::string::npos) << c.reason;
}

// A given c0 is used as given.
TEST(SoundSpeed, aGivenCIsUsedAsGiven)
{
    Scene scene = sceneWith(20, {gearWithFlankSpeed(2)}, jetAt(3));
    scene.sph.c0 = 30;
    EXPECT_EQ(soundSpeed(scene, jetColumn()).c0, 30);
}

// The free fall is measured along g, less its periodic components: with g
// along -x, oil lying 0.1 m along x falls sqrt(2 g 0.1); the same oil
// upright in y has no height to fall, and the reference velocity alone is
// left; with g = (-3, -4) (5 m/s^2, up = (0.6, 0.8)) the lying oil is
// 0.06 m high. With x periodic (a body-force-driven channel) g along x
// gives no fall, nor, of g = (-3, -4), more than its y part over the
// upright column's 0.1 m.
TEST(SoundSpeed, theFreeFallIsMeasuredAlongGravityOutsideThePeriodicDirections)
{
    Scene scene = sceneWith(10, {}, std::nullopt);
    scene.g = Vector2(-9.81, 0);
    scene.sph.referenceVelocity = 0.01;
    ParticleSet lying;
    lying.add(Vector2(0.1, 0), Vector2::Zero(), 1000, 300, 1e-3, Kind::fluid, -1);
    lying.add(Vector2(0, 0), Vector2::Zero(), 1000, 300, 1e-3, Kind::fluid, -1);
    EXPECT_NEAR(soundSpeed(scene, lying).c0, 10*std::sqrt(2*9.81*0.1), 1e-9);
    EXPECT_NEAR(soundSpeed(scene, jetColumn()).c0, 10*0.01, 1e-12);
    scene.g = Vector2(-3, -4);
    EXPECT_NEAR(soundSpeed(scene, lying).c0, 10*std::sqrt(2*5*0.06), 1e-9);

    scene.sph.periodicity.periodic[0] = true;
    EXPECT_NEAR(soundSpeed(scene, jetColumn()).c0, 10*std::sqrt(2*4*0.1), 1e-9);
    scene.g = Vector2(-9.81, 0);
    EXPECT_NEAR(soundSpeed(scene, jetColumn()).c0, 10*0.01, 1e-12);
}
