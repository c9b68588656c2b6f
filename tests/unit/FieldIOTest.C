#include "particles/FieldIO.H"
#include "case/TimeDirectory.H"
#include "dictionary/FatalError.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <sys/resource.h>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

// A fresh empty folder per test, removed at the end.
struct TempCase : test::TempDir
{
    TempCase() : TempDir("FieldIOTest") {}
};

// Doubles of every kind a run makes: random mantissas over many decades,
// negative, zero and -0, so that a round trip that is not exact shows
// (density, temperature and mass positive, as a reader requires).
ParticleSet someParticles(std::size_t n, unsigned seed = 1)
{
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(-1, 1);
    std::uniform_int_distribution<int> decade(-12, 8);
    auto number = [&] { return unit(random)*std::pow(10.0, decade(random)); };
    auto positive = [&] { return std::abs(number()) + std::numeric_limits<double>::denorm_min(); };
    ParticleSet s;
    for (std::size_t i = 0; i < n; ++i)
    {
        s.add({number(), number()}, {number(), number()}, positive(), positive(),
              positive(), Kind(i % 3), i % 3 == 2 ? std::int32_t(i % 5) : -1);
        s.p.back() = number();
        s.x0.back() = {number(), number()};
    }
    if (n > 2)
    {
        s.p[0] = 0.0;
        s.p[1] = -0.0;
        s.rho[2] = 1.0/3.0;
    }
    return s;
}

TimeState someState()
{
    TimeState state;
    state.value = 0.1 + 0.2;
    state.index = 123456;
    state.deltaT = 1.0/3.0*1e-5;
    state.deltaT0 = 2.0/7.0*1e-5;
    state.extra["jet.inserted"] = 4711;
    state.extra["removed"] = 0.1;
    state.extra["heat"] = -1.0/9.0;
    return state;
}

template<class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b)
{
    return a.size() == b.size()
        && (a.empty() || std::memcmp(a.data(), b.data(), a.size()*sizeof(T)) == 0);
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSameBits(const ParticleSet& a, const ParticleSet& b)
{
    EXPECT_TRUE(sameBits(a.x, b.x));
    EXPECT_TRUE(sameBits(a.v, b.v));
    EXPECT_TRUE(sameBits(a.rho, b.rho));
    EXPECT_TRUE(sameBits(a.p, b.p));
    EXPECT_TRUE(sameBits(a.T, b.T));
    EXPECT_TRUE(sameBits(a.mass, b.mass));
    EXPECT_TRUE(sameBits(a.kind, b.kind));
    EXPECT_TRUE(sameBits(a.body, b.body));
    EXPECT_TRUE(sameBits(a.x0, b.x0));
}

void expectSameBits(const TimeState& a, const TimeState& b)
{
    EXPECT_TRUE(sameBits(a.value, b.value));
    EXPECT_EQ(a.index, b.index);
    EXPECT_TRUE(sameBits(a.deltaT, b.deltaT));
    EXPECT_TRUE(sameBits(a.deltaT0, b.deltaT0));
    ASSERT_EQ(a.extra.size(), b.extra.size());
    for (const auto& [key, value] : a.extra)
    {
        ASSERT_TRUE(b.extra.count(key)) << key;
        EXPECT_TRUE(sameBits(value, b.extra.at(key))) << key;
    }
}

std::string readError(const fs::path& timeDir)
{
    try
    {
        TimeState state;
        readTimeFolder(timeDir, &state);
    }
    catch (const FatalError& e)
    {
        return e.report();
    }
    return "";
}

using test::readFile;
using test::writeFile;

const WriteOptions ascii17{WriteFormat::ascii, 17};
const WriteOptions binary{WriteFormat::binary, 6};

}  // namespace

