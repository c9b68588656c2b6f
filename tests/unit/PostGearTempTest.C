// postGearTemp on a small case made here: the mass-weighted mean, min and
// max temperature of each gear and of the oil against an independent sum,
// the time selection, -gear, the plot, and every error leaving no output.

#include "dictionary/Dictionary.H"
#include "geometry/GearTrain.H"
#include "particles/FieldIO.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

// The paper's pair: wheel body 0, pinion body 1.
const std::string gearDict = R"(FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      gearDict;
}
)" + test::paperGears;

const std::string controlDict = R"(FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      controlDict;
}

application     gearSPHFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         0.1;
deltaT          1e-5;
writeControl    adjustableRunTime;
writeInterval   0.05;
writeFormat     binary;
)";

using test::readFile;
using test::writeFile;

// Fluid, wall and gear particles (bodies 0 and 1) with masses and
// temperatures that differ by particle and by time (seed).
ParticleSet someParticles(unsigned seed)
{
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> temperature(300, 380), mass(0.5e-3, 2.5e-3),
        place(0, 0.5);
    ParticleSet s;
    for (int i = 0; i < 300; ++i)
    {
        const Kind kind = Kind(i % 3);
        const std::int32_t body = kind == Kind::gear ? (i/3) % 2 : -1;
        // Walls far hotter, so that counting them would show.
        const double T = kind == Kind::wall ? 1000 + temperature(random) : temperature(random);
        s.add({place(random), place(random)}, {0, 0}, 1000, T, mass(random), kind, body);
    }
    return s;
}

struct Stats
{
    double mean, min, max;
};

// The expected statistics, summed here independently of the library.
Stats expected(const ParticleSet& s, Kind kind, int body)
{
    double m = 0, mT = 0, lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < s.size(); ++i)
    {
        if (s.kind[i] == kind && (kind != Kind::gear || s.body[i] == body))
        {
            m += s.mass[i];
            mT += s.mass[i]*s.T[i];
            lo = std::min(lo, s.T[i]);
            hi = std::max(hi, s.T[i]);
        }
    }
    return {mT/m, lo, hi};
}

struct Dat
{
    std::vector<std::string> header;  // the '#' lines
    std::vector<std::vector<double>> rows;
};

Dat readDat(const fs::path& file)
{
    Dat dat;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);)
    {
        if (line.rfind("#", 0) == 0)
        {
            dat.header.push_back(line);
            continue;
        }
        std::vector<double> row;
        std::istringstream fields(line);
        for (std::string field; std::getline(fields, field, '\t');)
        {
            row.push_back(std::stod(field));
        }
        dat.rows.push_back(row);
    }
    return dat;
}

std::vector<std::string> splitTabs(const std::string& line)
{
    std::vector<std::string> fields;
    std::istringstream in(line);
    for (std::string field; std::getline(in, field, '\t');)
    {
        fields.push_back(field);
    }
    return fields;
}

