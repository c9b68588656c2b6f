#include "sph/Material.H"

#include <algorithm>

namespace gearSPH
{

namespace
{

// A list for a message, "none" when empty.
std::string listedOrNone(const std::vector<std::string>& words)
{
    return words.empty() ? "none" : joined(words);
}

// The library's oils (they have a viscosity) or its solids: what
// #include "$GEARSPH_ETC/materials/NAME" finds.
std::vector<std::string> libraryMaterials(bool fluid)
{
    std::vector<std::string> names;
    std::error_code error;
    for (const auto& f : std::filesystem::directory_iterator(etcDirectory()/"materials", error))
    {
        try
        {
            if (Dictionary::read(f.path()).found("mu") == fluid) names.push_back(f.path().filename().string());
        }
        catch (const FatalError&) {}  // not a material file
    }
    std::sort(names.begin(), names.end());
    return names;
}

// A property every material has, left out: the error says what it is and
// where a whole material comes from.
void requireProperty(const Dictionary& dict, const std::string& key, const std::string& meaning, bool fluid)
{
    if (dict.found(key)) return;
    dict.explainMissing(key, meaning, "give it, or #include a whole material from the library, "
                        "\"$GEARSPH_ETC/materials/NAME\" (" + std::string(fluid ? "oils" : "solids") + ": "
                        + listedOrNone(libraryMaterials(fluid)) + ")");
}

}  // namespace

Material Material::read(const Dictionary& dict, const std::string& fallbackName, bool fluid)
{
    Material m;
    m.name = dict.getOrDefault<std::string>("name", fallbackName);
    requireProperty(dict, "rho", "the density [kg/m^3]", fluid);
    m.rho = dict.getPositive("rho");
    requireProperty(dict, "kappa", "the thermal conductivity [W/m/K]", fluid);
    m.kappa = dict.getPositive("kappa");
    requireProperty(dict, "Cp", "the specific heat capacity [J/kg/K]", fluid);
    m.Cp = dict.getPositive("Cp");
    m.densityWhere = dict.where("rho");
    if (fluid)
    {
        // OpenFOAM's transportProperties give nu; renamed to mu as the
        // spelling check would suggest, it is rho times too small.
        if (dict.found("nu"))
        {
            const double nu = dict.get<double>("nu");
            dict.fail("nu", "gearSPH takes the oil's dynamic viscosity mu [Pa s], not its kinematic nu [m^2/s]",
                      "give mu = rho nu = " + str(m.rho*nu) + " Pa s (rho " + str(m.rho) + " kg/m^3)");
        }
        requireProperty(dict, "mu", "the dynamic viscosity [Pa s]", fluid);
        m.mu = dict.getNonNegative("mu");
        requireProperty(dict, "T", "the oil's temperature at t = 0 [K]", fluid);
        m.T = dict.getTemperature("T");
    }
    // A name from an #included file is that material's (the library's
    // gearOil): what dict's own file writes besides is written over it.
    // (A solid's mu is not looked at: its file's key check refuses it.)
    if (dict.found("name") && dict.where("name").file != dict.file())
    {
        m.included = m.name;
        for (const char* key : {"rho", "mu", "kappa", "Cp"})
        {
            if ((fluid || std::string(key) != "mu") && dict.where(key).file == dict.file())
            {
                m.givenOver.push_back(key);
            }
        }
    }
    return m;
}

std::string otherUnitsDoubt(const Material& m, bool fluid)
{
    std::vector<std::string> doubts;
    if (m.rho < 100)
    {
        doubts.push_back("a density of " + str(m.rho) + " kg/m^3, below any liquid's or solid's (in g/cm^3 it "
                         "would be " + str(m.rho*1000) + " kg/m^3)");
    }
    if (m.Cp < 50)
    {
        doubts.push_back("a heat capacity of " + str(m.Cp) + " J/kg/K, below any liquid's or solid's (lead's 128; "
                         "in kJ/kg/K it would be " + str(m.Cp*1000) + " J/kg/K)");
    }
    if (fluid && m.mu > 20)
    {
        doubts.push_back("a viscosity of " + str(m.mu) + " Pa s, above any gear oil's at a gearbox's temperatures "
                         "(a few Pa s at most, cold; in mPa s, cP, it would be " + str(m.mu/1000) + " Pa s)");
    }
    const double mostKappa = fluid ? 10 : 500;
    if (m.kappa > mostKappa)
    {
        doubts.push_back("a conductivity of " + str(m.kappa) + " W/m/K, above any "
                         + (fluid ? std::string("oil's (0.1 to 0.2)") : std::string("metal's (silver's 429)"))
                         + " (in mW/m/K it would be " + str(m.kappa/1000) + " W/m/K)");
    }
    if (doubts.empty()) return "";
    std::string list = doubts.back();
    if (doubts.size() > 1)
    {
        doubts.pop_back();
        list = joined(doubts) + " and " + list;
    }
    return m.name + " has " + list + ": its file is in SI units (a dimensionless case may mean it)";
}

std::string describe(const Material& m, bool fluid)
{
    std::string text = m.name + " (rho " + str(m.rho) + " kg/m^3";
    if (fluid) text += ", mu " + str(m.mu) + " Pa s, nu " + str(m.mu/m.rho) + " m^2/s";
    text += ", kappa " + str(m.kappa) + " W/m/K, Cp " + str(m.Cp) + " J/kg/K";
    if (!m.givenOver.empty()) text += "; " + joined(m.givenOver) + " given over " + m.included + "'s";
    return text + ")";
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
        // Gears name it by its key: `bronze { #include "$GEARSPH_ETC/materials/steel" }`
        // is bronze, whatever the included file calls itself.
        named.back().name = key;
        sub.rejectUnknownKeys();
    }
    // The file's own material, where something takes it (or it is written).
    const auto namesNone = std::find_if(gears.begin(), gears.end(),
                                        [](const Gear& g) { return g.material.empty(); });
    const bool ownWritten = dict.found("rho") || dict.found("kappa") || dict.found("Cp")
                         || dict.found("name");
    if (!ownWritten && (wallsConduct || namesNone != gears.end()))
    {
        const std::string who = wallsConduct ? std::string("the walls (sphDict's wallHeat conducting) are")
                                             : "gear '" + namesNone->name + "' (it names no material) is";
        dict.fail("rho", who + " of the file's own material, but " + gearProperties.string()
                  + " gives none (its rho, kappa and Cp)",
                  "give it, e.g. #include \"$GEARSPH_ETC/materials/steel\" at the top");
    }
    std::optional<Material> own;
    if (ownWritten) own = Material::read(dict, gearProperties.filename().string(), false);
    dict.rejectUnknownKeys();
    if (own && dict.isDict(own->name))
    {
        dict.fail("name", "material '" + own->name + "' is both the file's own (its name) and a "
                  "sub-dictionary of " + gearProperties.string() + ": a gear naming it would be ambiguous",
                  "rename one of them");
    }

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
            const std::string nearest = Dictionary::nearest(g.material, names);
            if (!gearDict) throw FatalError("gear '" + g.name + "': no material '" + g.material + "'");
            gearDict->subDict("gears").subDict(g.name).fail("material",
                "gear '" + g.name + "': material '" + g.material + "' is not in "
                + gearProperties.string() + " (it has " + listedOrNone(names) + ")",
                !nearest.empty() ? "did you mean '" + nearest + "'?"
                : "add it there as " + g.material + " { rho ...; kappa ...; Cp ...; }, or as "
                  + g.material + " { #include \"$GEARSPH_ETC/materials/NAME\" } (solids in etc/materials: "
                  + listedOrNone(libraryMaterials(false)) + ")");
        }
    }
    return materials;
}

}  // namespace gearSPH