TEST(FieldIO, roundTripsAsciiAtPrecision17BitForBit)
{
    TempCase c;
    const ParticleSet written = someParticles(1000);
    writeTimeFolder(c.dir, "0.3", written, someState(), ascii17);
    TimeState state;
    const ParticleSet read = readTimeFolder(c.dir/"0.3", &state);
    expectSameBits(written, read);
    expectSameBits(someState(), state);
}

TEST(FieldIO, roundTripsBinaryBitForBit)
{
    TempCase c;
    const ParticleSet written = someParticles(1000);
    writeTimeFolder(c.dir, "0.3", written, someState(), binary);
    TimeState state;
    const ParticleSet read = readTimeFolder(c.dir/"0.3", &state);
    expectSameBits(written, read);
    expectSameBits(someState(), state);
}

TEST(FieldIO, roundTripsAnEmptySet)
{
    TempCase c;
    for (const WriteOptions& options : {ascii17, binary})
    {
        writeTimeFolder(c.dir, "0", ParticleSet{}, TimeState{}, options, true);
        EXPECT_EQ(readTimeFolder(c.dir/"0").size(), 0u);
    }
}

TEST(FieldIO, writesAsciiAtTheWritePrecision)
{
    TempCase c;
    ParticleSet s = someParticles(3);
    s.rho = {1000.123456789, 1.0/3.0, 2e-7};
    writeTimeFolder(c.dir, "0", s, TimeState{}, {WriteFormat::ascii, 6});
    EXPECT_EQ(readTimeFolder(c.dir/"0").rho, (std::vector<double>{1000.12, 0.333333, 2e-7}));
}

TEST(FieldIO, writesGenuineOpenFOAMFieldFiles)
{
    TempCase c;
    ParticleSet s;
    s.add({0.5, -0.25}, {1, 2}, 900, 300, 1e-3, Kind::gear, 1);
    writeTimeFolder(c.dir, "0.1", s, TimeState{}, {WriteFormat::ascii, 6});
    const std::string U = readFile(c.dir/"0.1"/"U");
    EXPECT_NE(U.find("FoamFile"), std::string::npos);
    EXPECT_NE(U.find("class       vectorField;"), std::string::npos) << U;
    EXPECT_NE(U.find("format      ascii;"), std::string::npos) << U;
    EXPECT_NE(U.find("arch        \"LSB;label=32;scalar=64\";"), std::string::npos) << U;
    EXPECT_NE(U.find("location    \"0.1\";"), std::string::npos) << U;
    EXPECT_NE(U.find("object      U;"), std::string::npos) << U;
    EXPECT_NE(U.find("\n1\n(\n(1 2 0)\n)\n"), std::string::npos) << U;
    EXPECT_NE(readFile(c.dir/"0.1"/"positions").find("\n(0.5 -0.25 0)\n"), std::string::npos);
    EXPECT_NE(readFile(c.dir/"0.1"/"kind").find("class       labelField;"), std::string::npos);
    EXPECT_NE(readFile(c.dir/"0.1"/"kind").find("\n1\n(\n2\n)\n"), std::string::npos);
    EXPECT_NE(readFile(c.dir/"0.1"/"rho").find("class       scalarField;"), std::string::npos);
    const std::string time = readFile(c.dir/"0.1"/"uniform"/"time");
    EXPECT_NE(time.find("name            \"0.1\";"), std::string::npos) << time;
}

TEST(FieldIO, writesBinaryAsOpenFOAMRawLists)
{
    TempCase c;
    ParticleSet s;
    s.add({0.5, -0.25}, {1, 2}, 900, 300, 1e-3, Kind::gear, 1);
    writeTimeFolder(c.dir, "0", s, TimeState{}, binary);
    const std::string rho = readFile(c.dir/"0"/"rho");
    const double value = 900;
    const std::string raw(reinterpret_cast<const char*>(&value), sizeof value);
    EXPECT_NE(rho.find("format      binary;"), std::string::npos);
    EXPECT_NE(rho.find("\n1\n(" + raw + ")"), std::string::npos);
    const std::string U = readFile(c.dir/"0"/"U");
    const double u[3] = {1, 2, 0};
    EXPECT_NE(U.find("\n1\n(" + std::string(reinterpret_cast<const char*>(u), sizeof u) + ")"),
              std::string::npos);
    const std::int32_t kind = 2;
    EXPECT_NE(readFile(c.dir/"0"/"kind").find(
                  "\n1\n(" + std::string(reinterpret_cast<const char*>(&kind), 4) + ")"),
              std::string::npos);
}

