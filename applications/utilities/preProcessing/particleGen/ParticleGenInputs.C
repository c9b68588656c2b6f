#include "ParticleGenInputs.H"

#include "dictionary/FatalError.H"
#include "geometry/Lattice.H"
#include "sph/Scene.H"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

#include <unistd.h>

namespace gearSPH::particleGen
{

namespace
{

namespace fs = std::filesystem;

// A file in system/ named nearly as jetDict (jetdict, jetDict.txt): where
// a case has no jet, the one its author meant; "" if none.
std::string jetDictNearMiss(const Case& run)
{
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(run.system(""), ec))
    {
        const std::string name = entry.path().filename().string();
        std::string lower = name;
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
        if (name != "jetDict" && (lower.rfind("jetdict", 0) == 0 || !Dictionary::nearest(name, {"jetDict"}).empty()))
        {
            return "; system/" + name + " is not read: a jet is read from system/jetDict";
        }
    }
    return "";
}

// The jet: a system/jetDict makes the fluid, so neither tank nor regions
// are needed.
Layout readLayout(const Dictionary& d, const Case& run)
{
    const bool hasJet = fs::exists(run.system("jetDict"));
    Layout l;
    l.dx = d.getPositive("dx");                                  // [m]
    if (d.found("tank"))
    {
        l.tank = true;
        const Dictionary tank = d.subDict("tank");
        l.width = tank.getPositive("width");                     // [m] inside, from x = 0
        l.height = tank.getPositive("height");                   // [m] inside, from y = 0
        if (tank.found("wallTemperature"))
        {
            l.wallTemperature = tank.getTemperature("wallTemperature");  // [K]
        }
    }
    std::optional<Dictionary> pool;
    if (d.found("pool"))
    {
        pool = d.subDict("pool");
        l.depth = pool->getPositive("depth");                    // [m] from the tank bottom
    }
    l.clearance = d.getOrDefault<double>("clearance", l.dx);     // [m]
    // Distances of about dx: much more keeps the oil off the walls and the
    // gears, and empties the pool (clearance 0.1 m at dx 4 mm laid 79 of
    // its 5,000 particles).
    auto aboutDx = [&](const char* key, double value, double byDefault, const std::string& meant)
    {
        if (!(value >= 0)) d.fail(key, "'" + std::string(key) + "' must not be negative, got " + str(value));
        if (value > 2*l.dx)
        {
            d.fail(key, "'" + std::string(key) + "' " + str(value) + " m is " + str(value/l.dx, 3)
                   + " dx: no oil would be laid within it of every " + meant,
                   "it is meant as about dx (its default here " + str(byDefault) + " m), at most 2 dx; it is in "
                   "metres");
        }
    };
    aboutDx("clearance", l.clearance, l.dx, "wall and jet particle");
    // A gear's outer surface layer lies dx/2 inside its outline and fluid
    // starts at least dx/2 outside it: a clearance just under dx keeps the
    // fluid's lattice sites along a curved surface.
    const double gearClearanceByDefault = d.found("clearance") ? l.clearance : 0.9*l.dx;
    l.gearClearance = d.getOrDefault<double>("gearClearance", gearClearanceByDefault);  // [m]
    aboutDx("gearClearance", l.gearClearance, gearClearanceByDefault, "gear particle");
    if (d.found("regions")) l.regions = readRegions(d, l.dx);
    // Unknown keys first: a misspelt 'tank' is named as such, not reported
    // as a pool without a tank.
    d.rejectUnknownKeys();
    if (pool && !l.tank)
    {
        d.fail("pool", "a pool needs the tank: it fills the tank's width up to 'depth'",
               "add tank { width ...; height ...; }, or lay the fluid out as a box in 'regions'");
    }
    if (pool && *l.depth > l.height)
    {
        pool->fail("depth", "the pool (depth " + str(*l.depth) + " m) is deeper than the tank (height "
                   + str(l.height) + " m)", "the tank is open at the top, so its height bounds the pool");
    }
    if (!l.tank && l.regions.empty() && !hasJet)
    {
        d.fail("tank", "system/particleGenDict has neither 'tank' nor 'regions', and there is no "
               "system/jetDict: there is nothing to hold or make fluid",
               "add tank { width ...; height ...; } (with pool { depth ...; }), or "
               "regions { name { kind fluid; shape box; min (...); max (...); } }, or a jet"
               + jetDictNearMiss(run));
    }
    const bool fluidRegion = std::any_of(l.regions.begin(), l.regions.end(),
                                         [](const Region& r) { return r.kind == RegionKind::fluid; });
    // (Regions of walls alone are laid for themselves: a solid's layout.)
    if (l.tank && !pool && !fluidRegion && !hasJet)
    {
        d.fail("tank", "there would be no oil: the tank has no pool, system/particleGenDict no fluid region, "
               "and there is no system/jetDict" + jetDictNearMiss(run),
               "add pool { depth ...; } (the oil's depth in the tank), a fluid region, or a jet in "
               "system/jetDict");
    }
    return l;
}

// The gear's sub-dictionary entry that placed it: for errors about where it is.
SourceLocation placeOf(const Dictionary& gearDict, const Gear& g)
{
    const Dictionary d = gearDict.subDict("gears").subDict(g.name);
    for (const char* key : {"centreDistance", "centre", "meshWith"})
    {
        if (d.found(key)) return d.where(key);
    }
    return d.where(g.name);
}

// The particles these settings make, at most (the tank's walls and pool,
// the regions, the gears' tip discs and the jet column, each of dx^2 a
// particle), against what this machine's memory holds in the solver (under
// 1 KiB a particle): refused before any is made. A dx of 1e-12 m ran for
// minutes, a tank 10^12 m wide failed in vector::reserve.
void refuseMoreParticlesThanMemory(const Layout& layout, int wallLayers, const std::vector<Gear>& gears,
                                   const std::optional<Jet>& jet, const Dictionary& genDict)
{
    const double dx = layout.dx;
    std::map<std::string, double> area;  // [m^2] by what fills it
    if (layout.tank)
    {
        const double wall = wallLayers*dx;
        area["tank walls"] = (layout.width + 2*wall)*(layout.height + wall) - layout.width*layout.height;
        if (layout.depth) area["pool"] = layout.width*std::min(*layout.depth, layout.height);
    }
    for (const Region& r : layout.regions)
    {
        area["regions"] += r.shape == RegionShape::box
            ? (r.max[0] - r.min[0])*(r.max[1] - r.min[1])
            : pi*(r.outerRadius*r.outerRadius - r.innerRadius*r.innerRadius);
    }
    for (const Gear& g : gears) area["gears"] += pi*g.shape.tipRadius()*g.shape.tipRadius();
    if (jet) area["jet"] = jet->width*jet->length;
    double particles = 0;
    std::string parts;
    for (const auto& [what, a] : area)
    {
        particles += a/(dx*dx);
        parts += (parts.empty() ? "" : ", ") + what + " " + str(a/(dx*dx), 3);
    }
    const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES))*::sysconf(_SC_PAGE_SIZE);
    const double most = memory/1024;
    if (!(particles > most)) return;
    // A tank larger than any gearbox's (100 m: a size given in mm, or a
    // height of 1e30) is what is off, not dx.
    std::string key = "dx";
    if (layout.tank && std::max(layout.width, layout.height) > 100)
    {
        key = layout.height > layout.width ? "tank/height" : "tank/width";
    }
    const bool tankOff = key != "dx";
    genDict.fail(key, (tankOff ? "the tank, " + str(layout.width) + " x " + str(layout.height) + " m, at dx = "
                                 : "dx = ") + str(dx) + " m makes up to " + str(particles, 3) + " particles ("
                 + parts + "): more than this machine's " + str(memory/(1u << 30), 3)
                 + " GiB of memory holds in the solver, about " + str(most, 3) + " at 1 KiB each",
                 tankOff ? "the tank's width and height are in metres (a gearbox's sump is under a few)"
                         : "raise dx (the count goes as 1/dx^2), or make the tank, regions or gears smaller");
}

