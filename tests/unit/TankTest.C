// The tank's walls as the solver sees them: what is inside a wall, and
// which way fluid found there leaves it.

#include "sph/Scene.H"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace gearSPH;

namespace
{

// 0.2 x 0.15 m inside, walls three layers of 1 cm.
const Tank tank{0.2, 0.15, 0.03};
const double clearance = 1e-5;

struct Moved
{
    Vector2 x, v;
    double depth;
};

Moved putOut(const Vector2& from, const Vector2& x, const Vector2& v)
{
    Moved m{x, v, 0};
    EXPECT_TRUE(tank.behindWall(x)) << x.transpose();
    m.depth = tank.putOutOfWall(m.x, m.v, from, clearance);
    return m;
}

}  // namespace

TEST(Tank, insideAWallIsWithinItsLayersBelowItsTop)
{
    EXPECT_TRUE(tank.behindWall(Vector2(-0.01, 0.05)));
    EXPECT_TRUE(tank.behindWall(Vector2(0.21, 0.05)));
    EXPECT_TRUE(tank.behindWall(Vector2(0.1, -0.02)));
    EXPECT_TRUE(tank.behindWall(Vector2(-0.02, -0.02)));   // a bottom corner
    EXPECT_FALSE(tank.behindWall(Vector2(0.1, 0.05)));     // in the tank
    EXPECT_FALSE(tank.behindWall(Vector2(-0.04, 0.05)));   // beyond the left wall
    EXPECT_FALSE(tank.behindWall(Vector2(0.24, 0.05)));    // beyond the right wall
    EXPECT_FALSE(tank.behindWall(Vector2(0.1, -0.04)));    // under the floor
    EXPECT_FALSE(tank.behindWall(Vector2(-0.01, 0.16)));   // above the wall's top
    EXPECT_DOUBLE_EQ(tank.depthBehindWall(Vector2(-0.01, 0.05)), 0.01);   // nearest: the inner face
    EXPECT_NEAR(tank.depthBehindWall(Vector2(-0.025, 0.05)), 0.005, 1e-15); // nearest: the outer face
    EXPECT_NEAR(tank.depthBehindWall(Vector2(-0.01, 0.145)), 0.005, 1e-15); // nearest: the top
}

// Oil that crossed a wall within one step goes back to the side it came
// from, however deep it got: from the tank two thirds of the way through
// the left wall, it goes back into the tank, not out of it.
TEST(Tank, fluidBehindAWallGoesBackToTheSideItCameFrom)
{
    const Moved fromTank = putOut(Vector2(0.005, 0.05), Vector2(-0.02, 0.05), Vector2(-2, 0.5));
    EXPECT_EQ(fromTank.x, Vector2(clearance, 0.05));
    EXPECT_EQ(fromTank.v, Vector2(0, 0.5));
    EXPECT_DOUBLE_EQ(fromTank.depth, 0.02);

    const Moved fromBeyond = putOut(Vector2(-0.04, 0.05), Vector2(-0.025, 0.05), Vector2(2, -1));
    EXPECT_EQ(fromBeyond.x, Vector2(-0.03 - clearance, 0.05));
    EXPECT_EQ(fromBeyond.v, Vector2(0, -1));
    EXPECT_NEAR(fromBeyond.depth, 0.005, 1e-15);

    const Moved fromAbove = putOut(Vector2(0.205, 0.16), Vector2(0.21, 0.145), Vector2(0.5, -1));
    EXPECT_EQ(fromAbove.x, Vector2(0.21, 0.15 + clearance));
    EXPECT_EQ(fromAbove.v, Vector2(0.5, 0));
    EXPECT_NEAR(fromAbove.depth, 0.005, 1e-15);

    // Into a bottom corner from the tank: back across both inner faces.
    const Moved corner = putOut(Vector2(0.002, 0.002), Vector2(-0.004, -0.003), Vector2(-1, -1));
    EXPECT_EQ(corner.x, Vector2(clearance, clearance));
    EXPECT_EQ(corner.v, Vector2(0, 0));
    EXPECT_NEAR(corner.depth, 0.005, 1e-15);

    // Already within the wall before the step: out through the nearest face.
    const Moved within = putOut(Vector2(-0.015, 0.05), Vector2(-0.02, 0.05), Vector2(-0.5, 0));
    EXPECT_EQ(within.x, Vector2(-0.03 - clearance, 0.05));
    EXPECT_EQ(within.v, Vector2(-0.5, 0));
    EXPECT_NEAR(within.depth, 0.01, 1e-15);
}

// Every wall region (both side walls, the floor, both bottom corners, the
// tops) from every side (the tank, beyond each wall, below, above, within):
// put out, the point is in no wall, it has not moved farther than it was
// deep plus the clearance, and it does not move straight back in.
TEST(Tank, fluidPutOutOfAWallIsInNoWallAndNotMovingBackIn)
{
    const std::vector<Vector2> inWall{{-0.005, 0.07}, {-0.025, 0.07}, {0.205, 0.07}, {0.228, 0.07},
                                      {0.1, -0.004}, {0.1, -0.027}, {-0.01, -0.02}, {0.215, -0.005},
                                      {-0.015, 0.149}, {0.21, 0.1499}, {-0.03, 0.05}, {0.0, -0.03}};
    const std::vector<Vector2> from{{0.1, 0.07}, {0.002, 0.001}, {0.1, 0.2}, {-0.04, 0.07},
                                    {0.24, 0.07}, {0.1, -0.04}, {-0.01, 0.16}, {-0.015, 0.07}};
    for (const Vector2& x : inWall)
    {
        ASSERT_TRUE(tank.behindWall(x)) << x.transpose();
        for (const Vector2& f : from)
        {
            Vector2 moved = x, v(0.3*(x - f).normalized());  // moving as it came in, from f to x
            const double depth = tank.putOutOfWall(moved, v, f, clearance);
            SCOPED_TRACE("x (" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ") from ("
                         + std::to_string(f[0]) + ", " + std::to_string(f[1]) + ")");
            EXPECT_FALSE(tank.behindWall(moved)) << moved.transpose();
            EXPECT_LE((moved - x).norm(), depth + 2*clearance);
            EXPECT_GE(depth, tank.depthBehindWall(x) - 1e-15);
            // Moving on from where it was put, it does not re-enter within a step of 1e-4 s.
            EXPECT_FALSE(tank.behindWall(moved + 1e-4*v)) << moved.transpose() << " v " << v.transpose();
        }
    }
}