TEST(FieldIO, readsOpenFOAMUniformAndOneLineLists)
{
    TempCase c;
    ParticleSet s = someParticles(4);
    writeTimeFolder(c.dir, "0", s, TimeState{}, ascii17);
    std::string kind = readFile(c.dir/"0"/"kind");
    kind = kind.substr(0, kind.find("\n4\n(")) + "\n4{1}\n";
    writeFile(c.dir/"0"/"kind", kind);
    std::string body = readFile(c.dir/"0"/"bodyId");
    body = body.substr(0, body.find("\n4\n(")) + "\n4(1 2 -1 3) // one line\n";
    writeFile(c.dir/"0"/"bodyId", body);
    const ParticleSet read = readTimeFolder(c.dir/"0");
    EXPECT_EQ(read.count(Kind::wall), 4u);
    EXPECT_EQ(read.body, (std::vector<std::int32_t>{1, 2, -1, 3}));
}

// OpenFOAM's `uniform 350;` (an internalField's) is answered with the list
// form that gives every particle one value.
TEST(FieldIO, aUniformValueIsAnsweredWithTheListsOneValueForm)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(4), TimeState{}, ascii17);
    std::string T = readFile(c.dir/"0"/"T");
    for (const std::string uniform : {"uniform 350;", "internalField uniform 350;"})
    {
        writeFile(c.dir/"0"/"T", T.substr(0, T.find("\n4\n(")) + "\n" + uniform + "\n");
        const std::string error = readError(c.dir/"0");
        EXPECT_NE(error.find("for one value for all of them write N{value}, N the number of particles"),
                  std::string::npos) << error;
    }
}

TEST(FieldIO, reportsTruncatedBinaryData)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(100), TimeState{}, binary);
    const fs::path rho = c.dir/"0"/"rho";
    const std::string text = readFile(rho);
    writeFile(rho, text.substr(0, text.find("\n100\n(") + 6 + 50*8));
    const std::string error = readError(c.dir/"0");
    EXPECT_NE(error.find("truncated binary data"), std::string::npos) << error;
    EXPECT_NE(error.find(rho.string()), std::string::npos) << error;
}

TEST(FieldIO, reportsFieldsOfDifferentLength)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(1001), TimeState{}, ascii17);
    writeTimeFolder(c.dir, "1", someParticles(1000), TimeState{}, ascii17);
    fs::copy_file(c.dir/"1"/"rho", c.dir/"0"/"rho", fs::copy_options::overwrite_existing);
    const std::string error = readError(c.dir/"0");
    EXPECT_NE(error.find("field 'rho' has 1000 values but 'positions' has 1001"),
              std::string::npos) << error;
}