// value rounded down to `digits` significant digits: the largest dx a
// hint may give, which the check it answers then takes.
double roundedDown(double value, int digits)
{
    const double unit = std::pow(10.0, std::floor(std::log10(value)) - digits + 1);
    return std::floor(value/unit*(1 + 1e-12))*unit;
}

void checkGears(const std::vector<Gear>& gears, const Layout& layout,
                const Dictionary& genDict, const Dictionary& gearDict)
{
    // At least 3 across, within round-off (0.006/0.002 may be 2.9999999999999996).
    const double fewest = 3*(1 - 1e-9);
    for (const Gear& g : gears)
    {
        // A tooth needs a few particles across it to exist in the fluid's
        // eyes; 3 across the pitch-circle thickness is the least.
        const double thickness = g.shape.toothThicknessAtRadius(g.shape.pitchRadius());
        if (!g.shape.isCylinder() && thickness/layout.dx < fewest)
        {
            genDict.fail("dx", "dx = " + str(layout.dx) + " m is too coarse for gear '" + g.name
                         + "': " + str(thickness/layout.dx, 3) + " particles across its teeth ("
                         + str(thickness*1e3, 4) + " mm thick on the pitch circle), at least 3 are needed",
                         "use dx <= " + str(roundedDown(thickness/3, 3)) + " m");
        }
        // A cylinder too: one narrower than 3 dx across lays a particle or
        // two, or none (its surface layer lies within 0.48 dx of the edge).
        const double diameter = 2*g.shape.tipRadius();
        if (g.shape.isCylinder() && diameter/layout.dx < fewest)
        {
            gearDict.subDict("gears").subDict(g.name).fail("radius", "cylinder '" + g.name + "' is "
                + str(diameter) + " m across: " + str(diameter/layout.dx, 3) + " particles at dx = "
                + str(layout.dx) + " m, at least 3 are needed, as across a tooth",
                "give radius " + str(1.5*layout.dx) + " or more, or dx <= " + str(roundedDown(diameter/3, 3))
                + " m in system/particleGenDict");
        }
        // So does a rim, or it is a ring of particles with the hollow
        // inside it showing through to the oil's kernel.
        if (g.rimThickness > 0 && g.rimThickness/layout.dx < fewest)
        {
            gearDict.subDict("gears").subDict(g.name).fail("rim", "the rim of gear '" + g.name + "' is "
                + str(g.rimThickness) + " m thick below its root circle: " + str(g.rimThickness/layout.dx, 3)
                + " particles at dx = " + str(layout.dx) + " m, at least 3 are needed, as across a tooth",
                "give rim " + str(3*layout.dx) + " or more (rim 0 makes a full disc), or dx <= "
                + str(roundedDown(g.rimThickness/3, 3)) + " m in system/particleGenDict");
        }
        if (!layout.tank) continue;
        const double ra = g.shape.tipRadius();
        std::string side;
        if (g.centre[0] - ra < 0) side = "left wall (x = 0)";
        else if (g.centre[0] + ra > layout.width) side = "right wall (x = " + str(layout.width) + " m)";
        else if (g.centre[1] - ra < 0) side = "tank bottom (y = 0)";
        if (!side.empty())
        {
            throw FatalError("gear '" + g.name + "' (tip radius " + str(ra) + " m, centre "
                             + str(g.centre) + ") overlaps the " + side
                             + " of the tank in system/particleGenDict",
                             placeOf(gearDict, g),
                             "move the gear or widen the tank; the tank's inside is [0, width] x [0, height]");
        }
    }
}