bool haveGnuplot()
{
    return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

struct Result
{
    int exitCode;
    std::string output;  // stdout and stderr
};

class PostGearTemp : public ::testing::Test
{
protected:
    fs::path root, dir;
    std::vector<std::pair<std::string, ParticleSet>> times;

    void SetUp() override
    {
        root = test::uniqueTempPath("PostGearTempTest");
        dir = root/"case";
        writeFile(dir/"system"/"gearDict", gearDict);
        writeFile(dir/"system"/"controlDict", controlDict);
        unsigned seed = 1;
        for (const char* name : {"0", "0.05", "0.1"})
        {
            writeTime(name, someParticles(seed++));
        }
    }
    void TearDown() override { fs::remove_all(root); }

    void writeTime(const std::string& name, const ParticleSet& particles)
    {
        TimeState state;
        state.value = std::stod(name);
        writeTimeFolder(dir, name, particles, state, WriteOptions{}, true);
        times.emplace_back(name, particles);
    }

    Result run(const std::string& arguments) const
    {
        const fs::path binary = fs::path(GEARSPH_BIN_DIR)/"postGearTemp";
        EXPECT_TRUE(fs::exists(binary)) << binary << " is missing: ./Allwmake postGearTemp";
        const fs::path log = root/"log.postGearTemp";
        const std::string command = "'" + binary.string() + "' -case '" + dir.string() + "' "
                                    + arguments + " > '" + log.string() + "' 2>&1";
        return {test::runShell(command), readFile(log)};
    }

    fs::path output(const std::string& firstTime) const
    {
        return dir/"postProcessing"/"postGearTemp"/firstTime;
    }

    // An error: exit code not 0, the report names what, nothing written.
    void expectFailure(const std::string& arguments, const std::vector<std::string>& texts) const
    {
        const Result result = run(arguments);
        EXPECT_NE(result.exitCode, 0) << result.output;
        EXPECT_NE(result.output.find("FATAL ERROR"), std::string::npos) << result.output;
        for (const std::string& text : texts)
        {
            EXPECT_NE(result.output.find(text), std::string::npos)
                << "expected '" << text << "' in:\n" << result.output;
        }
        EXPECT_FALSE(fs::exists(dir/"postProcessing"/"postGearTemp"))
            << "partial output left after an error";
    }

    // Every row of dat against the time it names: Time, wheel, pinion, oil
    // (or only the bodies given).
    void expectRows(const Dat& dat, const std::vector<std::string>& names,
                    const std::vector<int>& bodies = {0, 1}) const
    {
        ASSERT_EQ(dat.rows.size(), names.size());
        for (std::size_t r = 0; r < names.size(); ++r)
        {
            const ParticleSet* particles = nullptr;
            for (const auto& [name, set] : times)
            {
                if (name == names[r]) particles = &set;
            }
            ASSERT_NE(particles, nullptr);
            const std::vector<double>& row = dat.rows[r];
            ASSERT_EQ(row.size(), 1 + 3*(bodies.size() + 1));
            EXPECT_DOUBLE_EQ(row[0], std::stod(names[r]));
            std::vector<Stats> want;
            for (int body : bodies) want.push_back(expected(*particles, Kind::gear, body));
            want.push_back(expected(*particles, Kind::fluid, -1));
            for (std::size_t k = 0; k < want.size(); ++k)
            {
                const double* got = &row[1 + 3*k];
                EXPECT_NEAR(got[0], want[k].mean, 1e-9*want[k].mean) << "time " << names[r];
                EXPECT_NEAR(got[1], want[k].min, 1e-9*want[k].min) << "time " << names[r];
                EXPECT_NEAR(got[2], want[k].max, 1e-9*want[k].max) << "time " << names[r];
            }
        }
    }
};

TEST_F(PostGearTemp, writesMassWeightedMeanMinMaxOfEachGearAndTheOilAtEveryTime)
{
    const Result result = run("");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const fs::path file = output("0")/"gearTemperature.dat";
    ASSERT_TRUE(fs::exists(file)) << result.output;
    expectRows(readDat(file), {"0", "0.05", "0.1"});
    EXPECT_NE(result.output.find(file.string()), std::string::npos) << result.output;
}

TEST_F(PostGearTemp, headerNamesColumnsByGearWithUnits)
{
    ASSERT_EQ(run("").exitCode, 0);
    const Dat dat = readDat(output("0")/"gearTemperature.dat");
    ASSERT_FALSE(dat.header.empty());
    const std::vector<std::string> columns = splitTabs(dat.header.back());
    const std::vector<std::string> want{
        "# Time [s]", "wheel:mean [K]", "wheel:min [K]", "wheel:max [K]",
        "pinion:mean [K]", "pinion:min [K]", "pinion:max [K]",
        "oil:mean [K]", "oil:min [K]", "oil:max [K]"};
    EXPECT_EQ(columns, want);
}

TEST_F(PostGearTemp, printsATableOfTheMeans)
{
    const Result result = run("");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    for (const char* text : {"wheel [K]", "pinion [K]", "oil [K]"})
    {
        EXPECT_NE(result.output.find(text), std::string::npos) << result.output;
    }
    std::ostringstream mean;
    mean << std::setprecision(7) << expected(times[2].second, Kind::gear, 1).mean;
    EXPECT_NE(result.output.find(mean.str()), std::string::npos) << result.output;
}

TEST_F(PostGearTemp, latestTimeWritesOnlyTheLatestTime)
{
    const Result result = run("-latestTime");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expectRows(readDat(output("0.1")/"gearTemperature.dat"), {"0.1"});
    EXPECT_FALSE(fs::exists(output("0")));
    // Not "Teeth cooled since 0.1 at 0.1: 0 of ...".
    EXPECT_NE(result.output.find("Teeth cooled: one time selected (0.1), and a change needs two (select more "
                                 "with -time, or give no time option for all)"), std::string::npos) << result.output;

    // With -time, the latest besides (OpenFOAM's timeSelector).
    const Result both = run("-time 0 -latestTime");
    ASSERT_EQ(both.exitCode, 0) << both.output;
    expectRows(readDat(output("0")/"gearTemperature.dat"), {"0", "0.1"});
}

TEST_F(PostGearTemp, timeRangesSelectTimesAndNameTheFolderByTheFirst)
{
    Result result = run("-time 0:0.05");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expectRows(readDat(output("0")/"gearTemperature.dat"), {"0", "0.05"});

    result = run("-time '0.05,0.1'");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expectRows(readDat(output("0.05")/"gearTemperature.dat"), {"0.05", "0.1"});

    result = run("-time 0.07:");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expectRows(readDat(output("0.1")/"gearTemperature.dat"), {"0.1"});
}

TEST_F(PostGearTemp, noZeroLeavesOutTimeZero)
{
    const Result result = run("-noZero");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expectRows(readDat(output("0.05")/"gearTemperature.dat"), {"0.05", "0.1"});
}

// In a folder of its own: over all gears' table it broke a script reading
// that table's columns by position.
TEST_F(PostGearTemp, gearOptionRestrictsToOneGearInAFolderOfItsOwn)
{
    ASSERT_EQ(run("").exitCode, 0);
    const std::string all = readFile(output("0")/"gearTemperature.dat");
    const Result result = run("-gear pinion");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const fs::path pinion = dir/"postProcessing"/"postGearTemp_pinion"/"0";
    EXPECT_NE(result.output.find("Wrote " + (pinion/"gearTemperature.dat").string()), std::string::npos)
        << result.output;
    const Dat dat = readDat(pinion/"gearTemperature.dat");
    expectRows(dat, {"0", "0.05", "0.1"}, {1});
    EXPECT_EQ(dat.header.back().find("wheel"), std::string::npos) << dat.header.back();
    EXPECT_EQ(readFile(output("0")/"gearTemperature.dat"), all) << "all gears' table left as it was";
}

TEST_F(PostGearTemp, rerunReplacesTheFileAndLeavesNoTemporaryFiles)
{
    ASSERT_EQ(run("").exitCode, 0);
    const Result result = run("");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(output("0")))
    {
        files.push_back(entry.path().filename().string());
    }
    std::sort(files.begin(), files.end());
    std::vector<std::string> want{"gearTemperature.dat", "gearTemperature.gp"};
    if (haveGnuplot()) want.push_back("gearTemperature.png");
    want.insert(want.end(), {"toothTemperature.dat", "toothTemperature.gp"});
    if (haveGnuplot()) want.push_back("toothTemperature.png");
    EXPECT_EQ(files, want);
    expectRows(readDat(output("0")/"gearTemperature.dat"), {"0", "0.05", "0.1"});
}