// A set whose fields disagree is refused before anything is written.
TEST(FieldIO, refusesToWriteFieldsOfDifferentLength)
{
    TempCase c;
    ParticleSet s = someParticles(10);
    s.body.pop_back();
    try
    {
        writeTimeFolder(c.dir, "0", s, TimeState{}, ascii17);
        ADD_FAILURE() << "a set with 9 body ids for 10 particles was written";
    }
    catch (const FatalError& e)
    {
        EXPECT_NE(std::string(e.what()).find("cannot write particles: field 'bodyId' has 9 values but"
                                             " 'positions' has 10"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(c.dir/"0"));
}

TEST(FieldIO, reportsGarbageInAsciiDataWithItsLine)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(10), TimeState{}, ascii17);
    const fs::path T = c.dir/"0"/"T";
    std::string text = readFile(T);
    const std::size_t third = text.find('\n', text.find("\n10\n(\n") + 6);
    text.insert(third + 1, "abc");
    writeFile(T, text);
    try
    {
        readTimeFolder(c.dir/"0");
        FAIL() << "garbage was read";
    }
    catch (const FatalError& e)
    {
        EXPECT_EQ(e.where().file, T.string());
        EXPECT_EQ(e.where().line,
                  1 + std::count(text.begin(), text.begin() + third + 1, '\n'));
        EXPECT_NE(e.where().lineText.find("abc"), std::string::npos) << e.report();
    }
}

TEST(FieldIO, reportsAMissingClosingParenthesis)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(10), TimeState{}, ascii17);
    const fs::path p = c.dir/"0"/"p";
    std::string text = readFile(p);
    writeFile(p, text.substr(0, text.rfind(')')));
    const std::string error = readError(c.dir/"0");
    EXPECT_NE(error.find("missing ')'"), std::string::npos) << error;
}

TEST(FieldIO, reportsMoreValuesThanAnnounced)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(10), TimeState{}, ascii17);
    const fs::path p = c.dir/"0"/"p";
    std::string text = readFile(p);
    text.insert(text.rfind(')'), "1.5\n");
    writeFile(p, text);
    EXPECT_NE(readError(c.dir/"0").find("more than it announces"), std::string::npos);
}

TEST(FieldIO, reportsAMissingFieldFile)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(10), TimeState{}, binary);
    fs::remove(c.dir/"0"/"mass");
    const std::string error = readError(c.dir/"0");
    EXPECT_NE(error.find("missing field file"), std::string::npos) << error;
    EXPECT_NE(error.find((c.dir/"0"/"mass").string()), std::string::npos) << error;
}

TEST(FieldIO, reportsAFieldOfTheWrongClass)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(10), TimeState{}, binary);
    fs::copy_file(c.dir/"0"/"rho", c.dir/"0"/"U", fs::copy_options::overwrite_existing);
    const std::string error = readError(c.dir/"0");
    EXPECT_NE(error.find("expected a vectorField"), std::string::npos) << error;
    EXPECT_NE(error.find((c.dir/"0"/"U").string()), std::string::npos) << error;
}

TEST(FieldIO, reportsAnInvalidKind)
{
    TempCase c;
    ParticleSet s = someParticles(3);
    writeTimeFolder(c.dir, "0", s, TimeState{}, ascii17);
    std::string kind = readFile(c.dir/"0"/"kind");
    kind = kind.substr(0, kind.find("\n3\n(")) + "\n3(0 7 1)\n";
    writeFile(c.dir/"0"/"kind", kind);
    EXPECT_NE(readError(c.dir/"0").find("kind 7"), std::string::npos);
}

// Mass, density and temperature (in kelvin) are positive by nature: a
// value that is not is refused where it stands, in either format.
TEST(FieldIO, reportsAMassDensityOrTemperatureThatIsNotPositive)
{
    for (const WriteOptions& format : {ascii17, binary})
    {
        for (const char* field : {"mass", "rho", "T"})
        {
            TempCase c;
            ParticleSet s = someParticles(5);
            std::vector<double>& values = field == std::string("mass") ? s.mass
                                        : field == std::string("rho") ? s.rho : s.T;
            values[3] = field == std::string("rho") ? 0.0 : -5.0;
            writeTimeFolder(c.dir, "0", s, TimeState{}, format);
            try
            {
                readTimeFolder(c.dir/"0");
                ADD_FAILURE() << field << " " << values[3] << " was read";
            }
            catch (const FatalError& e)
            {
                const std::string expected = std::string("value 3 of ") + (c.dir/"0"/field).string() + " is "
                    + (field == std::string("rho") ? "0, but a particle's density"
                       : field == std::string("mass") ? "-5, but a particle's mass" : "-5, but a temperature in kelvin")
                    + " is positive";
                EXPECT_NE(e.report().find(expected), std::string::npos) << e.report();
                EXPECT_EQ(e.where().file, (c.dir/"0"/field).string());
                if (format.format == WriteFormat::ascii)
                {
                    EXPECT_NE(e.where().lineText.find(field == std::string("rho") ? "0" : "-5"), std::string::npos)
                        << e.report();
                }
            }
        }
    }
}

