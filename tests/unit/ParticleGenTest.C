// particleGen: the lattices of tank, pool, gears, jet and regions (library),
// and the utility itself run on temporary cases: the paper's scenes, the
// validation scenes, the spacing and separation of kinds, the initial
// fields of regions, and every input mistake it must name.

#include "geometry/GearParticles.H"
#include "geometry/GearTrain.H"
#include "geometry/Jet.H"
#include "geometry/Lattice.H"
#include "geometry/PointGrid.H"
#include "geometry/Region.H"
#include "particles/FieldIO.H"
#include "particles/ParticleSet.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>


using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

// ------------------------------------------------------------ temp cases

std::string header(const std::string& object, const std::string& cls = "dictionary")
{
    return "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class " + cls
           + ";\n    object " + object + ";\n}\n";
}

const std::string genDict = R"(
dx      1.5e-3;
tank    { width 0.8; height 0.25; }
pool    { depth 0.15; }
)";

const std::string gearDict = R"(
gears
{
    wheel
    {
        teeth 60; module 4e-3; pressureAngle 20;
        centre (0.28 0.14 0); speed 15; sense clockwise; temperature 333;
    }
    pinion
    {
        teeth 45; module 4e-3; meshWith wheel; temperature 333;
    }
}
)";

const std::string jetDict = R"(
inlet (0.44 0.53 0); direction (0 -1 0); width 0.015; length 0.16;
speed 1.0; temperature 293;
)";

std::string replace(std::string text, const std::string& from, const std::string& to)
{
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the text");
    return text.replace(at, from.size(), to);
}

void write(const fs::path& file, const std::string& text)
{
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
}

// A case folder of its own for each test (NAME in a folder of its own),
// removed afterwards with that folder.
class TempCase
{
public:
    explicit TempCase(const std::string& name)
        : root_(test::uniqueTempPath("ParticleGenTest")), dir_(root_/name)
    {
        fs::create_directories(dir_);
    }
    ~TempCase()
    {
        std::error_code ec;
        fs::remove_all(root_, ec);
    }
    const fs::path& dir() const { return dir_; }

    // The standard scene's dictionaries; pass "" to leave one out.
    void writeScene(const std::string& gen = genDict, const std::string& gears = gearDict,
                    const std::string& jet = "") const
    {
        write(dir_/"system/particleGenDict", header("particleGenDict") + gen);
        if (!gears.empty()) write(dir_/"system/gearDict", header("gearDict") + gears);
        if (!jet.empty()) write(dir_/"system/jetDict", header("jetDict") + jet);
        write(dir_/"system/sphDict", header("sphDict") + "hOverDx 1.2;\nkernel WendlandC2;\n");
        write(dir_/"constant/oilProperties",
              header("oilProperties") + "#includeEtc \"materials/gearOil\"\nT 293;\n");
        write(dir_/"constant/gearProperties",
              header("gearProperties") + "#includeEtc \"materials/steel\"\n");
    }
    // A tutorial's system/ and constant/.
    void copyTutorial(const std::string& name) const
    {
        const fs::path from = fs::path(GEARSPH_PROJECT_DIR)/"tutorials"/name;
        for (const char* sub : {"system", "constant"})
        {
            fs::copy(from/sub, dir_/sub, fs::copy_options::recursive);
        }
    }

private:
    fs::path root_, dir_;
};

struct Result
{
    int code = -1;
    std::string out, err;
};

