#include "case/TimeDirectory.H"
#include "dictionary/FatalError.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

// A fresh empty folder per test, removed at the end.
struct TempCase : test::TempDir
{
    TempCase() : TempDir("TimeDirectoryTest") {}
};

std::vector<std::string> names(const std::vector<TimeDirectory>& times)
{
    std::vector<std::string> result;
    for (const auto& t : times)
    {
        result.push_back(t.name);
    }
    return result;
}

std::vector<TimeDirectory> someTimes(const fs::path& dir,
                                     const std::vector<std::string>& list)
{
    for (const auto& name : list)
    {
        fs::create_directories(dir/name);
    }
    return findTimes(dir);
}

// The FatalError report of selecting, or "" when it succeeds.
std::string selectionError(const std::vector<TimeDirectory>& times, TimeSelection s)
{
    try
    {
        selectTimes(times, s);
    }
    catch (const FatalError& e)
    {
        return e.report();
    }
    return "";
}

}  // namespace

TEST(TimeName, generalIsTheOstreamDefaultFormat)
{
    for (const double t : {0.0, 0.1, 0.05, 1.0, 10.0, 1e-05, 2.5e-7, 0.30000000000000004,
                           1234567.0, 0.123456789, 1.4, 100.0, -0.25})
    {
        for (const int precision : {3, 6, 10})
        {
            std::ostringstream os;
            os.precision(precision);
            os << t;
            EXPECT_EQ(timeName(t, TimeFormat::general, precision), os.str())
                << t << " at precision " << precision;
        }
    }
    EXPECT_EQ(timeName(0.1, TimeFormat::general, 6), "0.1");
    EXPECT_EQ(timeName(1e-5, TimeFormat::general, 6), "1e-05");
    EXPECT_EQ(timeName(0, TimeFormat::general, 6), "0");
}

TEST(TimeName, negativeZeroIsZero)
{
    EXPECT_EQ(timeName(-0.0, TimeFormat::general, 6), "0");
    EXPECT_EQ(timeName(-0.0, TimeFormat::fixed, 2), "0.00");
}

TEST(TimeName, fixedHasPrecisionDecimals)
{
    EXPECT_EQ(timeName(0.1, TimeFormat::fixed, 3), "0.100");
    EXPECT_EQ(timeName(1.4, TimeFormat::fixed, 1), "1.4");
    EXPECT_EQ(timeName(2, TimeFormat::fixed, 2), "2.00");
}

TEST(TimeName, scientificHasPrecisionDecimals)
{
    EXPECT_EQ(timeName(0.1, TimeFormat::scientific, 3), "1.000e-01");
    EXPECT_EQ(timeName(0, TimeFormat::scientific, 2), "0.00e+00");
}

TEST(FindTimes, sortsNumericallyAndSkipsOtherFolders)
{
    TempCase c;
    for (const char* name : {"10", "1", "0.1", "0.05", "0", "2e-2", "constant",
                             "system", "postProcessing", ".0.2.writing", "1e", "0.3x",
                             "inf", "nan", "VTK"})
    {
        fs::create_directories(c.dir/name);
    }
    std::ofstream(c.dir/"5") << "a file, not a time\n";
    const auto times = findTimes(c.dir);
    EXPECT_EQ(names(times),
              (std::vector<std::string>{"0", "2e-2", "0.05", "0.1", "1", "10"}));
    EXPECT_DOUBLE_EQ(times[1].value, 0.02);
    EXPECT_EQ(times[3].path, c.dir/"0.1");
}

// A write that cannot exchange folders sets the old time aside, then
// renames the new one in: killed between the two, the time was missing and
// the next write removed the old one as stale. It is put back.
TEST(PutBackSetAsideTimes, putsBackATimeSetAsideByAKilledWrite)
{
    TempCase c;
    fs::create_directories(c.dir/"0");
    fs::create_directories(c.dir/setAsideName("0.5"));
    std::ofstream(c.dir/setAsideName("0.5")/"U") << "the old time's field\n";
    // Where the new folder took its place, the old one set aside is not a time.
    fs::create_directories(c.dir/"0.7");
    fs::create_directories(c.dir/setAsideName("0.7"));
    EXPECT_EQ(names(findTimes(c.dir)), (std::vector<std::string>{"0", "0.7"})) << "listing repairs nothing";
    EXPECT_EQ(putBackSetAsideTimes(c.dir), (std::vector<std::string>{"0.5"}));
    const auto times = findTimes(c.dir);
    EXPECT_EQ(names(times), (std::vector<std::string>{"0", "0.5", "0.7"}));
    EXPECT_TRUE(fs::exists(c.dir/"0.5"/"U"));
    EXPECT_FALSE(fs::exists(c.dir/setAsideName("0.5")));
    EXPECT_TRUE(fs::exists(c.dir/setAsideName("0.7")));
    EXPECT_TRUE(putBackSetAsideTimes(c.dir).empty()) << "nothing more to put back";
}

