#include "case/ControlDict.H"
#include "case/RunTime.H"
#include "dictionary/FatalError.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <fstream>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

struct TempCase : test::TempDir
{
    TempCase() : TempDir("ControlDictTest", "system") {}

    void controlDict(const std::string& entries) const
    {
        std::ofstream(dir/"system"/"controlDict")
            << "FoamFile\n{\n    version 2.0;\n    format ascii;\n"
               "    class dictionary;\n    object controlDict;\n}\n\n"
            << entries;
    }
};

const std::string minimal =
    "endTime 1.4;\n"
    "deltaT 1e-5;\n"
    "writeInterval 5000;\n";

// The report of reading the case's controlDict, or "" when it reads.
std::string readError(const TempCase& c)
{
    try
    {
        ControlDict::read(c.dir);
    }
    catch (const FatalError& e)
    {
        return e.report();
    }
    return "";
}

}  // namespace

TEST(ControlDict, readsEveryKeyword)
{
    TempCase c;
    c.controlDict(
        "application     gearSPHFoam;\n"
        "startFrom       startTime;\n"
        "startTime       0.1;\n"
        "stopAt          nextWrite;\n"
        "endTime         1.4;\n"
        "deltaT          2e-6;\n"
        "adjustTimeStep  no;\n"
        "maxDeltaT       1e-4;\n"
        "writeControl    timeStep;\n"
        "writeInterval   500;\n"
        "purgeWrite      3;\n"
        "writeFormat     ascii;\n"
        "writePrecision  12;\n"
        "timeFormat      fixed;\n"
        "timePrecision   4;\n"
        "runTimeModifiable false;\n"
        "functions\n{\n    gearTemperature\n    {\n        type gearTemperature;\n"
        "        notAControlDictKey 1;\n    }\n}\n");
    const ControlDict d = ControlDict::read(c.dir);
    EXPECT_EQ(d.application, "gearSPHFoam");
    EXPECT_EQ(d.startFrom, StartFrom::startTime);
    EXPECT_EQ(d.startTime, 0.1);
    EXPECT_EQ(d.stopAt, StopAt::nextWrite);
    EXPECT_EQ(d.endTime, 1.4);
    EXPECT_EQ(d.deltaT, 2e-6);
    EXPECT_FALSE(d.adjustTimeStep);
    EXPECT_EQ(d.maxDeltaT, 1e-4);
    EXPECT_EQ(d.writeControl, WriteControl::timeStep);
    EXPECT_EQ(d.writeInterval, 500);
    EXPECT_EQ(d.purgeWrite, 3);
    EXPECT_EQ(d.writeFormat, WriteFormat::ascii);
    EXPECT_EQ(d.writePrecision, 12);
    EXPECT_EQ(d.timeFormat, TimeFormat::fixed);
    EXPECT_EQ(d.timePrecision, 4);
    EXPECT_FALSE(d.runTimeModifiable);
    ASSERT_TRUE(d.functions);
    EXPECT_TRUE(d.functions->isDict("gearTemperature"));
    EXPECT_EQ(d.timeName(0.1), "0.1000");
    EXPECT_TRUE(d.defaultsUsed.empty());
}

TEST(ControlDict, takesOpenFOAMDefaultsAndRecordsThem)
{
    TempCase c;
    c.controlDict(minimal);
    const ControlDict d = ControlDict::read(c.dir);
    EXPECT_EQ(d.startFrom, StartFrom::latestTime);
    EXPECT_EQ(d.stopAt, StopAt::endTime);
    EXPECT_EQ(d.writeControl, WriteControl::timeStep);
    EXPECT_FALSE(d.adjustTimeStep);
    EXPECT_EQ(d.writeFormat, WriteFormat::ascii);
    EXPECT_EQ(d.timeFormat, TimeFormat::general);
    EXPECT_EQ(d.writePrecision, 6);
    EXPECT_EQ(d.timeName(0.05), "0.05");
    ASSERT_TRUE(d.functions);
    EXPECT_TRUE(d.functions->keys().empty());
    EXPECT_FALSE(d.defaultsUsed.empty());
}

TEST(ControlDict, listsTheValidValuesOfEachEnumeration)
{
    const std::vector<std::pair<std::string, std::vector<std::string>>> enums{
        {"startFrom", {"startTime", "firstTime", "latestTime"}},
        {"stopAt", {"endTime", "writeNow", "nextWrite", "noWriteNow"}},
        {"writeControl", {"timeStep", "runTime", "adjustableRunTime", "adjustable"}},
        {"writeFormat", {"ascii", "binary"}},
        {"timeFormat", {"general", "fixed", "scientific"}},
    };
    for (const auto& [key, valid] : enums)
    {
        TempCase c;
        c.controlDict(minimal + key + " bogus;\n");
        const std::string error = readError(c);
        EXPECT_NE(error.find("bogus"), std::string::npos) << key << ": " << error;
        for (const auto& word : valid)
        {
            EXPECT_NE(error.find(word), std::string::npos)
                << key << " does not list " << word << ": " << error;
        }
    }
}