std::string slurp(const fs::path& file)
{
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

Result particleGen(const TempCase& c, const std::string& options = "")
{
    const fs::path binary = fs::path(GEARSPH_BIN_DIR)/"particleGen";
    EXPECT_TRUE(fs::exists(binary)) << binary << " is missing: ./Allwmake particleGen";
    const fs::path out = c.dir()/"stdout.txt", err = c.dir()/"stderr.txt";
    const std::string command = binary.string() + " -case " + c.dir().string() + " " + options
                                + " > " + out.string() + " 2> " + err.string();
    const int status = std::system(command.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

bool has(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

// In the gear's solid at t = 0, allowing for the round-off of rotating a
// lattice point that lies on the outline into the world and back.
bool inSolid(const Gear& g, const Vector2& x)
{
    const Vector2 p = g.toGearFrame(x, 0);
    return g.shape.contains(p, -1e-12) && p.norm() >= g.innerRadius() - 1e-12;
}

std::vector<Gear> gearsOf(const TempCase& c)
{
    return readGears(Dictionary::read(c.dir()/"system/gearDict"));
}

// Distance from a gear-frame point to the outline polygon, edge by edge
// (no binning: independent of the library's PolygonDistance).
double outlineDistance(const InvoluteGear& shape, const Vector2& p)
{
    const std::vector<Vector2>& o = shape.outline();
    double d2 = 1e300;
    for (std::size_t i = 0, j = o.size() - 1; i < o.size(); j = i++)
    {
        const Vector2 e = o[i] - o[j];
        const double t = std::clamp((p - o[j]).dot(e)/e.squaredNorm(), 0.0, 1.0);
        d2 = std::min(d2, (o[j] + t*e - p).squaredNorm());
    }
    return std::sqrt(d2);
}

// Points of the outline (gear frame): its vertices and the middles and
// quarters of its edges.
std::vector<Vector2> outlinePoints(const InvoluteGear& shape)
{
    const std::vector<Vector2>& o = shape.outline();
    std::vector<Vector2> points;
    for (std::size_t i = 0; i < o.size(); ++i)
    {
        const Vector2& a = o[i];
        const Vector2& b = o[(i + 1)%o.size()];
        for (const double f : {0.0, 0.25, 0.5, 0.75}) points.push_back(a + f*(b - a));
    }
    return points;
}

// The paper's pair as particleGen reads it, each gear placed and phased,
// with or without their bores.
std::vector<Gear> paperGears(bool bores)
{
    InvoluteGearParameters p;
    p.module = 4e-3;
    p.pressureAngle = 20*pi/180;
    p.teeth = 60;
    Gear wheel{"wheel", 0, InvoluteGear(p)};
    wheel.centre = Vector2(0.28, 0.14);
    p.teeth = 45;
    Gear pinion{"pinion", 1, InvoluteGear(p)};
    pinion.centre = Vector2(0.49, 0.14);
    pinion.phase = meshingPhase(wheel.shape, 0, Vector2(1, 0), pinion.shape);
    if (bores)
    {
        wheel.boreRadius = 0.03;
        pinion.boreRadius = 0.025;
    }
    return {wheel, pinion};
}

}  // namespace

// ----------------------------------------------------------- the lattices

TEST(ParticleGen, wallLayersFillTheKernelSupport)
{
    EXPECT_EQ(wallLayers(1.2), 3);   // 2h = 2.4 dx
    EXPECT_EQ(wallLayers(1.0), 2);
    EXPECT_EQ(wallLayers(1.5), 3);   // exactly 3 dx: no fourth layer from round-off
    EXPECT_EQ(wallLayers(2.0), 4);
}

TEST(ParticleGen, tankWallsSurroundTheInsideOpenAtTheTop)
{
    const double dx = 0.01, width = 0.5, height = 0.2;
    const std::vector<Vector2> walls = tankWallLattice(width, height, dx, 3);
    EXPECT_EQ(walls.size(), std::size_t(3*(2*20 + 50 + 2*3)));
    PointGrid grid(dx);
    for (const Vector2& x : walls)
    {
        EXPECT_FALSE(x[0] > 0 && x[0] < width && x[1] > 0) << x.transpose();
        EXPECT_LT(x[1], height);
        EXPECT_GT(x[0], -3*dx);
        EXPECT_GT(x[1], -3*dx);
        EXPECT_FALSE(grid.anyCloserThan(x, 0.999*dx)) << "two wall particles at " << x.transpose();
        grid.insert(x);
    }
}

TEST(ParticleGen, poolCellsLieWhollyInsideTheTank)
{
    const std::vector<Vector2> pool = poolLattice(0.8, 0.15, 1.5e-3);
    EXPECT_EQ(pool.size(), std::size_t(533*100));
    for (const Vector2& x : pool)
    {
        ASSERT_GE(x[0] - 0.75e-3, -1e-12);
        ASSERT_LE(x[0] + 0.75e-3, 0.8 + 1e-12);
        ASSERT_LE(x[1] + 0.75e-3, 0.15 + 1e-12);
    }
}

// ------------------------------------------------- gears' surface layers

TEST(ParticleGen, gearSurfaceLayersFillTheKernelSupportAndOneMore)
{
    EXPECT_EQ(gearSurfaceLayers(1.2), 4);  // 2h = 2.4 dx: 3 wall layers + 1
    EXPECT_EQ(gearSurfaceLayers(1.5), 4);
    EXPECT_EQ(gearSurfaceLayers(2.0), 5);
}

TEST(ParticleGen, gearOuterLayerLiesHalfADxInsideTheOutlineAllRound)
{
    for (const double dx : {1.5e-3, 1e-3})
    {
        for (const Gear& g : paperGears(true))
        {
            SCOPED_TRACE(g.name + " at dx " + std::to_string(dx));
            const GearParticles layout = gearParticles(g, dx, 4);
            ASSERT_EQ(layout.surfaceLayers, 4);
            std::size_t outer = 0;
            for (std::size_t i = 0; i < layout.size(); ++i)
            {
                const Vector2 p = g.toGearFrame(layout.x[i], 0);
                ASSERT_TRUE(g.solidContains(p)) << p.transpose();
                if (layout.source[i] == GearParticleSource::bore)
                {
                    // Rings at the bore radius + (k + 1/2) dx.
                    ASSERT_NEAR(p.norm() - g.boreRadius, (layout.layer[i] + 0.5)*dx, 1e-9*dx);
                }
                if (layout.source[i] != GearParticleSource::surface) continue;
                ASSERT_GE(layout.layer[i], 0);
                ASSERT_LT(layout.layer[i], 4);
                if (layout.layer[i] > 0) continue;
                ASSERT_NEAR(outlineDistance(g.shape, p)/dx, 0.5, 0.1) << p.transpose();
                ++outer;
            }
            // The whole way round: about one particle per dx of the layer
            // curve, and a particle of it within 0.8 dx of every point of
            // the outline.
            const double perimeter = [&]
            {
                const std::vector<Vector2>& o = g.shape.outline();
                double l = 0;
                for (std::size_t i = 0, j = o.size() - 1; i < o.size(); j = i++) l += (o[i] - o[j]).norm();
                return l;
            }();
            EXPECT_GT(outer*dx, 0.8*perimeter);
            PointGrid outerGrid(dx);
            for (std::size_t i = 0; i < layout.size(); ++i)
            {
                if (layout.source[i] == GearParticleSource::surface && layout.layer[i] == 0)
                {
                    outerGrid.insert(g.toGearFrame(layout.x[i], 0));
                }
            }
            for (const Vector2& o : outlinePoints(g.shape))
            {
                ASSERT_LT(outerGrid.nearestDistance(o), 0.8*dx) << o.transpose();
            }
        }
    }
}

TEST(ParticleGen, gearParticlesKeepTheirSpacingAndCoverTheSurface)
{
    for (const double dx : {1.5e-3, 1e-3})
    {
        for (const bool bores : {true, false})
        {
            for (const Gear& g : paperGears(bores))
            {
                SCOPED_TRACE(g.name + (bores ? " with bore" : " without bore") + " at dx "
                             + std::to_string(dx));
                const GearParticles layout = gearParticles(g, dx, 4);
                PointGrid grid(2*dx);
                grid.insert(layout.x);
                for (const Vector2& x : layout.x)
                {
                    ASSERT_GE(grid.nearestDistanceExcludingSelf(x), 0.75*dx) << x.transpose();
                }
                // Every point of the outline and of the bore circle has a
                // gear particle within 0.8 dx.
                const double c = std::cos(g.phase), s = std::sin(g.phase);
                auto world = [&](const Vector2& p) -> Vector2 { return g.centre + Vector2(c*p[0] - s*p[1], s*p[0] + c*p[1]); };
                for (const Vector2& o : outlinePoints(g.shape))
                {
                    ASSERT_LT(grid.nearestDistance(world(o)), 0.8*dx) << o.transpose();
                }
                for (int i = 0; bores && i < 3600; ++i)
                {
                    const Vector2 b = g.boreRadius*Vector2(std::cos(i*pi/1800), std::sin(i*pi/1800));
                    ASSERT_LT(grid.nearestDistance(world(b)), 0.8*dx) << b.transpose();
                }
                // Layers, rings and lattice all there.
                EXPECT_GT(layout.count(GearParticleSource::surface), 0u);
                EXPECT_EQ(layout.count(GearParticleSource::bore) > 0, bores);
                EXPECT_GT(layout.count(GearParticleSource::interior), layout.size()/2);
            }
        }
    }
}

TEST(ParticleGen, gearParticleAreasAddUpToTheSolidWithinOnePercent)
{
    for (const double dx : {1.5e-3, 1e-3, 2e-3})
    {
        for (const bool bores : {true, false})
        {
            for (const Gear& g : paperGears(bores))
            {
                SCOPED_TRACE(g.name + (bores ? " with bore" : " without bore") + " at dx "
                             + std::to_string(dx));
                const GearParticles layout = gearParticles(g, dx, 4);
                double area = 0;
                const std::vector<Vector2>& o = g.shape.outline();
                for (std::size_t i = 0, j = o.size() - 1; i < o.size(); j = i++)
                {
                    area += 0.5*(o[j][0]*o[i][1] - o[i][0]*o[j][1]);
                }
                area -= pi*g.boreRadius*g.boreRadius;
                EXPECT_NEAR(layout.solidArea/area, 1.0, 1e-12);
                EXPECT_NEAR(layout.totalArea()/area, 1.0, 0.01);
                // No particle stands for much less or much more than dx^2.
                for (const double a : layout.area)
                {
                    ASSERT_GT(a, 0.5*dx*dx);
                    ASSERT_LT(a, 3.0*dx*dx);
                }
                // The lattice inside is the gear frame's (i, j) dx lattice.
                for (std::size_t i = 0; i < layout.size(); ++i)
                {
                    if (layout.source[i] != GearParticleSource::interior) continue;
                    const Vector2 p = g.toGearFrame(layout.x[i], 0)/dx;
                    ASSERT_NEAR(p[0], std::round(p[0]), 1e-9) << p.transpose();
                    ASSERT_NEAR(p[1], std::round(p[1]), 1e-9) << p.transpose();
                    ASSERT_DOUBLE_EQ(layout.area[i], dx*dx);
                }
            }
        }
    }
}

TEST(ParticleGen, plainCylinderLayersAreRingsWhoseAreasAddUpToTheAnnulus)
{
    const double dx = 0.025;
    Gear g{"rotor", 0, InvoluteGear::cylinder(0.5)};
    g.boreRadius = 0.35;
    const GearParticles layout = gearParticles(g, dx, 4);
    const double area = pi*(0.5*0.5 - 0.35*0.35);
    EXPECT_NEAR(layout.totalArea()/area, 1.0, 0.005);
    // The surface layers at (k + 1/2) dx inside the radius, evenly around.
    for (std::size_t i = 0; i < layout.size(); ++i)
    {
        if (layout.source[i] != GearParticleSource::surface) continue;
        const double depth = 0.5 - layout.x[i].norm();
        const double k = depth/dx - 0.5;
        ASSERT_NEAR(k, std::round(k), 0.01) << layout.x[i].transpose();
    }
    // About one particle per dx^2 (the rings from the radius and the bore meet).
    EXPECT_NEAR(static_cast<double>(layout.size())*dx*dx/area, 1.0, 0.02);
    EXPECT_GT(layout.count(GearParticleSource::surface), 0u);
}

TEST(ParticleGen, gearLayoutIsDeterministic)
{
    const Gear g = paperGears(true)[1];
    const GearParticles a = gearParticles(g, 1.5e-3, 4), b = gearParticles(g, 1.5e-3, 4);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        ASSERT_EQ(a.x[i], b.x[i]);
        ASSERT_EQ(a.area[i], b.area[i]);
    }
}

TEST(ParticleGen, jetRowsContinueTheColumnLattice)
{
    Jet jet;
    jet.inlet = Vector2(0.44, 0.53);
    jet.direction = Vector2(0, -1);
    jet.width = 0.015;
    jet.length = 0.16;
    const double dx = 1.5e-3;
    EXPECT_EQ(jetRowParticles(jet, dx), 10);
    EXPECT_EQ(jetColumnRows(jet, dx), 107);
    const std::vector<Vector2> column = jetColumn(jet, dx);
    ASSERT_EQ(column.size(), 1070u);
    for (int i = 0; i < 107; ++i)
    {
        const std::vector<Vector2> row = jetRow(jet, (i + 0.5)*dx, dx);
        for (int j = 0; j < 10; ++j)
        {
            EXPECT_NEAR((row[j] - column[10*i + j]).norm(), 0, 1e-15);
        }
    }
    // Rows across: dx apart, centred on the axis; the first row half a dx
    // below the inlet plane.
    const std::vector<Vector2> first = jetRow(jet, 0.5*dx, dx);
    for (int j = 0; j < 10; ++j)
    {
        EXPECT_NEAR(first[j][1], 0.53 - 0.5*dx, 1e-15);
        EXPECT_NEAR(first[j][0], 0.44 + (j - 4.5)*dx, 1e-15);  // across = (1 0)
    }
}

// ------------------------------------------------------ the paper's scenes

TEST(ParticleGen, paperOilPoolSceneComesWithinFifteenPercentOf75000)
{
    TempCase c("oilPool");
    c.copyTutorial("oilPool");
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    std::cout << "oil pool scene: " << p.count(Kind::fluid) << " fluid, " << p.count(Kind::wall)
              << " wall, " << p.count(Kind::gear) << " gear, " << p.size()
              << " in all (paper: 75,000)\n";
    EXPECT_NEAR(p.size(), 75000.0, 0.15*75000);
}

TEST(ParticleGen, paperJetSceneComesWithinFifteenPercentOf30000)
{
    TempCase c("oilJet");
    c.copyTutorial("oilJet");
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    std::cout << "oil jet scene: " << p.count(Kind::fluid) << " fluid (jet), " << p.count(Kind::wall)
              << " wall, " << p.count(Kind::gear) << " gear, " << p.size()
              << " in all (paper: 30,000)\n";
    EXPECT_NEAR(p.size(), 30000.0, 0.15*30000);
}

TEST(ParticleGen, noParticleStartsInAnotherKindsRegion)
{
    TempCase c("regions");
    c.writeScene(genDict, replace(gearDict, "temperature 333;\n    }\n    pinion",
                                  "temperature 333; bore 0.03;\n    }\n    pinion"),
                 jetDict);
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    const std::vector<Gear> gears = gearsOf(c);
    std::size_t jet = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        const Vector2& x = p.x[i];
        const bool inTank = x[0] > 0 && x[0] < 0.8 && x[1] > 0;
        switch (p.kind[i])
        {
            case Kind::fluid:
                for (const Gear& g : gears) ASSERT_FALSE(g.outlineContains(x, 0)) << x.transpose();
                ASSERT_TRUE(inTank) << x.transpose();
                ASSERT_EQ(p.body[i], -1);
                jet += x[1] > 0.3;
                break;
            case Kind::wall:
                ASSERT_FALSE(inTank) << x.transpose();
                ASSERT_EQ(p.body[i], -1);
                break;
            case Kind::gear:
                ASSERT_TRUE(inTank) << x.transpose();
                ASSERT_GE(p.body[i], 0);
                ASSERT_LT(p.body[i], 2);
                ASSERT_TRUE(inSolid(gears[p.body[i]], x)) << x.transpose();
                for (const Gear& g : gears)
                {
                    if (g.body != p.body[i]) { ASSERT_FALSE(g.outlineContains(x, 0)) << x.transpose(); }
                }
                break;
        }
    }
    EXPECT_EQ(jet, 1070u);
}

TEST(ParticleGen, latticeSpacingAndClearanceHold)
{
    TempCase c("spacing");
    c.writeScene(genDict, gearDict, jetDict);
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    const double dx = 1.5e-3;
    // Fluid keeps dx from walls and fluid, 0.9 dx (gearClearance) from gear
    // particles, and dx/2 from gear outlines; packing against the gears may
    // then bring it to 0.75 dx of walls, 0.6 dx of gear particles and 0.5 dx
    // of other fluid (the lattice it does not touch keeps dx exactly); a
    // gear's particles keep 0.75 dx within it.
    PointGrid walls(dx), fluid(dx), gearGrid(dx);
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        (p.kind[i] == Kind::gear ? gearGrid : p.kind[i] == Kind::wall ? walls : fluid).insert(p.x[i]);
    }
    const std::vector<Gear> gears = gearsOf(c);
    std::size_t closerThanDx = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        if (p.kind[i] != Kind::fluid) continue;
        ASSERT_GT(walls.nearestDistance(p.x[i]), 0.75*dx*(1 - 1e-9)) << p.x[i].transpose();
        ASSERT_GT(gearGrid.nearestDistance(p.x[i]), 0.6*dx*(1 - 1e-9)) << p.x[i].transpose();
        const double d = fluid.nearestDistanceExcludingSelf(p.x[i]);
        ASSERT_GT(d, 0.5*dx) << p.x[i].transpose();
        closerThanDx += d < dx*(1 - 1e-9);
        for (const Gear& g : gears)
        {
            ASSERT_GE(GearOutlineDistance(g, dx)(p.x[i]), 0.5*dx*(1 - 1e-6)) << p.x[i].transpose();
        }
    }
    // Only the oil next to the gears is packed.
    EXPECT_GT(closerThanDx, 0u);
    EXPECT_LT(closerThanDx, p.count(Kind::fluid)/5);
    for (int body : {0, 1})
    {
        PointGrid grid(dx);
        for (std::size_t i = 0; i < p.size(); ++i) if (p.body[i] == body) grid.insert(p.x[i]);
        for (std::size_t i = 0; i < p.size(); ++i)
        {
            if (p.body[i] != body) continue;
            const double nearest = grid.nearestDistanceExcludingSelf(p.x[i]);
            ASSERT_GE(nearest, 0.75*dx) << p.x[i].transpose();
            ASSERT_LE(nearest, 1.25*dx) << p.x[i].transpose();
        }
    }
    // Masses, densities, temperatures and motion at t = 0.
    std::map<int, double> gearMass;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        ASSERT_EQ(p.x0[i], p.x[i]);
        if (p.kind[i] == Kind::gear)
        {
            const Gear& g = gears[p.body[i]];
            ASSERT_DOUBLE_EQ(p.rho[i], 7850);
            ASSERT_GT(p.mass[i], 0.5*7850*dx*dx);
            ASSERT_LT(p.mass[i], 3.0*7850*dx*dx);
            gearMass[p.body[i]] += p.mass[i];
            ASSERT_DOUBLE_EQ(p.T[i], 333);
            const Vector2 r = p.x[i] - g.centre;
            ASSERT_NEAR((p.v[i] - g.omega*Vector2(-r[1], r[0])).norm(), 0, 1e-12);
        }
        else
        {
            ASSERT_DOUBLE_EQ(p.rho[i], 800);
            ASSERT_DOUBLE_EQ(p.mass[i], 800*dx*dx);
            ASSERT_DOUBLE_EQ(p.T[i], 293);
            const double speed = p.x[i][1] > 0.3 ? 1.0 : 0.0;  // the jet moves down
            ASSERT_NEAR((p.v[i] - Vector2(0, -speed)).norm(), 0, 1e-15);
        }
    }
    // Each gear's mass: rho_gear times its solid's area, within 1 %.
    for (const Gear& g : gears)
    {
        const double area = gearParticles(g, dx, 4).solidArea;
        EXPECT_NEAR(gearMass[g.body]/(7850*area), 1.0, 0.01) << g.name;
    }
}