// After the put-back, what is left of cut-off writes is neither a time nor
// whole: the set-aside whose time is in place again, and unfinished folders.
TEST(RemoveUnfinishedWrites, removesTheFoldersOfCutOffWritesOnly)
{
    TempCase c;
    for (const char* name : {"0", "0.7", ".0.7.old.writing", ".0.8.old.writing", ".0.9.writing",
                             ".0.3.purged.writing", ".hidden", "system", "elsewhere"})
    {
        fs::create_directories(c.dir/name);
    }
    std::ofstream(c.dir/".0.9.writing"/"rho") << "half a file";
    std::ofstream(c.dir/"elsewhere"/"U") << "not the case's\n";
    std::ofstream(c.dir/".1.writing") << "a file, not a folder of a write\n";
    fs::create_directory_symlink(c.dir/"elsewhere", c.dir/".2.writing");
    EXPECT_EQ(removeUnfinishedWrites(c.dir),
              (std::vector<std::string>{".0.3.purged.writing", ".0.7.old.writing", ".0.9.writing"}));
    // 0.8 set aside with no 0.8 folder is that time's only copy.
    for (const char* kept : {"0", "0.7", ".0.8.old.writing", ".hidden", "system", ".1.writing", ".2.writing",
                             "elsewhere/U"})
    {
        EXPECT_TRUE(fs::exists(fs::symlink_status(c.dir/kept))) << kept;
    }
    EXPECT_TRUE(removeUnfinishedWrites(c.dir).empty());
    EXPECT_TRUE(isUnfinishedWrite(".0.1.writing"));
    EXPECT_FALSE(isUnfinishedWrite("0.1.writing"));
    EXPECT_FALSE(isUnfinishedWrite(".writing"));
}

// Two names of one time: which is the run's cannot be told.
TEST(FindTimes, refusesTwoFoldersOfOneTime)
{
    TempCase c;
    for (const char* name : {"0", "0.05", "0.050"}) fs::create_directories(c.dir/name);
    try
    {
        findTimes(c.dir);
        ADD_FAILURE() << "0.05 and 0.050 were both taken";
    }
    catch (const FatalError& e)
    {
        EXPECT_NE(e.message().find("the time folders 0.05 and 0.050 in "), std::string::npos) << e.message();
        EXPECT_NE(e.message().find(" name one time, t = 0.05 s"), std::string::npos) << e.message();
    }
}

TEST(FindTimes, isEmptyForACaseWithoutTimes)
{
    TempCase c;
    fs::create_directories(c.dir/"system");
    EXPECT_TRUE(findTimes(c.dir).empty());
}

TEST(SelectTimes, selectsAllWithoutOptions)
{
    TempCase c;
    const auto times = someTimes(c.dir, {"0", "0.1", "0.2"});
    EXPECT_EQ(names(selectTimes(times, {})),
              (std::vector<std::string>{"0", "0.1", "0.2"}));
}

TEST(SelectTimes, selectsRangesAndSingleTimes)
{
    TempCase c;
    const auto times = someTimes(c.dir, {"0", "0.05", "0.1", "0.5", "0.7", "1", "10"});
    auto select = [&](const std::string& ranges)
    { return names(selectTimes(times, {ranges, false, false})); };
    using V = std::vector<std::string>;
    EXPECT_EQ(select("0.1:0.5,0.7"), (V{"0.1", "0.5", "0.7"}));
    EXPECT_EQ(select(":0.05"), (V{"0", "0.05"}));
    EXPECT_EQ(select("0.7:"), (V{"0.7", "1", "10"}));
    EXPECT_EQ(select("1, 0.05"), (V{"0.05", "1"}));
    EXPECT_EQ(select("0.06:0.4"), (V{"0.1"}));
    EXPECT_EQ(select(":"), (V{"0", "0.05", "0.1", "0.5", "0.7", "1", "10"}));
}