void checkJet(const Jet& jet, const Dictionary& jetDict, const Layout& layout)
{
    const double dx = layout.dx;
    if (jetColumnRows(jet, dx) < jet.inletRows)
    {
        jetDict.fail("length", "the jet column (" + std::to_string(jetColumnRows(jet, dx))
                     + " rows of dx = " + str(dx) + " m) is shorter than its inlet zone ("
                     + std::to_string(jet.inletRows) + " rows)",
                     "make length at least inletRows x dx = " + str(jet.inletRows*dx) + " m");
    }
    // A jet wider than the tank is across, whichever way it points, is in
    // other units (15 for 15 mm laid 7,500 particles across).
    if (layout.tank && jet.width > std::max(layout.width, layout.height))
    {
        jetDict.fail("width", "the jet is " + str(jet.width) + " m wide, wider than the tank ("
                     + str(layout.width) + " x " + str(layout.height) + " m in system/particleGenDict)",
                     "jetDict's width is in metres: " + str(jet.width) + " mm would be "
                     + str(jet.width/1000) + " m");
    }
    // As a tooth, a column needs a few particles across to be one in the
    // kernel's eyes.
    if (jetRowParticles(jet, dx) < 3)
    {
        // Whole particles across: width/dx >= 2.5 lays 3.
        jetDict.fail("width", "the jet is laid " + std::to_string(jetRowParticles(jet, dx))
                     + " particles wide (width " + str(jet.width) + " m at dx = " + str(dx)
                     + " m), at least 3 are needed",
                     "make width at least 2.5 dx = " + str(2.5*dx) + " m, or dx at most "
                     + str(jet.width/2.5*(1 - 1e-6)) + " m in system/particleGenDict");
    }
}

}  // namespace