TEST(ParticleGen, fluidStartsAtLeastHalfADxOutsideTheGearOutlines)
{
    // The pool scene with bores, the jet, and a fluid region over the
    // wheel; dx 1.5 mm and a spacing off the gears' lattice.
    for (const char* dx : {"1.5e-3", "1.2e-3"})
    {
        SCOPED_TRACE(std::string("dx ") + dx);
        TempCase c(std::string("halfDx-") + dx);
        c.writeScene(replace(genDict, "dx      1.5e-3;", std::string("dx ") + dx + ";") + R"(
regions { film { kind fluid; shape box; min (0.15 0.15 0); max (0.45 0.21 0); } }
)", replace(replace(gearDict, "temperature 333;\n    }\n    pinion", "temperature 333; bore 0.03;\n    }\n    pinion"),
            "meshWith wheel;", "meshWith wheel; bore 0.025;"), jetDict);
        const Result r = particleGen(c);
        ASSERT_EQ(r.code, 0) << r.err;
        const ParticleSet p = readTimeFolder(c.dir()/"0");
        const double h = std::stod(dx);
        std::size_t near = 0;
        for (const Gear& g : gearsOf(c))
        {
            for (std::size_t i = 0; i < p.size(); ++i)
            {
                if (p.kind[i] != Kind::fluid) continue;
                const Vector2 q = g.toGearFrame(p.x[i], 0);
                if (q.norm() > g.shape.tipRadius() + h) continue;
                ASSERT_FALSE(g.shape.contains(q)) << p.x[i].transpose();
                const double d = outlineDistance(g.shape, q);
                ASSERT_GE(d, 0.5*h*(1 - 1e-9)) << p.x[i].transpose();
                near += d < h;
            }
        }
        // And it comes that close: fluid all along the submerged outlines.
        EXPECT_GT(near, 500u);
        EXPECT_TRUE(has(r.out, "from gear outlines")) << r.out;
    }
}