TEST(SelectTimes, matchesSingleTimesWithinARelativeTolerance)
{
    TempCase c;
    const auto times = someTimes(c.dir, {"0.1", "0.30000000000000004"});
    EXPECT_EQ(names(selectTimes(times, {"0.3", false, false})),
              (std::vector<std::string>{"0.30000000000000004"}));
    EXPECT_EQ(names(selectTimes(times, {"0.1000000000001", false, false})),
              (std::vector<std::string>{"0.1"}));
}

TEST(SelectTimes, reportsASingleTimeThatIsNotThere)
{
    TempCase c;
    const auto times = someTimes(c.dir, {"0", "0.5"});
    // OpenFOAM would take the nearest time (0.5) without a word.
    const std::string error = selectionError(times, {"0.7", false, false});
    EXPECT_NE(error.find("0.7"), std::string::npos) << error;
    EXPECT_NE(error.find("available: 0, 0.5"), std::string::npos) << error;
}

// Alone the last only; with -time the last as well, as OpenFOAM's
// timeSelector (which an earlier version took as the last of -time's).
TEST(SelectTimes, latestTimeTakesTheLastAloneAndBesideTheTimeRanges)
{
    TempCase c;
    const auto times = someTimes(c.dir, {"0", "0.1", "0.2"});
    EXPECT_EQ(names(selectTimes(times, {"", true, false})),
              (std::vector<std::string>{"0.2"}));
    EXPECT_EQ(names(selectTimes(times, {":0.1", true, false})),
              (std::vector<std::string>{"0", "0.1", "0.2"}));
    EXPECT_EQ(names(selectTimes(times, {"0.1", true, false})),
              (std::vector<std::string>{"0.1", "0.2"}));
    EXPECT_EQ(names(selectTimes(times, {"0.2", true, false})),
              (std::vector<std::string>{"0.2"}));
}

TEST(SelectTimes, noZeroDropsTimeZeroFirst)
{
    TempCase c;
    const auto times = someTimes(c.dir, {"0", "0.1", "0.2"});
    try
    {
        selectTimes(times, {"0", false, true});
        ADD_FAILURE() << "-time 0 -noZero selected something";
    }
    catch (const FatalError& e)
    {
        EXPECT_NE(e.report().find("time 0 (from -time) is left out by -noZero"), std::string::npos) << e.report();
    }
    EXPECT_EQ(names(selectTimes(times, {"", false, true})),
              (std::vector<std::string>{"0.1", "0.2"}));
    EXPECT_EQ(names(selectTimes(times, {":0.1", false, true})),
              (std::vector<std::string>{"0.1"}));
}

TEST(SelectTimes, reportsAnEmptySelectionWithTheAvailableTimes)
{
    TempCase c;
    const auto onlyZero = someTimes(c.dir, {"0"});
    const std::string error = selectionError(onlyZero, {"", true, true});
    EXPECT_NE(error.find("no time folders selected in"), std::string::npos) << error;
    EXPECT_NE(error.find("(available: 0)"), std::string::npos) << error;

    TempCase d;
    const auto times = someTimes(d.dir, {"0", "0.1"});
    EXPECT_NE(selectionError(times, {"5:9", false, false}).find("no time folders selected"),
              std::string::npos);
}

TEST(SelectTimes, reportsMalformedRangesWithAHint)
{
    TempCase c;
    const auto times = someTimes(c.dir, {"0", "0.1"});
    for (const char* bad : {"0.1:abc", "1:0.5", "0.1::2", "0.1,,0.2", "x", "0.1;0.2", ","})
    {
        try
        {
            selectTimes(times, {bad, false, false});
            ADD_FAILURE() << "'" << bad << "' was accepted";
        }
        catch (const FatalError& e)
        {
            EXPECT_NE(e.message().find("malformed -time"), std::string::npos)
                << bad << ": " << e.report();
            EXPECT_FALSE(e.hint().empty()) << bad;
        }
    }
}

TEST(SelectTimes, reportsACaseWithoutTimes)
{
    EXPECT_THROW(selectTimes({}, {}), FatalError);
}
