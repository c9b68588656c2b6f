// writeWholeFile: a file replaced in one step, nothing left beside it, and
// a failure that names the file and why.

#include "case/WholeFile.H"
#include "dictionary/FatalError.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <iterator>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

std::size_t entries(const fs::path& dir)
{
    return std::size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}));
}

std::string failureOf(const fs::path& file)
{
    try
    {
        writeWholeFile(file, "text\n");
    }
    catch (const FatalError& e)
    {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(WholeFile, replacesTheFileWholeAndLeavesNothingBesideIt)
{
    const test::TempDir t("WholeFileTest");
    writeWholeFile(t.dir/"table.dat", "a longer first text\n");
    writeWholeFile(t.dir/"table.dat", "b\n");
    EXPECT_EQ(t.read("table.dat"), "b\n");
    EXPECT_EQ(entries(t.dir), 1u);
}

TEST(WholeFile, givesTheNewFileTheModeAskedFor)
{
    const test::TempDir t("WholeFileTest");
    using fs::perms;
    const perms mode = perms::owner_read | perms::owner_write | perms::group_read;
    writeWholeFile(t.dir/"controlDict", "x 1;\n", mode);
    EXPECT_EQ(fs::status(t.dir/"controlDict").permissions(), mode);
    EXPECT_EQ(t.read("controlDict"), "x 1;\n");
}

// A folder that is not there, and a file name a folder holds: each error
// names the file and why, and leaves no temporary.
TEST(WholeFile, aFailureNamesTheFileAndWhyAndLeavesNoTemporary)
{
    const test::TempDir t("WholeFileTest");
    const std::string missing = failureOf(t.dir/"notThere"/"table.dat");
    EXPECT_NE(missing.find("cannot write " + (t.dir/"notThere"/"table.dat").string()
                           + ": No such file or directory"), std::string::npos) << missing;

    t.write("VTK/particles_0.vtp", "held\n");  // VTK is a folder, not empty
    const std::string folder = failureOf(t.dir/"VTK");
    EXPECT_NE(folder.find("cannot write " + (t.dir/"VTK").string() + ": "), std::string::npos) << folder;
    EXPECT_EQ(entries(t.dir), 1u);  // VTK alone, no temporary beside it
    EXPECT_EQ(t.read("VTK/particles_0.vtp"), "held\n");
}