TEST(ParticleGen, summaryGivesCountsMassesAndGearData)
{
    TempCase c("summary");
    c.writeScene();
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* part : {"fluid", "wall", "gear", "body 0 wheel", "body 1 pinion", "total",
                             "mass [kg/m]", "pitch diameter [mm]", "base diameter [mm]",
                             "tip diameter [mm]", "root diameter [mm]", "contact ratio 1.76",
                             "centre distance 210 mm", "3 wall layers", "surface layers",
                             "surface particles", "interior particles", "mass - rho A [%]",
                             "from gear particles 0.00135 m"})
    {
        EXPECT_TRUE(has(r.out, part)) << "no '" << part << "' in\n" << r.out;
    }
}

// ---------------------------------------------------------- input mistakes

TEST(ParticleGen, rejectsNonPositiveDx)
{
    TempCase c("dx");
    c.writeScene(replace(genDict, "dx      1.5e-3;", "dx      0;"));
    const Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/particleGenDict, line 9")) << r.err;
    EXPECT_TRUE(has(r.err, "'dx' must be positive")) << r.err;
    EXPECT_FALSE(fs::exists(c.dir()/"0"));
}

TEST(ParticleGen, rejectsNonPositiveModuleAndTeeth)
{
    TempCase c("module");
    c.writeScene(genDict, replace(gearDict, "teeth 45; module 4e-3;", "teeth 45; module -4e-3;"));
    Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/gearDict, line 18")) << r.err;
    EXPECT_TRUE(has(r.err, "'module' must be positive")) << r.err;

    c.writeScene(genDict, replace(gearDict, "teeth 60;", "teeth -60;"));
    r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/gearDict, line 13")) << r.err;
    EXPECT_TRUE(has(r.err, "'teeth' must be a positive whole number")) << r.err;
}

TEST(ParticleGen, warnsAboutUndercutWithoutProfileShift)
{
    TempCase c("undercut");
    const std::string small = R"(
gears { small { teeth 14; module 4e-3; centre (0.3 0.1 0); speed 10; sense clockwise; temperature 333; } }
)";
    c.writeScene(genDict, small);
    const Result r = particleGen(c);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(has(r.err, "WARNING in ")) << r.err;
    EXPECT_TRUE(has(r.err, "system/gearDict, line 9, column 23")) << r.err;
    EXPECT_TRUE(has(r.err, "undercut limit 17.1")) << r.err;
    EXPECT_TRUE(has(r.err, "profileShift of at least")) << r.err;
}

TEST(ParticleGen, rejectsDxTooCoarseToResolveATooth)
{
    TempCase c("coarse");
    c.writeScene(replace(genDict, "dx      1.5e-3;", "dx      2.5e-3;"));
    const Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/particleGenDict")) << r.err;
    EXPECT_TRUE(has(r.err, "too coarse for gear 'wheel'")) << r.err;
    EXPECT_TRUE(has(r.err, "use dx <= 0.00209")) << r.err;
}

// A cylinder narrower than 3 dx lays a particle or two, or none (helper-71:
// a radius under 0.48 dx laid none, and the solver then refused the body).
TEST(ParticleGen, rejectsACylinderNarrowerThanThreeParticles)
{
    TempCase c("thinCylinder");
    c.writeScene(genDict, R"(
gears { pin { radius 2e-3; centre (0.3 0.1 0); speed 10; sense clockwise; temperature 333; } }
)");
    const Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/gearDict, line 9, column 22")) << r.err;  // its radius
    EXPECT_TRUE(has(r.err, "cylinder 'pin' is 0.004 m across: 2.67 particles at dx = 0.0015 m")) << r.err;
    EXPECT_TRUE(has(r.err, "give radius 0.00225 or more")) << r.err;
}

TEST(ParticleGen, rejectsGearsOverlappingEachOther)
{
    TempCase c("overlap");
    c.writeScene(genDict, replace(gearDict, "meshWith wheel;", "meshWith wheel; centreDistance 0.206;"));
    const Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/gearDict, line 18")) << r.err;
    EXPECT_TRUE(has(r.err, "gears 'wheel' and 'pinion' overlap")) << r.err;
}