TEST(ControlDict, rejectsAnUnknownKeywordSuggestingTheNearest)
{
    TempCase c;
    c.controlDict(minimal + "purgWrite 2;\n");
    const std::string error = readError(c);
    EXPECT_NE(error.find("purgWrite"), std::string::npos) << error;
    EXPECT_NE(error.find("purgeWrite"), std::string::npos) << error;
}

TEST(ControlDict, requiresEndTimeDeltaTAndWriteInterval)
{
    for (const std::string key : {"endTime", "deltaT", "writeInterval"})
    {
        TempCase c;
        std::string entries = minimal;
        entries.erase(entries.find(key), entries.find('\n', entries.find(key)) + 1
                                         - entries.find(key));
        c.controlDict(entries);
        const std::string error = readError(c);
        EXPECT_NE(error.find(key), std::string::npos) << key << ": " << error;
    }
}

TEST(ControlDict, rejectsValuesOutOfRange)
{
    for (const std::string bad : {"deltaT -1e-5;", "deltaT 0;", "endTime 0;",
                                  "writeInterval 0;", "writePrecision 0;",
                                  "writePrecision 18;", "timePrecision 30;",
                                  "maxDeltaT 0;", "purgeWrite -1;"})
    {
        TempCase c;
        std::string entries = minimal;
        const std::string key = bad.substr(0, bad.find(' '));
        const auto at = entries.find(key);
        if (at != std::string::npos)
        {
            entries.erase(at, entries.find('\n', at) + 1 - at);
        }
        c.controlDict(entries + bad + "\n");
        EXPECT_NE(readError(c).find(key), std::string::npos) << bad << ": " << readError(c);
    }
}

TEST(ControlDict, rejectsAnEndTimeBeforeTheStartTime)
{
    TempCase c;
    c.controlDict("startFrom startTime;\nstartTime 2;\n" + minimal);
    EXPECT_NE(readError(c).find("endTime"), std::string::npos) << readError(c);
}

TEST(ControlDict, rejectsAFractionalStepCountWithWriteControlTimeStep)
{
    // timeStep is OpenFOAM's default: seconds need adjustableRunTime or runTime.
    for (const std::string control : {"writeControl timeStep;\n", ""})
    {
        TempCase c;
        c.controlDict(control + "endTime 1.4;\ndeltaT 1e-5;\nwriteInterval 0.05;\n");
        EXPECT_NE(readError(c).find("whole number"), std::string::npos) << readError(c);
        EXPECT_NE(readError(c).find("adjustableRunTime"), std::string::npos) << readError(c);
    }
}

TEST(ControlDict, takesEsiOpenFoamsAdjustableForAdjustableRunTime)
{
    TempCase c;
    c.controlDict("endTime 1.4;\ndeltaT 1e-5;\nwriteControl adjustable;\nwriteInterval 0.05;\n");
    EXPECT_EQ(ControlDict::read(c.dir).writeControl, WriteControl::adjustableRunTime);
}

TEST(ControlDict, aStepCountBeyondWhatALongHoldsNeverEndsAStepInterval)
{
    // "Write only at the end" written as a huge count: lround would make it 1.
    for (const double steps : {1e19, 1e30, 1e300})
    {
        for (const long index : {1L, 2L, 1000L, 123456789L}) EXPECT_FALSE(endsStepInterval(index, steps));
    }
    EXPECT_TRUE(endsStepInterval(15, 5));
    EXPECT_FALSE(endsStepInterval(16, 5));
    EXPECT_TRUE(endsStepInterval(7, 1));
}

TEST(ControlDict, reportsAMissingFile)
{
    TempCase c;
    EXPECT_THROW(ControlDict::read(c.dir), FatalError);
}

// OpenFOAM's writeCompression off is what gearSPH does: a copied
// controlDict's entry reads; on is refused, as are OpenFOAM's entries
// gearSPH has no use for (not as misspellings).
TEST(ControlDict, takesWriteCompressionOffAndRefusesOpenFoamOnlyEntriesAsSuch)
{
    TempCase c;
    c.controlDict(minimal + "writeCompression off;\n");
    EXPECT_EQ(readError(c), "");
    c.controlDict(minimal + "writeCompression on;\n");
    EXPECT_NE(readError(c).find("gearSPH writes its fields uncompressed"), std::string::npos) << readError(c);
    for (const char* entry : {"graphFormat raw;", "maxAlphaCo 1;"})
    {
        c.controlDict(minimal + entry + "\n");
        const std::string error = readError(c);
        EXPECT_NE(error.find("is OpenFOAM's, and not used by gearSPH"), std::string::npos) << error;
        EXPECT_EQ(error.find("unknown keyword"), std::string::npos) << error;
    }
}