// The gears turned to time t with, per tooth k, two particles of masses 1
// and 3 midway up the tooth, 0.4 of a pitch behind and ahead of its centre
// line (still nearest it), at 333 K less drop(body, k), and one in the rim
// below that cools by 5 K, which the tooth table leaves out; each with its
// reference position where it was laid, at t = 0 (the run's angle, which
// a restart's angleOffset adds to, is not in it).
template<class Drop>
ParticleSet turnedGears(const std::vector<Gear>& gears, double t, Drop drop)
{
    ParticleSet s;
    for (const Gear& gear : gears)
    {
        const int teeth = gear.shape.teeth();
        const double pitch = 2*pi/teeth;
        const double r = 0.5*(gear.shape.rootRadius() + gear.shape.tipRadius());
        for (int k = 0; k < teeth; ++k)
        {
            const double T = 333 - drop(gear.body, k);
            for (const auto& [offset, mass, dT] : {std::tuple{-0.4, 1.0, 0.3}, std::tuple{0.4, 3.0, -0.1}})
            {
                const double a = (k + offset)*pitch;
                const Vector2 p(r*std::cos(a), r*std::sin(a));
                s.add(gear.toWorld(p, t), {0, 0}, 7850, T + dT, mass, Kind::gear, gear.body);
                s.x0.back() = gear.centre + rotated(p, gear.phase);
            }
            const double rim = 0.8*gear.shape.rootRadius();
            const Vector2 p(rim*std::cos(k*pitch), rim*std::sin(k*pitch));
            s.add(gear.toWorld(p, t), {0, 0}, 7850, t > 0 ? 328.0 : 333.0, 2.0, Kind::gear, gear.body);
            s.x0.back() = gear.centre + rotated(p, gear.phase);
        }
    }
    s.add({0.05, 0.05}, {0, 0}, 800, 293, 1e-3, Kind::fluid, -1);
    return s;
}