TEST(ParticleGen, rejectsAGearOverlappingTheWalls)
{
    TempCase c("walls");
    c.writeScene(genDict, replace(gearDict, "centre (0.28 0.14 0);", "centre (0.1 0.14 0);"));
    Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/gearDict, line 14")) << r.err;
    EXPECT_TRUE(has(r.err, "overlaps the left wall")) << r.err;

    c.writeScene(genDict, replace(gearDict, "centre (0.28 0.14 0);", "centre (0.28 0.1 0);"));
    r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "overlaps the tank bottom")) << r.err;

    // The pinion placed by meshWith reaches past the right wall.
    c.writeScene(genDict, replace(gearDict, "centre (0.28 0.14 0);", "centre (0.6 0.14 0);"));
    r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "gear 'pinion'")) << r.err;
    EXPECT_TRUE(has(r.err, "overlaps the right wall")) << r.err;
}

TEST(ParticleGen, rejectsAPoolDeeperThanTheTank)
{
    TempCase c("deep");
    c.writeScene(replace(genDict, "depth 0.15;", "depth 0.3;"));
    const Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/particleGenDict, line 11")) << r.err;
    EXPECT_TRUE(has(r.err, "deeper than the tank")) << r.err;
}

TEST(ParticleGen, rejectsAJetStartingInsideAGear)
{
    TempCase c("jet");
    c.writeScene(genDict, gearDict, replace(jetDict, "inlet (0.44 0.53 0);", "inlet (0.49 0.30 0);"));
    const Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/jetDict, line 9")) << r.err;
    EXPECT_TRUE(has(r.err, "the jet column starts inside gear 'pinion'")) << r.err;
}

// A jet laid across the right wall (below its top) is refused there, by the
// solver's own test of the walls (Scene's Tank).
TEST(ParticleGen, rejectsAJetLaidAcrossATankWall)
{
    TempCase c("jetWall");
    c.writeScene(genDict, gearDict,
                 replace(jetDict, "inlet (0.44 0.53 0); direction (0 -1 0);", "inlet (0.75 0.2 0); direction (1 0 0);"));
    const Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/jetDict, line 9")) << r.err;
    EXPECT_TRUE(has(r.err, "the jet column starts inside the tank's walls: its particle at (0.80")) << r.err;
}

TEST(ParticleGen, rejectsUnknownKeywordsOfItsOwnDictionaries)
{
    TempCase c("unknown");
    c.writeScene(genDict + "spacing 2e-3;\n");
    const Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "spacing")) << r.err;
    EXPECT_TRUE(has(r.err, "system/particleGenDict")) << r.err;
}

TEST(ParticleGen, refusesToReplaceZeroWhenLaterTimesExistUnlessOverwrite)
{
    TempCase c("later");
    c.writeScene();
    ASSERT_EQ(particleGen(c).code, 0);
    fs::create_directories(c.dir()/"0.05");
    Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "0.05")) << r.err;
    EXPECT_TRUE(has(r.err, "-overwrite")) << r.err;

    r = particleGen(c, "-overwrite");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(c.dir()/"0.05"));
    EXPECT_TRUE(has(r.err, "WARNING")) << r.err;
    // Re-running with only 0 present replaces it without a fuss.
    fs::remove_all(c.dir()/"0.05");
    r = particleGen(c);
    EXPECT_EQ(r.code, 0) << r.err;
}

// ---------------------------------------------------------------- regions

namespace
{

// particleGenDict text parsed as the file itself, for the library readers.
Dictionary genDictOf(const std::string& text)
{
    return Dictionary::parse(header("particleGenDict") + text, "system/particleGenDict");
}

// A case of regions only (no gears), with sphDict text of its own.
void writeRegionCase(const TempCase& c, const std::string& gen,
                     const std::string& sph = "hOverDx 1.2;\n")
{
    c.writeScene(gen, "");
    write(c.dir()/"system/sphDict", header("sphDict") + sph);
}

// The error names the file, the region and the keyword.
void expectRegionError(const Result& r, const std::string& region, const std::string& key,
                       const std::string& message)
{
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/particleGenDict, line")) << r.err;
    EXPECT_TRUE(has(r.err, "region '" + region + "'") || has(r.err, "regions/" + region)) << r.err;
    EXPECT_TRUE(has(r.err, "'" + key + "'") || has(r.err, key + " ")) << r.err;
    EXPECT_TRUE(has(r.err, message)) << r.err;
}

const std::string boxCase = R"(
dx 0.01;
regions
{
    water { kind fluid; shape box; min (0 0 0); max (0.1 0.2 0); }
}
)";

}  // namespace

TEST(ParticleGen, regionBoxSitsOnItsLatticeWithSpacingDx)
{
    const double dx = 5e-3;
    const std::vector<Region> regions = readRegions(genDictOf(R"(
regions { column { kind fluid; shape box; min (0.01 0.02 0); max (0.06 0.1 0); } }
)"), dx);
    ASSERT_EQ(regions.size(), 1u);
    const Region& r = regions[0];
    EXPECT_EQ(r.name, "column");
    EXPECT_EQ(r.kind, RegionKind::fluid);
    EXPECT_EQ(r.nx, 10);
    EXPECT_EQ(r.ny, 16);
    const std::vector<RegionSite> sites = regionLattice(r, dx);
    ASSERT_EQ(sites.size(), 160u);
    PointGrid grid(2*dx);
    for (const RegionSite& s : sites) grid.insert(s.x);
    for (const RegionSite& s : sites)
    {
        EXPECT_DOUBLE_EQ(s.area, dx*dx);
        // On min + (i + 1/2, j + 1/2) dx, inside the box.
        const double i = (s.x[0] - 0.01)/dx - 0.5, j = (s.x[1] - 0.02)/dx - 0.5;
        EXPECT_NEAR(i, std::round(i), 1e-9) << s.x.transpose();
        EXPECT_NEAR(j, std::round(j), 1e-9) << s.x.transpose();
        EXPECT_GT(s.x[0], 0.01);
        EXPECT_LT(s.x[0], 0.06);
        EXPECT_GT(s.x[1], 0.02);
        EXPECT_LT(s.x[1], 0.1);
        EXPECT_NEAR(grid.nearestDistanceExcludingSelf(s.x), dx, 1e-12) << s.x.transpose();
    }
    EXPECT_NEAR(sites.front().x[0], 0.01 + 0.5*dx, 1e-15);
    EXPECT_NEAR(sites.back().x[1], 0.1 - 0.5*dx, 1e-15);
}

TEST(ParticleGen, regionAnnulusRingsAddUpToItsArea)
{
    const double dx = 1e-3;
    for (const double inner : {0.02, 0.0})
    {
        const double outer = 0.05;
        const std::vector<Region> regions = readRegions(genDictOf(
            "regions { ring { kind wall; shape annulus; centre (0.1 0.2 0); innerRadius "
            + std::to_string(inner) + "; outerRadius 0.05; } }\n"), dx);
        const Region& r = regions.at(0);
        ASSERT_EQ(r.rings, static_cast<int>(std::lround((outer - inner)/dx)));
        const std::vector<RegionSite> sites = regionLattice(r, dx);
        // Ring by ring: round(2 pi r/dx) equally spaced sites at r.
        std::map<long, int> perRing;
        double area = 0;
        for (const RegionSite& s : sites)
        {
            const double radius = (s.x - Vector2(0.1, 0.2)).norm();
            const double k = (radius - inner)/dx - 0.5;
            ASSERT_NEAR(k, std::round(k), 1e-9) << s.x.transpose();
            ++perRing[std::lround(k)];
            area += s.area;
        }
        ASSERT_EQ(perRing.size(), static_cast<std::size_t>(r.rings));
        std::size_t count = 0;
        for (const auto& [k, n] : perRing)
        {
            const double radius = inner + (k + 0.5)*dx;
            EXPECT_EQ(n, std::lround(2*pi*radius/dx)) << "ring " << k;
            count += n;
        }
        EXPECT_EQ(count, sites.size());
        EXPECT_NEAR(area/(pi*(outer*outer - inner*inner)), 1.0, 1e-12) << "innerRadius " << inner;
    }

    // Written by particleGen: the masses add up to rho0 times the area.
    TempCase c("annulus");
    writeRegionCase(c, R"(
dx 1e-3;
regions { drum { kind wall; shape annulus; centre (0 0 0); innerRadius 0.02; outerRadius 0.05; } }
)");
    const Result res = particleGen(c);
    ASSERT_EQ(res.code, 0) << res.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    double mass = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        ASSERT_EQ(p.kind[i], Kind::wall);
        ASSERT_DOUBLE_EQ(p.rho[i], 800);
        mass += p.mass[i];
    }
    EXPECT_NEAR(mass/(pi*(0.05*0.05 - 0.02*0.02)*800), 1.0, 1e-12);
    EXPECT_TRUE(has(res.out, "region drum (wall)")) << res.out;
}

