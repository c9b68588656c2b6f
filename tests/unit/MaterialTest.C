// The solids' materials of constant/gearProperties (readSolidMaterials):
// the file's own, named ones for gears that name them (gearDict's
// material), the walls', and what is refused.

#include "TestSupport.H"

#include "dictionary/Dictionary.H"
#include "geometry/GearTrain.H"
#include "sph/Material.H"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

using namespace gearSPH;

namespace
{

const std::string header =
    "FoamFile { version 2.0; format ascii; class dictionary; object gearProperties; }\n";

// The paper's pair, the pinion naming pinionMaterial ("" for none).
struct Pair
{
    Dictionary gearDict;
    std::vector<Gear> gears;
    explicit Pair(const std::string& pinionMaterial)
    :
        gearDict(Dictionary::parse(
            "FoamFile { version 2.0; format ascii; class dictionary; object gearDict; }\n"
            + (pinionMaterial.empty() ? test::paperGears
               : std::string(test::paperGears).replace(test::paperGears.find("meshWith"), 0,
                                                       "material " + pinionMaterial + "; ")),
            "system/gearDict")),
        gears(readGears(gearDict))
    {}
};

struct MaterialTest : ::testing::Test
{
    test::TempDir dir{"MaterialTest"};
    std::filesystem::path properties(const std::string& body) const
    {
        return dir.write("gearProperties", header + body);
    }
};

std::string errorOf(const std::function<void()>& f)
{
    try { f(); }
    catch (const FatalError& e) { return e.report(); }
    return "";
}

}  // namespace

TEST_F(MaterialTest, aGearNamingNoMaterialIsOfTheFilesOwn)
{
    const Pair pair("bronze");
    const SolidMaterials m = readSolidMaterials(
        properties("name steel; rho 7850; kappa 46; Cp 470;\nbronze { rho 8800; kappa 62; Cp 380; }\n"),
        pair.gears, &pair.gearDict, false);
    ASSERT_EQ(m.gears.size(), 2u);
    EXPECT_EQ(m.gears[0].name, "steel");
    EXPECT_EQ(m.gears[0].rho, 7850);
    EXPECT_EQ(m.gears[1].name, "bronze");
    EXPECT_EQ(m.gears[1].kappa, 62);
    EXPECT_FALSE(m.walls);
}

TEST_F(MaterialTest, aGearMayNameTheFilesOwnMaterialByItsName)
{
    const Pair pair("steel");
    const SolidMaterials m = readSolidMaterials(properties("name steel; rho 7850; kappa 46; Cp 470;\n"),
                                                pair.gears, &pair.gearDict, false);
    EXPECT_EQ(m.gears[1].name, "steel");
    EXPECT_EQ(m.gears[1].Cp, 470);
}

TEST_F(MaterialTest, theFilesOwnIsNeededOnlyWhereSomethingTakesIt)
{
    // Every gear names its material, the walls do not conduct: no own one.
    const Pair pair("bronze");
    Dictionary gearDict = pair.gearDict;
    std::vector<Gear> gears = pair.gears;
    gears[0].material = "bronze";
    const auto file = properties("bronze { rho 8800; kappa 62; Cp 380; }\n");
    EXPECT_EQ(readSolidMaterials(file, gears, &gearDict, false).gears[0].name, "bronze");
    // Conducting walls take it, and say so.
    const std::string walls = errorOf([&] { readSolidMaterials(file, gears, &gearDict, true); });
    EXPECT_NE(walls.find("the walls (sphDict's wallHeat conducting) are of the file's own material"),
              std::string::npos) << walls;
    // So does a gear naming none.
    const std::string wheel = errorOf([&] { readSolidMaterials(file, pair.gears, &gearDict, false); });
    EXPECT_NE(wheel.find("gear 'wheel' (it names no material) is of the file's own material"),
              std::string::npos) << wheel;
}

TEST_F(MaterialTest, theWallsAreOfTheFilesOwnMaterial)
{
    const Pair pair("bronze");
    const SolidMaterials m = readSolidMaterials(
        properties("rho 7850; kappa 46; Cp 470;\nbronze { rho 8800; kappa 62; Cp 380; }\n"),
        pair.gears, &pair.gearDict, true);
    ASSERT_TRUE(m.walls);
    EXPECT_EQ(m.walls->kappa, 46);
    EXPECT_EQ(m.walls->name, "gearProperties");  // no name: the file's
}

