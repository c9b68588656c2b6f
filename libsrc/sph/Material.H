#pragma once
// Material properties of the oil (constant/oilProperties) and of the gears
// (constant/gearProperties). Both files may #includeEtc a material of the
// library in etc/materials/.

#include "dictionary/Dictionary.H"

#include <filesystem>
#include <string>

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
    // Reads constant/oilProperties (fluid = true: mu and T required) or
    // constant/gearProperties (fluid = false).
    static Material read(const std::filesystem::path& file, bool fluid);
};

}  // namespace gearSPH