TEST(ParticleGen, regionTaylorGreenVelocityPressureAndDensity)
{
    TempCase c("taylorGreen");
    writeRegionCase(c, R"(
dx 0.1;
regions
{
    vortices
    {
        kind fluid; shape box; min (0 0 0); max (1 1 0);
        velocity { type taylorGreen; U 2; L 1; }
        pressure { type taylorGreen; U 2; L 1; }
        temperature 300;
    }
}
)", "hOverDx 1.2;\nc0 20;\n");
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    ASSERT_EQ(p.size(), 100u);
    const double rho0 = 800, c0 = 20, U = 2, dx = 0.1;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        const double x = p.x[i][0], y = p.x[i][1];
        const Vector2 v(-U*std::cos(2*pi*x)*std::sin(2*pi*y), U*std::sin(2*pi*x)*std::cos(2*pi*y));
        const double pressure = -rho0*U*U/4*(std::cos(4*pi*x) + std::cos(4*pi*y));
        const double rho = rho0*std::pow(1 + 7*pressure/(rho0*c0*c0), 1.0/7);
        ASSERT_NEAR((p.v[i] - v).norm(), 0, 1e-14) << p.x[i].transpose();
        ASSERT_NEAR(p.p[i], pressure, 1e-10) << p.x[i].transpose();
        ASSERT_NEAR(p.rho[i], rho, 1e-10) << p.x[i].transpose();
        ASSERT_NEAR(p.mass[i], rho*dx*dx, 1e-12) << p.x[i].transpose();
        ASSERT_DOUBLE_EQ(p.T[i], 300);
        ASSERT_EQ(p.kind[i], Kind::fluid);
    }
    // A sample: the particle at (0.05, 0.25), where sin(2 pi y) = 1.
    const auto at = [&](double x, double y)
    {
        for (std::size_t i = 0; i < p.size(); ++i)
        {
            if ((p.x[i] - Vector2(x, y)).norm() < 1e-12) return i;
        }
        ADD_FAILURE() << "no particle at " << x << " " << y;
        return std::size_t(0);
    };
    const std::size_t s = at(0.05, 0.25);
    EXPECT_NEAR(p.v[s][0], -U*std::cos(0.1*pi), 1e-14);
    EXPECT_NEAR(p.v[s][1], 0, 1e-14);
    const std::size_t q = at(0.25, 0.45);  // cos(4 pi x) = -1
    EXPECT_NEAR(p.p[q], -rho0*U*U/4*(-1 + std::cos(1.8*pi)), 1e-10);
    EXPECT_LT(p.rho[at(0.05, 0.05)], rho0);  // p < 0 near the corner
    EXPECT_TRUE(has(r.out, "c0 20 m/s")) << r.out;
}

TEST(ParticleGen, regionRotationAndUniformVelocities)
{
    TempCase c("rotation");
    writeRegionCase(c, R"(
dx 1e-3;
regions
{
    cylinder
    {
        kind wall; shape annulus; centre (0.05 0.04 0); innerRadius 0.01; outerRadius 0.014;
        velocity { type rotation; centre (0.05 0.04 0); omega -3; }
    }
    plate { kind wall; shape box; min (0 0 0); max (0.02 0.004 0); velocity (0.5 -0.25 0); }
}
)");
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    std::size_t rotating = 0, sliding = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        const Vector2 d = p.x[i] - Vector2(0.05, 0.04);
        if (d.norm() < 0.02)
        {
            // omega e_z x (x - c): clockwise for omega < 0, |v| = |omega| r.
            ASSERT_NEAR((p.v[i] - (-3)*Vector2(-d[1], d[0])).norm(), 0, 1e-15);
            ASSERT_NEAR(p.v[i].norm(), 3*d.norm(), 1e-14);
            ++rotating;
        }
        else
        {
            ASSERT_EQ(p.v[i], Vector2(0.5, -0.25));
            ++sliding;
        }
    }
    EXPECT_EQ(sliding, 80u);
    EXPECT_EQ(rotating, p.size() - 80);
}

TEST(ParticleGen, laterRegionsLeaveSitesWithinHalfADxOfEarlierParticlesEmpty)
{
    TempCase c("overlapRule");
    // A wall frame written first; the fluid box over it on the same
    // lattice keeps only the sites the walls do not hold; a second fluid
    // box offset by 0.3 dx keeps none of its overlapping sites.
    writeRegionCase(c, R"(
dx 0.01;
regions
{
    frame { kind wall;  shape box; min (0 0 0); max (0.1 0.03 0); }
    water { kind fluid; shape box; min (0 0 0); max (0.1 0.1 0); }
    shifted { kind fluid; shape box; min (0.003 0.05 0); max (0.103 0.13 0); }
}
)");
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    EXPECT_EQ(p.count(Kind::wall), 30u);
    // water: 100 sites, 30 under the frame. shifted: 10 x 8 sites; the 50
    // of its 5 rows below y = 0.1 each lie 0.3 dx (in x) from one of water's.
    std::size_t water = 0, shifted = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        if (p.kind[i] != Kind::fluid) continue;
        const double fx = p.x[i][0]/0.01 - 0.5;
        (std::abs(fx - std::round(fx)) < 1e-6 ? water : shifted) += 1;
    }
    EXPECT_EQ(water, 70u);
    EXPECT_EQ(shifted, 30u);  // its 3 rows above y = 0.1 (0.105, 0.115, 0.125)
    // No two particles closer than dx/2.
    PointGrid all(0.01);
    for (const Vector2& x : p.x) all.insert(x);
    for (const Vector2& x : p.x) ASSERT_GT(all.nearestDistanceExcludingSelf(x), 0.005) << x.transpose();
    EXPECT_TRUE(has(r.out, "30 sites left empty within dx/2 of earlier particles")) << r.out;
    EXPECT_TRUE(has(r.out, "50 sites left empty within dx/2 of earlier particles")) << r.out;
}

TEST(ParticleGen, damBreakColumnAgainstTheTankContinuesThePoolLattice)
{
    TempCase c("damBreak");
    c.writeScene(R"(
dx 5e-3;
tank { width 0.4; height 0.3; }
regions { column { kind fluid; shape box; min (0 0 0); max (0.1 0.2 0); } }
)", "");
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    const double dx = 5e-3;
    // Every site kept: one dx from the walls' inner layer is the clearance.
    ASSERT_EQ(p.count(Kind::fluid), 800u);
    EXPECT_EQ(p.count(Kind::wall), tankWallLattice(0.4, 0.3, dx, 3).size());
    const std::vector<Vector2> pool = poolLattice(0.1, 0.2, dx);
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        if (p.kind[i] != Kind::fluid) continue;
        ASSERT_NEAR((p.x[i] - pool[k++]).norm(), 0, 1e-15);
        ASSERT_DOUBLE_EQ(p.mass[i], 800*dx*dx);
    }
    EXPECT_FALSE(has(r.out, "left empty")) << r.out;
}

