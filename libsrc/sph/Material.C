#include "sph/Material.H"

namespace gearSPH
{

Material Material::read(const std::filesystem::path& file, bool fluid)
{
    const Dictionary dict = Dictionary::read(file);
    Material m;
    m.name = dict.getOrDefault<std::string>("name", file.filename().string());
    m.rho = dict.getPositive("rho");
    m.kappa = dict.getPositive("kappa");
    m.Cp = dict.getPositive("Cp");
    if (fluid)
    {
        m.mu = dict.getNonNegative("mu");
        m.T = dict.getPositive("T");
    }
    dict.rejectUnknownKeys();
    return m;
}

}  // namespace gearSPH