TEST_F(PostGearTemp, writesEachToothsTemperatureAndTheTeethTheOilCooled)
{
    for (const char* name : {"0", "0.05", "0.1"}) fs::remove_all(dir/name);
    times.clear();
    const std::vector<Gear> gears = readGears(Dictionary::parse(gearDict, "gearDict"));
    // The wheel: teeth 0-29 cooled by 0.02 K, tooth 7 by 0.03, tooth 30 by
    // 0.001 (under a tenth of 0.03); the pinion: teeth 0-33 by 0.01 K.
    auto drop = [](int body, int k)
    {
        if (body == 1) return k < 34 ? 0.01 : 0.0;
        return k == 7 ? 0.03 : k < 30 ? 0.02 : k == 30 ? 0.001 : 0.0;
    };
    writeTime("0", turnedGears(gears, 0, [](int, int) { return 0.0; }));
    // Turned on by a restart that changed their speeds: an angle gearDict's
    // speeds alone do not give (0.37 rad: 3.5 of the wheel's pitches, 2.65 of
    // the pinion's, so that each particle would land half a pitch off).
    std::vector<Gear> restarted = gears;
    for (Gear& gear : restarted) gear.angleOffset = 0.37;
    writeTime("0.1", turnedGears(restarted, 0.1, drop));
    const Result result = run("");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const std::string summary = "Teeth cooled since 0 at 0.1 (a drop of more than 0.1 of the most-cooled "
                                "tooth's): wheel 30 of 60 teeth (50 %; tooth 7 the most, by 0.03 K), "
                                "pinion 34 of 45 teeth (76 %; tooth 0 the most, by 0.01 K)";
    EXPECT_NE(result.output.find(summary), std::string::npos) << result.output;
    Dat dat = readDat(output("0")/"toothTemperature.dat");
    EXPECT_NE(dat.header[1].find(summary), std::string::npos) << dat.header[1];
    // Blank lines part the times and the gears (gnuplot's blocks).
    dat.rows.erase(std::remove_if(dat.rows.begin(), dat.rows.end(),
                                  [](const std::vector<double>& r) { return r.empty(); }),
                   dat.rows.end());
    ASSERT_EQ(dat.rows.size(), 2u*(60 + 45));
    std::size_t row = 0;
    for (const Gear& gear : gears)
    {
        for (double t : {0.0, 0.1})
        {
            for (int k = 0; k < gear.shape.teeth(); ++k, ++row)
            {
                const std::vector<double>& r = dat.rows[row];
                ASSERT_EQ(r.size(), 5u);
                const double change = t > 0 ? -drop(gear.body, k) : 0.0;
                EXPECT_DOUBLE_EQ(r[0], t);
                EXPECT_EQ(r[1], k);
                // The tooth's centre line at t = 0 from +x: the pinion's phase
                // (meshWith) turns its tooth 0 off +x.
                const double angle = std::fmod(gear.phase*180/pi + 360.0*k/gear.shape.teeth() + 720, 360);
                EXPECT_NEAR(r[2], angle, 1e-9) << gear.name << " tooth " << k;
                // (1 (T + 0.3) + 3 (T - 0.1))/4 = T
                EXPECT_NEAR(r[3], 333 + change, 1e-9) << gear.name << " tooth " << k << " at " << t;
                EXPECT_NEAR(r[4], change, 1e-9) << gear.name << " tooth " << k << " at " << t;
            }
        }
    }
    if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not installed: no PNG to check";
    const fs::path png = output("0")/"toothTemperature.png";
    ASSERT_TRUE(fs::exists(png)) << result.output;
    EXPECT_EQ(readFile(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

// A drop of round-off (a few 1e-13 K at 333 K: the oil has not reached
// the gear) cools no tooth; helper-62 saw "wheel 20 of 60 teeth (33 %;
// tooth 0 the most, by 1.705e-13 K)" in the quick jet at 0.15 s.
TEST_F(PostGearTemp, aDropOfRoundOffCoolsNoTooth)
{
    for (const char* name : {"0", "0.05", "0.1"}) fs::remove_all(dir/name);
    times.clear();
    const std::vector<Gear> gears = readGears(Dictionary::parse(gearDict, "gearDict"));
    writeTime("0", turnedGears(gears, 0, [](int, int) { return 0.0; }));
    writeTime("0.1", turnedGears(gears, 0.1, [](int body, int k) { return body == 0 && k < 20 ? 3e-13 : 0.0; }));
    const Result result = run("");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("tooth's): wheel 0 of 60 teeth (0 %), pinion 0 of 45 teeth (0 %)"),
              std::string::npos) << result.output;
}

// A cylinder has no teeth: 36 sectors of 10 degrees over its outer tenth.
TEST_F(PostGearTemp, splitsACylinderIntoSectorsOfItsOuterTenth)
{
    for (const char* name : {"0", "0.05", "0.1"}) fs::remove_all(dir/name);
    const std::string roller = "FoamFile { version 2.0; format ascii; class dictionary; object gearDict; }\n"
        "gears { roller { radius 0.05; centre (0.1 0.1 0); speed 100; sense clockwise; temperature 333; } }\n";
    writeFile(dir/"system"/"gearDict", roller);
    const Gear gear = readGears(Dictionary::parse(roller, "gearDict")).front();
    auto particles = [&](double t, double dropAtSector3)
    {
        ParticleSet s;
        for (int k = 0; k < 36; ++k)
        {
            const double a = k*pi/18;
            for (const double r : {0.048, 0.03})  // in the outer tenth, and not
            {
                const Vector2 p(r*std::cos(a), r*std::sin(a));
                s.add(gear.toWorld(p, t), {0, 0}, 7850,
                      333 - (k == 3 && r > 0.045 ? dropAtSector3 : 0.0) - (r < 0.045 ? t : 0.0),
                      1.0, Kind::gear, 0);
                s.x0.back() = gear.toWorld(p, 0);  // where it was laid
            }
        }
        s.add({0.2, 0.2}, {0, 0}, 800, 293, 1e-3, Kind::fluid, -1);
        return s;
    };
    writeTime("0", particles(0, 0));
    writeTime("0.1", particles(0.1, 0.5));
    const Result result = run("");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("roller 1 of 36 sectors (3 %; sector 3 the most, by 0.5 K)"), std::string::npos)
        << result.output;
    Dat dat = readDat(output("0")/"toothTemperature.dat");
    dat.rows.erase(std::remove_if(dat.rows.begin(), dat.rows.end(),
                                  [](const std::vector<double>& r) { return r.empty(); }),
                   dat.rows.end());
    ASSERT_EQ(dat.rows.size(), 2u*36);
    EXPECT_NEAR(dat.rows[36 + 3][2], 30, 1e-9);
    EXPECT_NEAR(dat.rows[36 + 3][4], -0.5, 1e-9);
    EXPECT_NEAR(dat.rows[36 + 4][4], 0, 1e-9);
}

TEST_F(PostGearTemp, plotsTheMeansWithGnuplotWhenInstalled)
{
    const Result result = run("");
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const std::string script = readFile(output("0")/"gearTemperature.gp");
    for (const char* text : {"Time [s]", "Gear temperature [K]", "Oil temperature [K]", "'wheel (gear)'",
                             "'pinion (gear)'", "'oil'", "gearTemperature.dat"})
    {
        EXPECT_NE(script.find(text), std::string::npos) << text << " not in:\n" << script;
    }
    if (!haveGnuplot())
    {
        GTEST_SKIP() << "gnuplot is not installed: no PNG to check";
    }
    const fs::path png = output("0")/"gearTemperature.png";
    ASSERT_TRUE(fs::exists(png)) << result.output;
    EXPECT_EQ(readFile(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_NE(result.output.find(png.string()), std::string::npos) << result.output;
}

TEST_F(PostGearTemp, failsWithoutTimeFolders)
{
    for (const auto& [name, set] : times) fs::remove_all(dir/name);
    expectFailure("", {"no time folders"});
}

TEST_F(PostGearTemp, failsWithoutGearDict)
{
    fs::remove(dir/"system"/"gearDict");
    expectFailure("", {"no gears", "system/gearDict"});
}

TEST_F(PostGearTemp, failsOnATimeFolderWithoutTemperature)
{
    fs::remove(dir/"0.05"/"T");
    expectFailure("", {"cannot read time 0.05", "missing field file", "0.05/T"});
}

TEST_F(PostGearTemp, failsOnABodyIdWithoutAGear)
{
    ParticleSet particles = someParticles(7);
    particles.body[2] = 2;  // a gear particle
    writeTime("0.05", particles);
    expectFailure("", {"particle body id 2 in 0.05/bodyId has no gear in system/gearDict"
                       " (gears: wheel, pinion)"});
}

TEST_F(PostGearTemp, failsOnAnUnknownGearWithTheNearestName)
{
    expectFailure("-gear pinoin", {"-gear 'pinoin'", "did you mean 'pinion'?", "wheel, pinion"});
}

TEST_F(PostGearTemp, failsWhenTheTimeRangeSelectsNothing)
{
    expectFailure("-time 5:6", {});
}

}  // namespace
