#include "sph/Material.H"

#include <algorithm>

namespace gearSPH
{

Material Material::read(const Dictionary& dict, const std::string& fallbackName, bool fluid)
{
    Material m;
    m.name = dict.getOrDefault<std::string>("name", fallbackName);
    m.rho = dict.getPositive("rho");
    m.kappa = dict.getPositive("kappa");
    m.Cp = dict.getPositive("Cp");
    if (fluid)
    {
        m.mu = dict.getNonNegative("mu");
        m.T = dict.getPositive("T");
    }
    return m;
}

Material Material::read(const std::filesystem::path& file, bool fluid)
{
    const Dictionary dict = Dictionary::read(file);
    const Material m = read(dict, file.filename().string(), fluid);
    dict.rejectUnknownKeys();
    return m;
}

SolidMaterials readSolidMaterials(const std::filesystem::path& gearProperties,
                                  const std::vector<Gear>& gears, const Dictionary* gearDict,
                                  bool wallsConduct)
{
    const Dictionary dict = Dictionary::read(gearProperties);
    // Named materials: every sub-dictionary, read (and checked) whether a
    // gear names it or not.
    std::vector<Material> named;
    for (const std::string& key : dict.subDictKeys())
    {
        const Dictionary sub = dict.subDict(key);
        named.push_back(Material::read(sub, key, false));
        // Gears name it by its key: `bronze { #includeEtc "materials/steel" }`
        // is bronze, whatever the included file calls itself.
        named.back().name = key;
        sub.rejectUnknownKeys();
    }
    // The file's own material, where something takes it (or it is written).
    const bool ownNeeded = wallsConduct
        || std::any_of(gears.begin(), gears.end(), [](const Gear& g) { return g.material.empty(); });
    const bool ownWritten = dict.found("rho") || dict.found("kappa") || dict.found("Cp")
                         || dict.found("name");
    std::optional<Material> own;
    if (ownNeeded || ownWritten) own = Material::read(dict, gearProperties.filename().string(), false);
    dict.rejectUnknownKeys();

    SolidMaterials materials;
    if (wallsConduct) materials.walls = own;
    for (const Gear& g : gears)
    {
        if (g.material.empty())
        {
            materials.gears.push_back(*own);
            continue;
        }
        const auto it = std::find_if(named.begin(), named.end(),
                                     [&](const Material& m) { return m.name == g.material; });
        if (it != named.end()) materials.gears.push_back(*it);
        else if (own && own->name == g.material) materials.gears.push_back(*own);
        else
        {
            std::vector<std::string> names;
            for (const Material& m : named) names.push_back(m.name);
            if (own) names.push_back(own->name);
            std::string listed;
            for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
            const std::string nearest = Dictionary::nearest(g.material, names);
            std::vector<std::string> inLibrary;  // what #includeEtc "materials/..." finds
            std::error_code error;
            for (const auto& f : std::filesystem::directory_iterator(etcDirectory()/"materials", error))
            {
                inLibrary.push_back(f.path().filename().string());
            }
            std::sort(inLibrary.begin(), inLibrary.end());
            std::string library;
            for (const std::string& n : inLibrary) library += (library.empty() ? "" : ", ") + n;
            if (!gearDict) throw FatalError("gear '" + g.name + "': no material '" + g.material + "'");
            const Dictionary gearEntry = gearDict->subDict("gears").subDict(g.name);
            gearEntry.fail("material", "gear '" + g.name + "': material '" + g.material + "' is not in "
                           + gearProperties.string() + " (it has "
                           + (listed.empty() ? std::string("none") : listed) + ")",
                           !nearest.empty() ? "did you mean '" + nearest + "'?"
                           : "add it there as " + g.material + " { rho ...; kappa ...; Cp ...; }, "
                             "or as " + g.material + " { #includeEtc \"materials/NAME\" } (etc/materials has: "
                             + (library.empty() ? std::string("none") : library) + ")");
        }
    }
    return materials;
}

}  // namespace gearSPH