ParticleGenInputs readParticleGenInputs(const Case& run)
{
    ParticleGenInputs in(Dictionary::read(run.system("particleGenDict")));
    in.layout = readLayout(in.genDict, run);
    if (fs::exists(run.system("sphDict")))
    {
        in.sphDict = Dictionary::read(run.system("sphDict"));
        in.hOverDx = SphParameters::readHOverDx(*in.sphDict);  // (its default logged with particleGen's)
        in.periodicity = SphParameters::read(run.system("sphDict")).periodicity;  // and the solver's checks
    }
    in.wallLayers = wallLayers(in.hOverDx);

    in.oil = Material::read(run.constant("oilProperties"), true);
    if (fs::exists(run.constant("g"))) readGravity(run);  // checked here, as sphDict is

    for (const Region& r : in.layout.regions)
    {
        if (!r.pressure) continue;
        const std::string why = "region '" + r.name + "' of system/particleGenDict has a "
            + r.pressure->describe() + ": its density comes from the Tait equation of state "
            "rho = rho0 (1 + 7 p/(rho0 c0^2))^(1/7), which needs the speed of sound c0";
        const std::string hint = "set c0 [m/s] in system/sphDict (e.g. c0 10;), the value the "
            "solver will use; c0Factor alone is not enough here";
        if (!in.sphDict)
        {
            throw FatalError("there is no system/sphDict, but " + why,
                             in.genDict.subDict("regions").subDict(r.name).where("pressure"), hint);
        }
        if (!in.sphDict->found("c0")) in.sphDict->fail("c0", "system/sphDict has no 'c0', but " + why, hint);
        in.eos = TaitEquationOfState{in.oil.rho, in.sphDict->getPositive("c0")};
        break;
    }

    if (fs::exists(run.system("gearDict")))
    {
        in.gearDict = Dictionary::read(run.system("gearDict"));
        in.gears = readGears(*in.gearDict);
        // The walls are lattice of the oil's density here, whatever
        // sphDict's wallHeat: their material is the solver's.
        in.gearMaterials = readSolidMaterials(run.constant("gearProperties"), in.gears, &*in.gearDict, false).gears;
        checkGears(in.gears, in.layout, in.genDict, *in.gearDict);
    }

    if (fs::exists(run.system("jetDict")))
    {
        in.jetDict = Dictionary::read(run.system("jetDict"));
        in.jet = readJet(*in.jetDict);
        checkJet(*in.jet, *in.jetDict, in.layout);
    }

    refuseMoreParticlesThanMemory(in.layout, in.wallLayers, in.gears, in.jet, in.genDict);

    if (fs::exists(run.system("controlDict")))
    {
        in.control = ControlDict::read(run.dir());
        in.writeOptions.format = in.control->writeFormat;
        in.writeOptions.precision = in.control->writePrecision;
    }
    return in;
}

}  // namespace gearSPH::particleGen