TEST_F(MaterialTest, refusesANameBothOwnAndASubDictionaryAndBadSubDictionaries)
{
    const Pair pair("steel");
    std::string e = errorOf([&] { readSolidMaterials(
        properties("name steel; rho 7850; kappa 46; Cp 470;\nsteel { rho 8000; kappa 15; Cp 500; }\n"),
        pair.gears, &pair.gearDict, false); });
    EXPECT_NE(e.find("is both the file's own"), std::string::npos) << e;
    e = errorOf([&] { readSolidMaterials(properties("rho 7850; kappa 46; Cp 470;\nbronze { rho 8800; Cp 380; }\n"),
                                         pair.gears, &pair.gearDict, false); });
    EXPECT_NE(e.find("missing required entry 'kappa'"), std::string::npos) << e;
    EXPECT_NE(e.find("bronze"), std::string::npos) << e;
}

TEST_F(MaterialTest, aMaterialNotInTheFileIsReportedAtTheGearsEntryWithTheSolidsOfTheLibrary)
{
    const Pair pair("copper");
    const std::string e = errorOf([&] { readSolidMaterials(properties("rho 7850; kappa 46; Cp 470;\n"),
                                                           pair.gears, &pair.gearDict, false); });
    EXPECT_NE(e.find("system/gearDict"), std::string::npos) << e;
    EXPECT_NE(e.find("material 'copper' is not in"), std::string::npos) << e;
    EXPECT_NE(e.find("solids in etc/materials: aluminium, bronze, stainlessSteel, steel"), std::string::npos) << e;
    EXPECT_EQ(e.find("gearOil"), std::string::npos) << "an oil offered for a solid: " << e;
}

// Every file of the library reads as the material it names, an oil (with a
// viscosity) or a solid, its name its file's, its values physical (none
// doubted as other units).
TEST(MaterialLibrary, everyFileIsAMaterialNamedAsItsFile)
{
    std::size_t oils = 0, solids = 0;
    for (const auto& f : std::filesystem::directory_iterator(etcDirectory()/"materials"))
    {
        const bool fluid = Dictionary::read(f.path()).found("mu");
        // An oil's start temperature is the case's (constant/oilProperties).
        const Material m = fluid ? Material::read(Dictionary::parse("#include \"" + f.path().string()
                                                                    + "\"\nT 293;\n", "oilProperties"),
                                                  "", true)
                                 : Material::read(f.path(), false);
        const std::string file = f.path().filename().string();
        EXPECT_EQ(m.name, file);
        EXPECT_GT(m.rho, 500) << file;
        EXPECT_LT(m.rho, 20000) << file;
        EXPECT_GT(m.kappa, 0) << file;
        EXPECT_GT(m.Cp, 100) << file;
        if (fluid)
        {
            EXPECT_GT(m.mu, 0) << file;
        }
        EXPECT_EQ(otherUnitsDoubt(m, fluid), "") << file;
        ++(fluid ? oils : solids);
    }
    EXPECT_GE(oils, 3u);
    EXPECT_GE(solids, 4u);
}

// Values no gearbox material has are doubted as other units, each with
// what it would be in SI (none of the library's is: above).
TEST(Material, valuesInOtherUnitsAreDoubtedAndTheLibrarysAreNot)
{
    Material oil{"oil", 870, 0.0588, 0.135, 2000, 0, {}, {}, {}};
    EXPECT_EQ(otherUnitsDoubt(oil, true), "");
    oil.mu = 58.8;    // cP
    oil.kappa = 135;  // mW/m/K
    EXPECT_EQ(otherUnitsDoubt(oil, true),
              "oil has a viscosity of 58.8 Pa s, above any gear oil's at a gearbox's temperatures (a few Pa s at "
              "most, cold; in mPa s, cP, it would be 0.0588 Pa s) and a conductivity of 135 W/m/K, above any "
              "oil's (0.1 to 0.2) (in mW/m/K it would be 0.135 W/m/K): its file is in SI units (a dimensionless "
              "case may mean it)");
    Material steel{"steel", 7.85, 0, 46000, 0.47, 0, {}, {}, {}};  // g/cm^3, mW/m/K, kJ/kg/K
    const std::string doubt = otherUnitsDoubt(steel, false);
    for (const char* what : {"a density of 7.85 kg/m^3", ", a heat capacity of 0.47 J/kg/K",
                             " and a conductivity of 46000 W/m/K, above any metal's (silver's 429)"})
    {
        EXPECT_NE(doubt.find(what), std::string::npos) << doubt;
    }
}
