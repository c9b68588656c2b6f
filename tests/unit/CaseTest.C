#include "case/Case.H"
#include "dictionary/FatalError.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

// A fresh case folder with system/, removed at the end.
struct TempCase : test::TempDir
{
    TempCase() : TempDir("CaseTest", "system") {}
};

// argv as main receives it.
struct CommandLine
{
    std::vector<std::string> words;
    std::vector<char*> argv;
    explicit CommandLine(std::vector<std::string> w) : words(std::move(w))
    {
        for (auto& word : words)
        {
            argv.push_back(word.data());
        }
        argv.push_back(nullptr);
    }
    int argc() const { return int(words.size()); }
};

ApplicationInfo solverApp()
{
    ApplicationInfo info;
    info.name = "gearSPHFoam";
    info.description = "The solver.";
    return info;
}

ApplicationInfo postProcessingApp()
{
    ApplicationInfo info;
    info.name = "postGearTemp";
    info.description = "Gear temperature averages over time.";
    info.postProcessing = true;
    return info;
}

// Without -case, the case is the current folder: these parse in one.
std::optional<Case> parse(std::vector<std::string> words, ApplicationInfo info)
{
    static const TempCase here;
    struct InCase
    {
        fs::path was = fs::current_path();
        InCase() { fs::current_path(here.dir); }
        ~InCase() { fs::current_path(was); }
    } inCase;
    CommandLine line(std::move(words));
    return Case::fromCommandLine(line.argc(), line.argv.data(), std::move(info));
}

std::string parseError(std::vector<std::string> words, ApplicationInfo info)
{
    try
    {
        parse(std::move(words), std::move(info));
    }
    catch (const FatalError& e)
    {
        return e.report();
    }
    return "";
}

}  // namespace

TEST(Case, defaultsToTheCurrentFolder)
{
    const auto run = parse({"gearSPHFoam"}, solverApp());
    ASSERT_TRUE(run);
    EXPECT_EQ(run->dir(), fs::path("."));
    EXPECT_EQ(run->system("controlDict"), fs::path(".")/"system"/"controlDict");
}

TEST(Case, takesTheCaseWithOneOrTwoDashes)
{
    TempCase c;
    for (const std::string dash : {"-", "--"})
    {
        const auto run = parse({"gearSPHFoam", dash + "case", c.dir.string()},
                               solverApp());
        ASSERT_TRUE(run);
        EXPECT_EQ(run->dir(), c.dir);
        EXPECT_EQ(run->constant("g"), c.dir/"constant"/"g");
    }
}

TEST(Case, setsFoamCaseToTheCaseFolderAsOpenFoamDoes)
{
    // Put back as found, for the tests after this one.
    struct Restored
    {
        std::vector<std::pair<std::string, std::optional<std::string>>> old;
        Restored()
        {
            for (const char* name : {"FOAM_CASE", "FOAM_CASENAME"})
            {
                const char* value = std::getenv(name);
                old.emplace_back(name, value ? std::optional<std::string>(value) : std::nullopt);
            }
        }
        ~Restored()
        {
            for (const auto& [name, value] : old)
            {
                if (value) ::setenv(name.c_str(), value->c_str(), 1);
                else ::unsetenv(name.c_str());
            }
        }
    } restored;
    TempCase c;
    ASSERT_TRUE(parse({"gearSPHFoam", "-case", (c.dir/".").string()}, solverApp()));
    EXPECT_EQ(fs::path(std::getenv("FOAM_CASE")), fs::absolute(c.dir).lexically_normal());
    EXPECT_EQ(std::string(std::getenv("FOAM_CASENAME")), c.dir.filename().string());
}

TEST(Case, readsThePostProcessingTimeOptions)
{
    TempCase c;
    for (const char* t : {"0", "0.1", "0.5", "1"})
    {
        fs::create_directories(c.dir/t);
    }
    const auto run = parse({"postGearTemp", "-case", c.dir.string(), "-time", "0.1:1",
                            "-noZero", "-latestTime"},
                           postProcessingApp());
    ASSERT_TRUE(run);
    EXPECT_EQ(run->selection().ranges, "0.1:1");
    EXPECT_TRUE(run->selection().noZero);
    EXPECT_TRUE(run->selection().latestTime);
    const auto times = run->selectedTimes();  // -time's, the latest among them
    ASSERT_EQ(times.size(), 3u);
    EXPECT_EQ(times[0].name, "0.1");
    EXPECT_EQ(times[2].name, "1");
    EXPECT_EQ(run->times().size(), 4u);
}