TEST(FieldIO, reportsAMissingTimeState)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(3), TimeState{}, binary);
    fs::remove(c.dir/"0"/"uniform"/"time");
    EXPECT_NE(readError(c.dir/"0").find("uniform/time"), std::string::npos);
    EXPECT_EQ(readTimeFolder(c.dir/"0").size(), 3u);  // fields alone need no state
}

TEST(FieldIO, refusesToOverwriteATimeFolder)
{
    TempCase c;
    writeTimeFolder(c.dir, "0.1", someParticles(10, 1), TimeState{}, binary);
    try
    {
        writeTimeFolder(c.dir, "0.1", someParticles(20, 2), TimeState{}, binary);
        FAIL() << "an existing time folder was overwritten";
    }
    catch (const FatalError& e)
    {
        EXPECT_NE(e.report().find("exists"), std::string::npos) << e.report();
        EXPECT_NE(e.report().find("-overwrite"), std::string::npos) << e.report();
    }
    EXPECT_EQ(readTimeFolder(c.dir/"0.1").size(), 10u);

    const ParticleSet replacement = someParticles(20, 2);
    writeTimeFolder(c.dir, "0.1", replacement, TimeState{}, binary, true);
    expectSameBits(replacement, readTimeFolder(c.dir/"0.1"));
    // Nothing but the time folder is left behind.
    EXPECT_EQ(std::distance(fs::directory_iterator(c.dir), fs::directory_iterator{}), 1);
}

TEST(FieldIO, aFailedWriteLeavesNoTimeFolder)
{
    TempCase c;
    writeTimeFolder(c.dir, "0", someParticles(10), TimeState{}, binary);
    // Root ignores permissions, so the write is made to fail by a file-size
    // limit (EFBIG) instead.
    rlimit old{};
    getrlimit(RLIMIT_FSIZE, &old);
    const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = old;
    small.rlim_cur = 4096;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string error;
    try
    {
        writeTimeFolder(c.dir, "0.1", someParticles(2000), TimeState{}, binary);
    }
    catch (const FatalError& e)
    {
        error = e.report();
    }
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, oldHandler);

    EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(c.dir/"0.1"));
    std::vector<std::string> left;
    for (const auto& entry : fs::directory_iterator(c.dir))
    {
        left.push_back(entry.path().filename().string());
    }
    EXPECT_EQ(left, std::vector<std::string>{"0"});
}

TEST(FieldIO, aFailedOverwriteKeepsTheOldTimeFolder)
{
    TempCase c;
    const ParticleSet old = someParticles(10);
    writeTimeFolder(c.dir, "0.1", old, TimeState{}, binary);
    rlimit limit{};
    getrlimit(RLIMIT_FSIZE, &limit);
    const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = limit;
    small.rlim_cur = 4096;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    EXPECT_THROW(writeTimeFolder(c.dir, "0.1", someParticles(2000), TimeState{}, binary, true),
                 FatalError);
    setrlimit(RLIMIT_FSIZE, &limit);
    std::signal(SIGXFSZ, oldHandler);
    expectSameBits(old, readTimeFolder(c.dir/"0.1"));
}