TEST(ParticleGen, regionFluidKeepsOutOfGearsAndCombinesWithThePool)
{
    TempCase c("regionGears");
    // A fluid box over the wheel and a wall plate in the pool.
    c.writeScene(genDict + R"(
regions
{
    baffle { kind wall;  shape box; min (0.6 0 0); max (0.612 0.099 0); }
    film   { kind fluid; shape box; min (0.15 0.15 0); max (0.45 0.21 0); }
}
)");
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    const std::vector<Gear> gears = gearsOf(c);
    // Fluid keeps dx from fluid and walls, 0.9 dx from gear particles, less
    // where it is packed against the gears (latticeSpacingAndClearanceHold).
    PointGrid others(1.5e-3), gearGrid(1.5e-3);
    for (std::size_t i = 0; i < p.size(); ++i) (p.kind[i] == Kind::gear ? gearGrid : others).insert(p.x[i]);
    std::size_t baffle = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        if (p.kind[i] == Kind::wall && p.x[i][0] > 0.6 && p.x[i][0] < 0.612 && p.x[i][1] > 0) ++baffle;
        if (p.kind[i] != Kind::fluid) continue;
        for (const Gear& g : gears) ASSERT_FALSE(g.outlineContains(p.x[i], 0)) << p.x[i].transpose();
        ASSERT_GT(others.nearestDistanceExcludingSelf(p.x[i]), 0.5*1.5e-3) << p.x[i].transpose();
        ASSERT_GT(gearGrid.nearestDistance(p.x[i]), 0.6*1.5e-3*(1 - 1e-9)) << p.x[i].transpose();
    }
    EXPECT_EQ(baffle, 8u*66);
    EXPECT_TRUE(has(r.out, "inside gears or within the clearance")) << r.out;
    EXPECT_TRUE(has(r.out, "region film (fluid)")) << r.out;
    EXPECT_TRUE(has(r.out, "of which pool")) << r.out;
}

// Resting region fluid is packed against a gear as the pool is, except
// where the region's free surface is within the kernel's reach: with no air
// laid beyond it (the pool has), packing would draw the oil out through it.
// (Until session 45 the region's own particles held every one of them
// where it was laid, and the log said they were packed.)
TEST(ParticleGen, regionFluidIsPackedAgainstAGearExceptNearItsFreeSurface)
{
    const double dx = 1.5e-3;
    for (const double half : {0.06, 0.0555})  // the box's half-width [m]
    {
        SCOPED_TRACE(half);
        TempCase c("regionPacking");
        for (const char* folder : {"system", "constant"})
        {
            fs::copy(fs::path(GEARSPH_PROJECT_DIR)/"tutorials/validation/steelGearOil"/folder, c.dir()/folder,
                     fs::copy_options::recursive);
        }
        const fs::path genDictFile = c.dir()/"system/particleGenDict";
        std::string text = slurp(genDictFile);
        for (const std::string corner : {"(-0.06 -0.06 0)", "(0.06 0.06 0)"})
        {
            ASSERT_NE(text.find(corner), std::string::npos) << text;
            const std::string sign = corner[1] == '-' ? "-" : "";
            text.replace(text.find(corner), corner.size(),
                         "(" + sign + str(half) + " " + sign + str(half) + " 0)");
        }
        write(genDictFile, text);
        const Result r = particleGen(c);
        ASSERT_EQ(r.code, 0) << r.err;
        const std::smatch m = [&] {
            std::smatch found;
            std::regex_search(r.out, found, std::regex(R"(packed in (\d+) iterations.*largest move ([0-9.e+-]+) dx)"));
            return found;
        }();
        ASSERT_EQ(m.size(), 3u) << r.out;
        EXPECT_GT(std::stoi(m[1]), 10) << r.out;
        const double largestMove = std::stod(m[2]);
        EXPECT_GT(largestMove, 0.3) << r.out;
        EXPECT_LT(largestMove, 2) << r.out;  // 6.18 dx drawn out through the surface
        const bool surfaceNear = half < 0.06;
        EXPECT_EQ(has(r.out, "not packed: their kernel's reach is not filled"), surfaceNear) << r.out;
        // Off the lattice (i + 1/2) dx from the box's corner: the packed.
        const ParticleSet p = readTimeFolder(c.dir()/"0");
        std::size_t moved = 0, movedNearSurface = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
        {
            if (p.kind[i] != Kind::fluid) continue;
            const Vector2 s = (p.x[i] + Vector2(half, half))/dx - Vector2(0.5, 0.5);
            const bool onLattice = (s - s.array().round().matrix()).norm() < 1e-6;
            moved += !onLattice;
            const double toSurface = half - std::max(std::abs(p.x[i][0]), std::abs(p.x[i][1]));
            movedNearSurface += !onLattice && toSurface < 2.4*dx;
        }
        EXPECT_GT(moved, 1000u);
        EXPECT_EQ(movedNearSurface, 0u);
    }
}

TEST(ParticleGen, validationTutorialsGiveTheirParticleCounts)
{
    struct Expect { const char* name; std::size_t fluid, wall; };
    for (const Expect& e : {Expect{"damBreak", 800, 0}, Expect{"poiseuille", 400, 160},
                            Expect{"couette", 400, 160}, Expect{"taylorGreen", 6400, 0}})
    {
        SCOPED_TRACE(e.name);
        TempCase c(std::string("tutorial-") + e.name);
        fs::copy(fs::path(GEARSPH_PROJECT_DIR)/"tutorials/validation"/e.name/"system", c.dir()/"system",
                 fs::copy_options::recursive);
        if (!fs::exists(c.dir()/"constant/oilProperties"))
        {
            write(c.dir()/"constant/oilProperties",
                  header("oilProperties") + "#includeEtc \"materials/gearOil\"\nT 293;\n");
        }
        const Result r = particleGen(c);
        ASSERT_EQ(r.code, 0) << r.err;
        const ParticleSet p = readTimeFolder(c.dir()/"0");
        EXPECT_EQ(p.count(Kind::fluid), e.fluid);
        if (e.wall > 0) EXPECT_EQ(p.count(Kind::wall), e.wall);
        else if (std::string(e.name) == "damBreak") EXPECT_GT(p.count(Kind::wall), 600u);
        else EXPECT_EQ(p.count(Kind::wall), 0u);
    }
}

TEST(ParticleGen, couetteUpperPlateMoves)
{
    TempCase c("couette");
    fs::copy(fs::path(GEARSPH_PROJECT_DIR)/"tutorials/validation/couette/system", c.dir()/"system",
             fs::copy_options::recursive);
    write(c.dir()/"constant/oilProperties",
          header("oilProperties") + "#includeEtc \"materials/gearOil\"\nT 293;\n");
    const Result r = particleGen(c);
    ASSERT_EQ(r.code, 0) << r.err;
    const ParticleSet p = readTimeFolder(c.dir()/"0");
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        const bool upper = p.kind[i] == Kind::wall && p.x[i][1] > 1e-3;
        ASSERT_EQ(p.v[i], upper ? Vector2(2.5e-5, 0) : Vector2(0, 0)) << p.x[i].transpose();
    }
}

// --------------------------------------------------- region input mistakes