TEST(Case, selectsAllTimesWithoutTimeOptions)
{
    TempCase c;
    fs::create_directories(c.dir/"0");
    fs::create_directories(c.dir/"0.1");
    const auto run = parse({"postGearTemp", "-case", c.dir.string()}, postProcessingApp());
    ASSERT_TRUE(run);
    EXPECT_FALSE(run->selection().latestTime);
    EXPECT_EQ(run->selectedTimes().size(), 2u);
}

TEST(Case, reportsACaseWithoutTimeFolders)
{
    TempCase c;
    const auto run = parse({"postGearTemp", "-case", c.dir.string()}, postProcessingApp());
    ASSERT_TRUE(run);
    EXPECT_THROW(run->selectedTimes(), FatalError);
}

TEST(Case, helpPrintsUsageAndReturnsNothing)
{
    testing::internal::CaptureStdout();
    const auto run = parse({"postGearTemp", "-help"}, postProcessingApp());
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_FALSE(run);
    EXPECT_NE(out.find("Usage: postGearTemp [OPTIONS]"), std::string::npos) << out;
    EXPECT_NE(out.find("Gear temperature averages over time."), std::string::npos) << out;
    for (const char* option : {"-case DIR", "-help", "-time RANGES", "-latestTime", "-noZero"})
    {
        EXPECT_NE(out.find(option), std::string::npos) << option << " missing in\n" << out;
    }
}

TEST(Case, reportsAnUnknownOptionWithTheNearestAndTheValidOnes)
{
    const std::string error = parseError({"postGearTemp", "-lastTime"}, postProcessingApp());
    EXPECT_NE(error.find("-lastTime"), std::string::npos) << error;
    EXPECT_NE(error.find("did you mean '-latestTime'"), std::string::npos) << error;
    EXPECT_NE(error.find("-noZero"), std::string::npos) << error;
}

TEST(Case, solversHaveNoTimeSelection)
{
    const std::string error =
        parseError({"gearSPHFoam", "-latestTime"}, solverApp());
    EXPECT_NE(error.find("unknown option"), std::string::npos) << error;
}

TEST(Case, acceptsNoAbbreviations)
{
    EXPECT_NE(parseError({"postGearTemp", "-latest"}, postProcessingApp()).find("unknown option"),
              std::string::npos);
}

TEST(Case, reportsAMissingCaseFolder)
{
    const std::string error =
        parseError({"gearSPHFoam", "-case", "/no/such/case"}, solverApp());
    EXPECT_NE(error.find("/no/such/case"), std::string::npos) << error;
    EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
}

// Run in a folder that is not a case (or inside one's system/), every
// application said "cannot open './system/sphDict'" or the like.
TEST(Case, reportsAFolderThatIsNotACaseAndTheCaseAboveOne)
{
    TempCase c;
    fs::create_directories(c.dir/"constant");
    for (const fs::path& dir : {c.dir/"constant", c.dir/"system"})
    {
        const std::string error = parseError({"gearSPHFoam", "-case", dir.string()}, solverApp());
        EXPECT_NE(error.find("is not a case folder: it has no system/ folder and no time folders"), std::string::npos) << error;
        EXPECT_NE(error.find("this is the case's " + dir.filename().string() + "/: run from the case folder "
                             "above it (cd ..), or give -case .."), std::string::npos) << error;
    }
    {
        // As run there: "." is /a/case/system/.
        const fs::path was = fs::current_path();
        fs::current_path(c.dir/"system");
        CommandLine line({"particleGen"});
        std::string error;
        try { Case::fromCommandLine(line.argc(), line.argv.data(), solverApp()); }
        catch (const FatalError& e) { error = e.report(); }
        fs::current_path(was);
        EXPECT_NE(error.find("this is the case's system/"), std::string::npos) << error;
    }
    const test::TempDir empty("CaseTest");
    const std::string error = parseError({"postGearTemp", "-case", empty.dir.string()},
                                         postProcessingApp());
    EXPECT_NE(error.find("is not a case folder"), std::string::npos) << error;
    EXPECT_NE(error.find("cd to the case folder (the one that holds system/ and constant/), or give -case DIR"),
              std::string::npos) << error;
}