TEST(FieldIO, removesFoldersOfWritesThatWereKilled)
{
    TempCase c;
    fs::create_directories(c.dir/".0.05.writing"/"uniform");
    writeFile(c.dir/".0.05.writing"/"rho", "half a file");
    EXPECT_TRUE(findTimes(c.dir).empty());
    writeTimeFolder(c.dir, "0.1", someParticles(5), TimeState{}, binary);
    EXPECT_FALSE(fs::exists(c.dir/".0.05.writing"));
    ASSERT_EQ(findTimes(c.dir).size(), 1u);
    EXPECT_EQ(findTimes(c.dir)[0].name, "0.1");
}

TEST(FieldIO, refusesParticleFieldsOfDifferentLength)
{
    TempCase c;
    ParticleSet s = someParticles(5);
    s.T.pop_back();
    EXPECT_THROW(writeTimeFolder(c.dir, "0", s, TimeState{}, binary), FatalError);
    EXPECT_FALSE(fs::exists(c.dir/"0"));
}

TEST(FieldIO, refusesAnExtraStateNameThatIsNoKeyword)
{
    TempCase c;
    TimeState state;
    state.extra["two words"] = 1;
    EXPECT_THROW(writeTimeFolder(c.dir, "0", someParticles(2), state, binary), FatalError);
    state.extra.clear();
    state.extra["index"] = 1;
    EXPECT_THROW(writeTimeFolder(c.dir, "0", someParticles(2), state, binary), FatalError);
    EXPECT_TRUE(findTimes(c.dir).empty());
}

// ParticleSet has no test file of its own; its operations are what FieldIO
// writes, so they are checked here.
TEST(ParticleSet, addsAParticleWithZeroPressureAndItsReferencePosition)
{
    ParticleSet s;
    s.add({1, 2}, {3, 4}, 900, 310, 0.5, Kind::gear, 2);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s.p[0], 0);
    EXPECT_EQ(s.x0[0], Vector2(1, 2));
    EXPECT_EQ(s.body[0], 2);
    EXPECT_EQ(s.count(Kind::gear), 1u);
    EXPECT_EQ(s.count(Kind::fluid), 0u);
    EXPECT_STREQ(kindName(Kind::wall), "wall");
}

TEST(ParticleSet, permutesEveryField)
{
    const ParticleSet s = someParticles(3);
    ParticleSet t = s;
    t.permute({2, 0, 1});
    const std::size_t order[3] = {2, 0, 1};
    for (std::size_t i = 0; i < 3; ++i)
    {
        const std::size_t j = order[i];
        EXPECT_EQ(t.x[i], s.x[j]);
        EXPECT_EQ(t.v[i], s.v[j]);
        EXPECT_EQ(t.rho[i], s.rho[j]);
        EXPECT_TRUE(sameBits(t.p[i], s.p[j]));
        EXPECT_EQ(t.T[i], s.T[j]);
        EXPECT_EQ(t.mass[i], s.mass[j]);
        EXPECT_EQ(t.kind[i], s.kind[j]);
        EXPECT_EQ(t.body[i], s.body[j]);
        EXPECT_EQ(t.x0[i], s.x0[j]);
    }
    EXPECT_THROW(t.permute({0, 0, 1}), std::invalid_argument);
    EXPECT_THROW(t.permute({0, 1}), std::invalid_argument);
}

TEST(ParticleSet, removesTheFlaggedParticlesKeepingTheOrder)
{
    const ParticleSet s = someParticles(5);
    ParticleSet t = s;
    t.removeIf({1, 0, 1, 0, 0});
    ASSERT_EQ(t.size(), 3u);
    for (const auto& field : {t.rho.size(), t.p.size(), t.T.size(), t.mass.size(),
                              t.kind.size(), t.body.size(), t.x0.size(), t.v.size()})
    {
        EXPECT_EQ(field, 3u);
    }
    EXPECT_EQ(t.rho, (std::vector<double>{s.rho[1], s.rho[3], s.rho[4]}));
    EXPECT_EQ(t.x0[2], s.x0[4]);
}