TEST(ParticleGen, rejectsUnknownRegionKindShapeAndVelocityType)
{
    TempCase c("regionWords");
    writeRegionCase(c, replace(boxCase, "kind fluid;", "kind fliud;"));
    Result r = particleGen(c);
    expectRegionError(r, "water", "kind", "did you mean 'fluid'?");
    EXPECT_TRUE(has(r.err, "valid values: fluid, wall")) << r.err;

    writeRegionCase(c, replace(boxCase, "shape box;", "shape circle;"));
    r = particleGen(c);
    expectRegionError(r, "water", "shape", "invalid 'shape' value 'circle'");
    EXPECT_TRUE(has(r.err, "valid values: box, annulus")) << r.err;

    writeRegionCase(c, replace(boxCase, "max (0.1 0.2 0);",
                               "max (0.1 0.2 0); velocity { type vortex; U 1; L 1; }"));
    r = particleGen(c);
    expectRegionError(r, "water", "type", "invalid 'type' value 'vortex'");
    EXPECT_TRUE(has(r.err, "valid values: uniform, taylorGreen, rotation")) << r.err;

    writeRegionCase(c, replace(boxCase, "max (0.1 0.2 0);",
                               "max (0.1 0.2 0); pressure { type hydrostatic; }"), "c0 10;\n");
    r = particleGen(c);
    expectRegionError(r, "water", "type", "invalid 'type' value 'hydrostatic'");
    EXPECT_FALSE(fs::exists(c.dir()/"0"));
}

TEST(ParticleGen, rejectsABoxWhoseMaxIsNotAboveMin)
{
    TempCase c("regionMax");
    writeRegionCase(c, replace(boxCase, "max (0.1 0.2 0);", "max (0.1 -0.2 0);"));
    const Result r = particleGen(c);
    expectRegionError(r, "water", "max", "max is not above min in y");
    EXPECT_TRUE(has(r.err, "system/particleGenDict, line 12, column 53")) << r.err;
}

TEST(ParticleGen, rejectsABoxThatIsNotAWholeNumberOfDxNamingTheNearest)
{
    TempCase c("regionMultiple");
    writeRegionCase(c, replace(boxCase, "max (0.1 0.2 0);", "max (0.1 0.2035 0);"));
    Result r = particleGen(c);
    expectRegionError(r, "water", "max", "not a whole number of dx = 0.01 m");
    EXPECT_TRUE(has(r.err, "0.2035 m in y")) << r.err;
    EXPECT_TRUE(has(r.err, "nearest multiple is 20 dx = 0.2 m: max (0.1 0.2 0)")) << r.err;

    // Within 1e-9 relative it is a whole number.
    writeRegionCase(c, replace(boxCase, "max (0.1 0.2 0);", "max (0.1 0.20000000001 0);"));
    r = particleGen(c);
    EXPECT_EQ(r.code, 0) << r.err;

    writeRegionCase(c, R"(
dx 0.01;
regions { ring { kind wall; shape annulus; centre (0 0 0); innerRadius 0.1; outerRadius 0.125; } }
)");
    r = particleGen(c);
    expectRegionError(r, "ring", "outerRadius", "not a whole number of dx");
    EXPECT_TRUE(has(r.err, "outerRadius 0.12")) << r.err;
}

TEST(ParticleGen, rejectsNegativeRadiiAndAnInnerRadiusNotBelowTheOuter)
{
    TempCase c("regionRadii");
    const std::string annulus = R"(
dx 0.01;
regions { ring { kind wall; shape annulus; centre (0 0 0); innerRadius 0.1; outerRadius 0.2; } }
)";
    writeRegionCase(c, replace(annulus, "innerRadius 0.1;", "innerRadius -0.1;"));
    Result r = particleGen(c);
    expectRegionError(r, "ring", "innerRadius", "'innerRadius' must not be negative");

    writeRegionCase(c, replace(annulus, "outerRadius 0.2;", "outerRadius -0.2;"));
    r = particleGen(c);
    expectRegionError(r, "ring", "outerRadius", "'outerRadius' must not be negative");

    writeRegionCase(c, replace(annulus, "outerRadius 0.2;", "outerRadius 0.1;"));
    r = particleGen(c);
    expectRegionError(r, "ring", "outerRadius", "outerRadius 0.1 m is not above innerRadius 0.1 m");
}

TEST(ParticleGen, rejectsARegionLeftWithoutParticles)
{
    TempCase c("regionEmpty");
    // Under an earlier box on the same lattice.
    writeRegionCase(c, replace(boxCase, "}\n}", "}\n    again { kind wall; shape box; min (0 0.1 0); max (0.05 0.2 0); }\n}"));
    Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/particleGenDict, line 13")) << r.err;
    EXPECT_TRUE(has(r.err, "region 'again' holds no particle: of its 50 lattice sites, 50 lie within dx/2"))
        << r.err;

    // Smaller than dx.
    writeRegionCase(c, replace(boxCase, "max (0.1 0.2 0);", "max (0.004 0.2 0);"));
    r = particleGen(c);
    expectRegionError(r, "water", "max", "the box holds no particle");
}

TEST(ParticleGen, rejectsARegionPressureWithoutC0InSphDict)
{
    TempCase c("regionC0");
    const std::string withPressure = replace(boxCase, "max (0.1 0.2 0);",
                                             "max (0.1 0.2 0); pressure { type taylorGreen; U 1; L 1; }");
    writeRegionCase(c, withPressure, "hOverDx 1.2;\nc0Factor 10;\n");
    Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/sphDict")) << r.err;
    EXPECT_TRUE(has(r.err, "has no 'c0'")) << r.err;
    EXPECT_TRUE(has(r.err, "region 'water'")) << r.err;

    fs::remove(c.dir()/"system/sphDict");
    c.writeScene(withPressure, "");
    fs::remove(c.dir()/"system/sphDict");
    r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "there is no system/sphDict")) << r.err;
    EXPECT_TRUE(has(r.err, "system/particleGenDict, line 12, column 66")) << r.err;

    // Walls take no pressure.
    writeRegionCase(c, replace(withPressure, "kind fluid;", "kind wall;"), "c0 10;\n");
    r = particleGen(c);
    expectRegionError(r, "water", "pressure", "a wall region takes no pressure");
}

TEST(ParticleGen, rejectsUnknownKeywordsInRegions)
{
    TempCase c("regionUnknown");
    writeRegionCase(c, replace(boxCase, "max (0.1 0.2 0);", "max (0.1 0.2 0); centre (0 0 0);"));
    Result r = particleGen(c);
    expectRegionError(r, "water", "centre", "unknown keyword 'centre' in regions/water");

    writeRegionCase(c, replace(boxCase, "max (0.1 0.2 0);",
                               "max (0.1 0.2 0); velocity { type rotation; centre (0 0 0); omega 1; U 1; }"));
    r = particleGen(c);
    expectRegionError(r, "water", "U", "unknown keyword 'U' in regions/water/velocity");

    writeRegionCase(c, replace(boxCase, "water {", "water 1;\n    other {"));
    r = particleGen(c);
    expectRegionError(r, "water", "water", "must be a sub-dictionary");

    writeRegionCase(c, "dx 0.01;\nregions { }\n");
    r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "'regions' holds no region")) << r.err;
}

TEST(ParticleGen, rejectsAPoolWithoutATankAndACaseWithNeitherTankNorRegions)
{
    TempCase c("noTank");
    writeRegionCase(c, boxCase + "pool { depth 0.1; }\n");
    Result r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "system/particleGenDict, line")) << r.err;
    EXPECT_TRUE(has(r.err, "a pool needs the tank")) << r.err;

    writeRegionCase(c, "dx 0.01;\n");
    r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "neither 'tank' nor 'regions'")) << r.err;

    // A misspelt 'regions' is named as such.
    writeRegionCase(c, replace(boxCase, "regions", "region"));
    r = particleGen(c);
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(has(r.err, "did you mean 'regions'?")) << r.err;
}