TEST(Case, reportsAMissingOptionValue)
{
    EXPECT_NE(parseError({"postGearTemp", "-time"}, postProcessingApp()), "");
}

TEST(Case, reportsAStrayArgument)
{
    const std::string error = parseError({"postGearTemp", "myCase"}, postProcessingApp());
    EXPECT_NE(error.find("myCase"), std::string::npos) << error;
}

TEST(Case, takesApplicationOptions)
{
    TempCase c;
    ApplicationInfo info = solverApp();
    info.extra.add_options()
        ("overwrite", "replace later time folders")
        ("threads", boost::program_options::value<int>(), "OpenMP threads");
    const auto run = parse({"gearSPHFoam", "-case", c.dir.string(), "-overwrite",
                            "-threads", "4"}, info);
    ASSERT_TRUE(run);
    EXPECT_EQ(run->options().count("overwrite"), 1u);
    EXPECT_EQ(run->options()["threads"].as<int>(), 4);
    const auto plain = parse({"gearSPHFoam", "-case", c.dir.string()}, info);
    ASSERT_TRUE(plain);
    EXPECT_EQ(plain->options().count("overwrite"), 0u);
}

TEST(Case, reportsABadOptionValue)
{
    ApplicationInfo info = solverApp();
    info.extra.add_options()("threads", boost::program_options::value<int>(), "threads");
    EXPECT_NE(parseError({"gearSPHFoam", "-threads", "many"}, info), "");
}

// The validation checkers read a case as every application does: a
// dictionary's #include "$FOAM_CASE/..." resolves with FOAM_CASE unset
// (a checker run by an Allrun gets none from the shell), and -help lists
// the shared options.
TEST(Case, validationCheckersTakeTheApplicationsCommandLine)
{
    const fs::path checker = fs::path(GEARSPH_BIN_DIR)/"checkHydrostatic";
    ASSERT_TRUE(fs::exists(checker)) << checker << " is missing: ./Allwmake";
    test::TempDir tmp("CaseTest");
    const fs::path c = tmp.dir/"hydrostatic";
    fs::copy(fs::path(GEARSPH_PROJECT_DIR)/"tutorials/validation/hydrostatic", c, fs::copy_options::recursive);
    std::string oil = test::readFile(c/"constant/oilProperties");
    const std::size_t start = oil.find("T       293;");
    ASSERT_NE(start, std::string::npos) << oil;
    oil.replace(start, oil.find('\n', start) - start, "#include \"$FOAM_CASE/constant/oilStart\"");
    test::writeFile(c/"constant/oilProperties", oil);
    test::writeFile(c/"constant/oilStart", "T 293;\n");
    const fs::path log = tmp.dir/"log";

    // With no time folder the checker stops after the case's dictionaries.
    const auto check = [&](const std::string& args)
    {
        return test::runShell("cd '" + c.string() + "' && env -u FOAM_CASE '" + checker.string() + "' " + args
                              + " > '" + log.string() + "' 2>&1");
    };
    EXPECT_EQ(check(""), 1);
    EXPECT_TRUE(test::contains(test::readFile(log), "wrote no time folder after 0")) << test::readFile(log);
    EXPECT_EQ(check("-help"), 0);
    for (const char* option : {"-case DIR", "-help"})
    {
        EXPECT_TRUE(test::contains(test::readFile(log), option)) << test::readFile(log);
    }
    EXPECT_EQ(check("-case nowhere"), 1);
    EXPECT_TRUE(test::contains(test::readFile(log), "case folder 'nowhere' does not exist")) << test::readFile(log);
}
