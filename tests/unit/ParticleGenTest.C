// particleGen: the lattices of tank, pool, gears and jet (library), and the
// utility itself run on temporary cases: the paper's scenes, the spacing and
// separation of kinds, and every input mistake it must name.

#include "geometry/GearTrain.H"
#include "geometry/Jet.H"
#include "geometry/Lattice.H"
#include "geometry/PointGrid.H"
#include "particles/FieldIO.H"
#include "particles/ParticleSet.H"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <unistd.h>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

constexpr double pi = 3.14159265358979323846;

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

// A case folder of its own for each test, removed afterwards.
class TempCase
{
public:
    explicit TempCase(const std::string& name)
        : dir_(fs::temp_directory_path()
               /("gearSPH-ParticleGenTest-" + std::to_string(::getpid()))/name)
    {
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    ~TempCase()
    {
        std::error_code ec;
        fs::remove_all(dir_, ec);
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
    fs::path dir_;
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

TEST(ParticleGen, gearLatticeHasSpacingDxInsideTheSolid)
{
    InvoluteGearParameters p;
    p.teeth = 45;
    p.module = 4e-3;
    p.pressureAngle = 20*pi/180;
    Gear g{"pinion", 1, InvoluteGear(p)};
    g.centre = Vector2(0.49, 0.14);
    g.phase = 0.3;
    g.boreRadius = 0.025;
    const double dx = 1.5e-3;
    const std::vector<Vector2> points = gearLattice(g, dx);
    PointGrid grid(2*dx);
    grid.insert(points);
    double area = 0;
    const std::vector<Vector2>& o = g.shape.outline();
    for (std::size_t i = 0, j = o.size() - 1; i < o.size(); j = i++)
    {
        area += 0.5*(o[j][0]*o[i][1] - o[i][0]*o[j][1]);
    }
    area -= pi*g.boreRadius*g.boreRadius;
    EXPECT_NEAR(points.size()*dx*dx/area, 1.0, 0.01);
    for (const Vector2& x : points)
    {
        ASSERT_TRUE(inSolid(g, x)) << x.transpose();
        // Its lattice neighbour one dx away (rotated by the phase) exists
        // or lies outside the solid; none is closer.
        ASSERT_GT(grid.nearestDistanceExcludingSelf(x), 0.999*dx);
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
    // Fluid keeps dx from everything; a solid body keeps dx within itself.
    std::map<int, PointGrid> byBody;  // -1: walls and fluid together
    PointGrid all(dx);
    for (std::size_t i = 0; i < p.size(); ++i) all.insert(p.x[i]);
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        if (p.kind[i] != Kind::fluid) continue;
        ASSERT_GT(all.nearestDistanceExcludingSelf(p.x[i]), dx*(1 - 1e-9)) << p.x[i].transpose();
    }
    for (int body : {0, 1})
    {
        PointGrid grid(dx);
        for (std::size_t i = 0; i < p.size(); ++i) if (p.body[i] == body) grid.insert(p.x[i]);
        for (std::size_t i = 0; i < p.size(); ++i)
        {
            if (p.body[i] != body) continue;
            ASSERT_NEAR(grid.nearestDistanceExcludingSelf(p.x[i]), dx, 1e-9) << p.x[i].transpose();
        }
    }
    // Masses, densities, temperatures and motion at t = 0.
    const std::vector<Gear> gears = gearsOf(c);
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        ASSERT_EQ(p.x0[i], p.x[i]);
        if (p.kind[i] == Kind::gear)
        {
            const Gear& g = gears[p.body[i]];
            ASSERT_DOUBLE_EQ(p.rho[i], 7850);
            ASSERT_DOUBLE_EQ(p.mass[i], 7850*dx*dx);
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
                             "centre distance 210 mm", "3 wall layers"})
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
