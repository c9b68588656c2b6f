#pragma once
// Material properties of the oil (constant/oilProperties) and of the solids
// (constant/gearProperties). Both files may #include a material of the
// library in etc/materials/ ("$GEARSPH_ETC/materials/NAME").

#include "dictionary/Dictionary.H"
#include "geometry/GearTrain.H"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gearSPH
{

struct Material
{
    std::string name;       // 'name' entry, or the file name
    double rho = 0;         // rho    [kg/m^3]  density (rest density for the oil)
    double mu = 0;          // mu     [Pa s]    dynamic viscosity (fluids only)
    double kappa = 0;       // kappa  [W/m/K]   thermal conductivity
    double Cp = 0;          // Cp     [J/kg/K]  specific heat capacity
    double T = 0;           // T      [K]       start temperature (oil); gears
                            //                   take theirs from gearDict
    SourceLocation densityWhere;  // its rho entry, for errors about the density
    // The properties its own file writes over those of a material it
    // #includes (the library's gearOil, then mu), and that material's
    // name, for the log.
    std::vector<std::string> givenOver;
    std::string included;
    // Reads constant/oilProperties (fluid = true: mu and T required); every
    // other key is an error.
    static Material read(const std::filesystem::path& file, bool fluid);
    // The material entries of dict (rho, kappa, Cp, and name, else
    // fallbackName); leaves dict's other keys to its reader.
    static Material read(const Dictionary& dict, const std::string& fallbackName, bool fluid);
};

// For the log: "gearOil (rho 800 kg/m^3, mu 0.01 Pa s, nu 1.25e-05 m^2/s,
// kappa 0.14 W/m/K, Cp 1900 J/kg/K)", with "; mu given over gearOil's"
// where its file wrote over the material it includes; a solid's (fluid
// false) without mu and nu.
std::string describe(const Material& m, bool fluid);

// What in m looks like other units than its file's SI (a density under
// 100 kg/m^3: g/cm^3; a Cp under 50 J/kg/K: kJ/kg/K; a fluid's mu over
// 20 Pa s: mPa s; a kappa over 10 W/m/K for a fluid, 500 for a solid:
// mW/m/K), for the log's warning; "" where nothing does. Not refused: the
// dimensionless validation cases take rho 1 and Cp 1 on purpose.
std::string otherUnitsDoubt(const Material& m, bool fluid);

// The solids' materials, from constant/gearProperties: its own entries (rho,
// kappa, Cp) are the material of the walls that conduct and of every gear
// that names none; a gear's `material NAME;` in gearDict names one of its
// sub-dictionaries (`NAME { #include "$GEARSPH_ETC/materials/NAME" }`) or its own
// material by its name.
struct SolidMaterials
{
    std::vector<Material> gears;   // by body id
    std::optional<Material> walls; // wallsConduct only
};
// gearDict: where the gears were read (their 'material' is reported there);
// nullptr without gears. Throws FatalError naming the file, line and key.
SolidMaterials readSolidMaterials(const std::filesystem::path& gearProperties,
                                  const std::vector<Gear>& gears, const Dictionary* gearDict,
                                  bool wallsConduct);

}  // namespace gearSPH
