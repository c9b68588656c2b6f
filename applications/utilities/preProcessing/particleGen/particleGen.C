// particleGen: the particles of a case at t = 0 (design.md §3), from
//   system/particleGenDict  spacing dx, tank (optional), pool depth,
//                           clearance, gearClearance, regions (optional,
//                           geometry/Region.H)
//   system/gearDict         the gears (when present)
//   system/jetDict          the jet (when present)
//   system/sphDict          hOverDx: the wall layers fill the kernel support,
//                           the gears' surface layers fill it and one more;
//                           c0 only when a region has a pressure field
//                           (the rest checked as the solver reads it)
//   constant/oilProperties, constant/gearProperties
// and written to the 0/ time folder, in this order:
//   walls  Kind::wall,  body -1, rho0 of the oil, mass rho0 dx^2, the tank's
//          wallTemperature (default the oil's T)
//   gears  Kind::gear,  body = gear index, rho_gear, mass rho_gear A (A: the
//          particle's area share), gear's T, velocity Omega(0) x (x - X); laid
//          out in surface layers that follow the outline and the bore, with
//          a lattice inside (geometry/GearParticles.H)
//   jet    Kind::fluid, body -1, rho0, mass rho0 dx^2, jet's T and velocity
//   regions, in file order: Kind::fluid or Kind::wall, body -1, mass rho A
//          (A: the site's area), the region's velocity and T (default the
//          oil's); rho = rho0, or for fluid with a pressure field the Tait
//          density of that pressure (c0 from sphDict)
//   pool   Kind::fluid, body -1, rho0, mass rho0 dx^2, oil's T, at rest
// Pool and region fluid keep `clearance` (default dx) from every tank wall
// and jet particle, `gearClearance` (default 0.9 dx, or clearance when only
// that is given) from every gear particle, and dx/2 from every gear's
// outline (the outer surface layer lies dx/2 inside it): a pool site
// outside a gear but nearer than dx/2 to its outline is moved out to dx/2
// along the normal (it stands for its cell of oil). The pool keeps
// `clearance` from region particles too. A region's site within dx/2 of a
// particle made before it (walls, gears, jet, earlier regions) is left
// empty, so that regions may be written overlapping.

#include "case/Case.H"
#include "case/ControlDict.H"
#include "dictionary/Dictionary.H"
#include "dictionary/FatalError.H"
#include "geometry/GearParticles.H"
#include "geometry/GearTrain.H"
#include "geometry/Jet.H"
#include "geometry/Lattice.H"
#include "geometry/PointGrid.H"
#include "geometry/Region.H"
#include "particles/FieldIO.H"
#include "particles/ParticleSet.H"
#include "sph/Equations.H"
#include "sph/Material.H"
#include "sph/ParticlePacking.H"
#include "sph/Scene.H"
#include "sph/SphParameters.H"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

using namespace gearSPH;

namespace
{

namespace fs = std::filesystem;

constexpr double pi = 3.14159265358979323846;

// What particleGenDict asks for.
struct Layout
{
    double dx = 0;                  // [m] lattice spacing
    bool tank = false;              // a tank is given
    double width = 0, height = 0;   // [m] tank inside
    std::optional<double> wallTemperature;  // [K] of the tank walls; default the oil's
    std::optional<double> depth;    // [m] pool
    double clearance = 0;           // [m] fluid to wall, jet (and region) particles
    double gearClearance = 0;       // [m] fluid to gear particles
    std::vector<Region> regions;    // in file order
};

void warn(const SourceLocation& where, const std::string& message, const std::string& hint = {})
{
    std::cerr << FatalError(message, where, hint).reportAs("--> gearSPH WARNING") << std::endl;
}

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
            throw FatalError("gear '" + g.name + "' (tip radius " + str(ra) + " m, centre ("
                             + str(g.centre[0]) + " " + str(g.centre[1]) + ")) overlaps the " + side
                             + " of the tank in system/particleGenDict",
                             placeOf(gearDict, g),
                             "move the gear or widen the tank; the tank's inside is [0, width] x [0, height]");
        }
    }
}

// The particles of one region, appended with their kind's properties.
void addAll(ParticleSet& particles, const std::vector<Vector2>& points, const Vector2& velocity,
            double rho, double T, double mass, Kind kind, int body)
{
    for (const Vector2& x : points) particles.add(x, velocity, rho, T, mass, kind, body);
}

std::string timeList(const std::vector<TimeDirectory>& times)
{
    std::string list;
    int shown = 0;
    for (const TimeDirectory& t : times)
    {
        if (shown == 5) { list += ", ..."; break; }
        list += (list.empty() ? "" : ", ") + t.name;
        ++shown;
    }
    return list;
}

void printDefaults(const Dictionary& d)
{
    for (const std::string& line : d.defaultsUsed())
    {
        std::cout << "    default " << line << "\n";
    }
}

}  // namespace

int main(int argc, char* argv[])
{
    return runGuarded([&]
    {
        ApplicationInfo info{"particleGen",
            "Particles of the tank, gears, oil pool, jet and regions at t = 0, written to 0/"};
        info.extra.add_options()
            ("overwrite", "write 0/ even when the case has later time folders (they are kept)");
        const auto run = Case::fromCommandLine(argc, argv, std::move(info));
        if (!run) return 0;
        const bool overwrite = run->options().count("overwrite") > 0;

        // Later time folders were computed from the present 0/: a new 0/
        // would silently disagree with them (design.md §4).
        std::vector<TimeDirectory> later;
        for (const TimeDirectory& t : run->times())
        {
            if (t.value > 0) later.push_back(t);
        }
        if (!later.empty() && !overwrite)
        {
            throw FatalError("the case " + fs::absolute(run->dir()).lexically_normal().string()
                             + " has time folders after 0 ("
                             + timeList(later) + "), computed from the present 0/; a new 0/ would "
                             "not match them, and gearSPHFoam (startFrom latestTime) would carry on "
                             "from them as if nothing had changed",
                             {},
                             "remove them first (./Allclean, or rm -r " + later.front().name
                             + " ...), or run particleGen -overwrite to write 0/ and keep them");
        }

        const Dictionary genDict = Dictionary::read(run->system("particleGenDict"));
        const Layout layout = readLayout(genDict, *run);
        const double dx = layout.dx;

        // hOverDx (the walls' depth) and c0 (a region's pressure) are
        // particleGen's; the rest is the solver's, but read and checked as
        // it reads them, so that a misspelt kernel or wallHeat stops here,
        // not after the particles are laid.
        double hOverDx = SphParameters{}.hOverDx;
        std::optional<Dictionary> sphDict;
        Periodicity periodicity;
        if (fs::exists(run->system("sphDict")))
        {
            sphDict = Dictionary::read(run->system("sphDict"));
            hOverDx = SphParameters::readHOverDx(*sphDict);  // (its default logged with particleGen's)
            periodicity = SphParameters::read(run->system("sphDict")).periodicity;  // and the solver's checks
        }
        const int layers = wallLayers(hOverDx);

        const Material oil = Material::read(run->constant("oilProperties"), true);
        if (fs::exists(run->constant("g"))) readGravity(*run);  // checked here, as sphDict is

        // A region's pressure field sets its density by the solver's Tait
        // equation of state, whose c0 particleGen cannot guess.
        std::optional<TaitEquationOfState> eos;
        for (const Region& r : layout.regions)
        {
            if (!r.pressure) continue;
            const std::string why = "region '" + r.name + "' of system/particleGenDict has a "
                + r.pressure->describe() + ": its density comes from the Tait equation of state "
                "rho = rho0 (1 + 7 p/(rho0 c0^2))^(1/7), which needs the speed of sound c0";
            const std::string hint = "set c0 [m/s] in system/sphDict (e.g. c0 10;), the value the "
                "solver will use; c0Factor alone is not enough here";
            if (!sphDict)
            {
                throw FatalError("there is no system/sphDict, but " + why,
                                 genDict.subDict("regions").subDict(r.name).where("pressure"), hint);
            }
            if (!sphDict->found("c0")) sphDict->fail("c0", "system/sphDict has no 'c0', but " + why, hint);
            eos = TaitEquationOfState{oil.rho, sphDict->getPositive("c0")};
            break;
        }

        std::vector<Gear> gears;
        std::optional<Dictionary> gearDict;
        std::vector<Material> gearMaterials;  // by body id
        if (fs::exists(run->system("gearDict")))
        {
            gearDict = Dictionary::read(run->system("gearDict"));
            gears = readGears(*gearDict);
            // The walls are lattice of the oil's density here, whatever
            // sphDict's wallHeat: their material is the solver's.
            gearMaterials = readSolidMaterials(run->constant("gearProperties"), gears, &*gearDict, false).gears;
            checkGears(gears, layout, genDict, *gearDict);
        }

        std::optional<Jet> jet;
        std::optional<Dictionary> jetDict;
        if (fs::exists(run->system("jetDict")))
        {
            jetDict = Dictionary::read(run->system("jetDict"));
            jet = readJet(*jetDict);
            if (jetColumnRows(*jet, dx) < jet->inletRows)
            {
                jetDict->fail("length", "the jet column (" + std::to_string(jetColumnRows(*jet, dx))
                              + " rows of dx = " + str(dx) + " m) is shorter than its inlet zone ("
                              + std::to_string(jet->inletRows) + " rows)",
                              "make length at least inletRows x dx = " + str(jet->inletRows*dx) + " m");
            }
            // A jet wider than the tank is across, whichever way it points,
            // is in other units (15 for 15 mm laid 7,500 particles across).
            if (layout.tank && jet->width > std::max(layout.width, layout.height))
            {
                jetDict->fail("width", "the jet is " + str(jet->width) + " m wide, wider than the tank ("
                              + str(layout.width) + " x " + str(layout.height) + " m in system/particleGenDict)",
                              "jetDict's width is in metres: " + str(jet->width) + " mm would be "
                              + str(jet->width/1000) + " m");
            }
            // As a tooth, a column needs a few particles across to be one
            // in the kernel's eyes.
            if (jetRowParticles(*jet, dx) < 3)
            {
                // Whole particles across: width/dx >= 2.5 lays 3.
                jetDict->fail("width", "the jet is laid " + std::to_string(jetRowParticles(*jet, dx))
                              + " particles wide (width " + str(jet->width) + " m at dx = " + str(dx)
                              + " m), at least 3 are needed",
                              "make width at least 2.5 dx = " + str(2.5*dx) + " m, or dx at most "
                              + str(jet->width/2.5*(1 - 1e-6)) + " m in system/particleGenDict");
            }
        }

        refuseMoreParticlesThanMemory(layout, layers, gears, jet, genDict);

        WriteOptions writeOptions;
        std::optional<ControlDict> control;
        if (fs::exists(run->system("controlDict")))
        {
            control = ControlDict::read(run->dir());
            writeOptions.format = control->writeFormat;
            writeOptions.precision = control->writePrecision;
        }

        // ------------------------------------------------------------ solids
        ParticleSet particles;
        const double fluidMass = oil.rho*dx*dx;
        const std::vector<Vector2> walls = layout.tank
            ? tankWallLattice(layout.width, layout.height, dx, layers) : std::vector<Vector2>();
        addAll(particles, walls, Vector2::Zero(), oil.rho, layout.wallTemperature.value_or(oil.T),
               fluidMass, Kind::wall, -1);

        const int surfaceLayers = gearSurfaceLayers(hOverDx);
        std::vector<GearParticles> gearPoints;
        for (const Gear& g : gears)
        {
            gearPoints.push_back(gearParticles(g, dx, surfaceLayers));
            const GearParticles& points = gearPoints.back();
            const double omega0 = g.angularVelocity(0);
            for (std::size_t i = 0; i < points.size(); ++i)
            {
                const Vector2 r = points.x[i] - g.centre;
                const double rho = gearMaterials[g.body].rho;
                particles.add(points.x[i], omega0*Vector2(-r[1], r[0]), rho, g.temperature,
                              rho*points.area[i], Kind::gear, g.body);
            }
        }

        // Tank walls and jet, from which the pool and region fluid keep the
        // clearance (the pool also from region particles), and the gear
        // particles, from which they keep the gear clearance.
        PointGrid occupied(std::max(layout.clearance, dx));
        occupied.insert(walls);
        PointGrid gearGrid(std::max(layout.gearClearance, dx));
        for (const auto& points : gearPoints) gearGrid.insert(points.x);
        // Every particle made so far: a region's site within dx/2 of one is
        // left empty.
        PointGrid created(dx);
        created.insert(walls);
        for (const auto& points : gearPoints) created.insert(points.x);

        // Fluid starts neither inside a gear's outline nor within dx/2 of it.
        std::vector<GearOutlineDistance> outlines;
        for (const Gear& g : gears) outlines.emplace_back(g, dx);
        const double outlineKeepOut = 0.5*dx*(1 - 1e-9);
        auto insideGear = [&](const Vector2& x) -> const Gear*
        {
            for (const Gear& g : gears)
            {
                if (g.outlineContains(x, 0)) return &g;
            }
            return nullptr;
        };
        auto nearOutline = [&](const Vector2& x) -> const Gear*
        {
            for (const GearOutlineDistance& o : outlines)
            {
                if (o(x) < outlineKeepOut) return &o.gear();
            }
            return nullptr;
        };
        // The allowance keeps fluid that continues the walls' lattice exactly
        // (at clearance = dx) from being dropped by round-off.
        const double keepOut = layout.clearance*(1 - 1e-9);
        const double gearKeepOut = layout.gearClearance*(1 - 1e-9);
        auto cleared = [&](const Vector2& x)
        {
            return nearOutline(x) || occupied.anyCloserThan(x, keepOut)
                || gearGrid.anyCloserThan(x, gearKeepOut);
        };
        // A lattice site stands for the cell around it, so a site outside a
        // gear but within dx/2 of its outline is moved out along the
        // outline's normal to dx/2 rather than dropped: dropping them left a
        // strip dx/2 wide empty along every gear (about 3 % of the oil round
        // the paper's gears), which the oil closed after t = 0 with a
        // pressure drop of ~1 kPa and slow sloshing through the narrow gaps.
        // Returns the site (moved or not), or nothing if it is in a gear or
        // in a gap narrower than dx.
        auto againstGears = [&](const Vector2& site) -> std::optional<Vector2>
        {
            Vector2 x = site;
            for (const GearOutlineDistance& o : outlines)
            {
                const double d = o(x);
                if (d >= outlineKeepOut) continue;
                const std::optional<Vector2> c = o.closestPoint(x);
                if (d <= 0 || !c) return std::nullopt;
                x = *c + 0.5*dx*(x - *c)/d;
            }
            if (insideGear(x) || cleared(x)) return std::nullopt;
            return x;
        };

        // --------------------------------------------------------------- jet
        std::size_t jetCount = 0;
        if (jet)
        {
            const std::vector<Vector2> column = jetColumn(*jet, dx);
            // The worst first: inside a gear, inside a wall, beside the
            // tank, too close.
            // The walls as the solver tests them (Scene's Tank), on the
            // layers laid here.
            const Tank walls{layout.width, layout.height, layers*dx};
            auto inWalls = [&](const Vector2& x) { return layout.tank && walls.behindWall(x); };
            // Each says what is wrong with a particle there ("" if nothing).
            const std::vector<std::function<std::string(const Vector2&)>> checks{
                [&](const Vector2& x)
                {
                    const Gear* g = insideGear(x);
                    return g ? "inside gear '" + g->name + "'" : std::string();
                },
                [&](const Vector2& x)
                {
                    return inWalls(x) ? std::string("inside the tank's walls") : std::string();
                },
                // Beside the tank, its oil would fall past it.
                [&](const Vector2& x)
                {
                    return layout.tank ? walls.besideIt(x, jet->direction) : std::string();
                },
                [&](const Vector2& x)
                {
                    const Gear* g = nearOutline(x);
                    return g ? "within dx/2 (" + str(0.5*dx) + " m) of the outline of gear '"
                               + g->name + "'"
                             : std::string();
                },
                [&](const Vector2& x)
                {
                    return occupied.anyCloserThan(x, keepOut)
                        ? "closer than the clearance (" + str(layout.clearance)
                          + " m) to a wall particle"
                        : std::string();
                },
                [&](const Vector2& x)
                {
                    return gearGrid.anyCloserThan(x, gearKeepOut)
                        ? "closer than the gear clearance (" + str(layout.gearClearance)
                          + " m) to a gear particle"
                        : std::string();
                },
            };
            for (const auto& check : checks)
            {
                for (const Vector2& x : column)
                {
                    const std::string what = check(x);
                    if (!what.empty()) refuseJetColumnAt(*jetDict, *jet, x, what);
                }
            }
            addAll(particles, column, jet->velocity(), oil.rho, jet->temperature, fluidMass,
                   Kind::fluid, -1);
            occupied.insert(column);
            created.insert(column);
            jetCount = column.size();
        }

        // ----------------------------------------------------------- regions
        struct RegionCount
        {
            std::size_t count = 0;
            std::size_t overlapped = 0;   // within dx/2 of an earlier particle
            std::size_t cleared = 0;      // fluid: in a gear or within the clearance
            double mass = 0;              // [kg/m]
        };
        std::vector<RegionCount> regionCounts;
        std::vector<Vector2> regionPoints;
        const std::size_t regionsBegin = particles.size();
        const double half = 0.5*dx*(1 + 1e-9);
        for (const Region& r : layout.regions)
        {
            RegionCount c;
            std::vector<Vector2> placed;
            const bool fluid = r.kind == RegionKind::fluid;
            const double T = r.temperature.value_or(oil.T);
            for (const RegionSite& site : regionLattice(r, dx))
            {
                const Vector2& x = site.x;
                if (created.anyCloserThan(x, half))
                {
                    ++c.overlapped;
                    continue;
                }
                if (fluid && cleared(x))
                {
                    ++c.cleared;
                    continue;
                }
                double rho = oil.rho, p = 0;
                if (r.pressure)
                {
                    p = r.pressure->at(x, oil.rho);
                    if (!(1 + p/eos->B() > 0))
                    {
                        genDict.subDict("regions").subDict(r.name).fail("pressure",
                            "region '" + r.name + "': the pressure " + str(p) + " Pa at (" + str(x[0])
                            + " " + str(x[1]) + ") is below -rho0 c0^2/7 = " + str(-eos->B())
                            + " Pa, where the Tait equation of state has no density",
                            "raise c0 in system/sphDict");
                    }
                    rho = eos->density(p);
                }
                particles.add(x, r.velocity.at(x), rho, T, rho*site.area,
                              fluid ? Kind::fluid : Kind::wall, -1);
                particles.p.back() = p;
                placed.push_back(x);
                ++c.count;
                c.mass += rho*site.area;
            }
            if (c.count == 0)
            {
                std::string why = std::to_string(c.overlapped) + " lie within dx/2 of particles made "
                                  "before it (tank walls, gears, jet, earlier regions)";
                if (c.cleared > 0)
                {
                    why += " and " + std::to_string(c.cleared) + " inside a gear or within the "
                           "clearance (" + str(layout.clearance) + " m) of tank wall or jet particles, "
                           "the gear clearance (" + str(layout.gearClearance) + " m) of gear particles "
                           "or dx/2 of a gear's outline";
                }
                genDict.subDict("regions").fail(r.name,
                    "region '" + r.name + "' holds no particle: of its "
                    + std::to_string(c.overlapped + c.cleared) + " lattice sites, " + why,
                    "move or enlarge it, or leave it out (regions are laid out in file order)");
            }
            created.insert(placed);
            regionPoints.insert(regionPoints.end(), placed.begin(), placed.end());
            regionCounts.push_back(c);
        }
        occupied.insert(regionPoints);
        const std::size_t regionsEnd = particles.size();

        // -------------------------------------------------------------- pool
        std::size_t poolCount = 0, poolDropped = 0, poolMoved = 0;
        if (layout.depth)
        {
            PointGrid moved(dx);
            for (const Vector2& site : poolLattice(layout.width, *layout.depth, dx))
            {
                const std::optional<Vector2> x = againstGears(site);
                // Two sites moved onto nearly one point keep one.
                if (!x || (*x != site && moved.anyCloserThan(*x, 0.5*dx)))
                {
                    ++poolDropped;
                    continue;
                }
                if (*x != site)
                {
                    moved.insert(*x);
                    ++poolMoved;
                }
                particles.add(*x, Vector2::Zero(), oil.rho, oil.T, fluidMass, Kind::fluid, -1);
                ++poolCount;
            }
            // A pool asked for and none made would churn gears in no oil.
            if (poolCount == 0)
            {
                const std::string why = poolDropped == 0
                    ? "its depth " + str(*layout.depth) + " m lays no row of particles at dx " + str(dx) + " m"
                    : "all " + std::to_string(poolDropped) + " sites of its lattice lie in a gear or too near "
                      "one (gearClearance), or within the clearance (" + str(layout.clearance) + " m) of the "
                      "tank walls, the jet or a region";
                genDict.subDict("pool").fail("depth", "the pool holds no oil: " + why,
                    "a pool is at least dx deep and reaches above the gears' clearance; without one, "
                    "leave out the pool dictionary and give the oil as a fluid region or a jet");
            }
        }

        // ------------------------------------------- packing against gears
        // The resting fluid within three kernel supports of a gear outline
        // is packed against it (sph/ParticlePacking.H); everything else,
        // and a lattice of air sites continuing the pool above its surface
        // (so that the surface does not pull the oil up), stays fixed.
        PackingResult packing;
        std::size_t packed = 0, heldBySurface = 0;
        if (!gears.empty())
        {
            // The analytic gradient whatever sphDict's kernelGradient: the
            // packing drives sum_b V_b grad W_ab to 0, which a constant
            // factor does not move.
            const Kernel kernel(KernelType::wendlandC2, hOverDx*dx);
            const double reach = 3*kernel.support();
            std::vector<GearOutlineDistance> near;
            for (const Gear& g : gears) near.emplace_back(g, reach);
            std::vector<Vector2> x = particles.x;
            std::vector<double> volume(x.size());
            std::vector<char> moving(x.size(), 0);
            // A region has no air laid beyond its free surface, as the pool
            // has (below): its particle packs only where the kernel's reach
            // is closed, every lattice offset within the support holding a
            // particle, a gear or the gap at a gear's outline; else it would
            // be drawn out through the surface (6 dx, a box of oil round a
            // gear).
            auto inRegion = [&](std::size_t i) { return i >= regionsBegin && i < regionsEnd; };
            PointGrid laid(dx);
            laid.insert(particles.x);
            const int offsets = static_cast<int>(std::floor(kernel.support()/dx));
            auto reachClosed = [&](const Vector2& at)
            {
                for (int p = -offsets; p <= offsets; ++p)
                {
                    for (int q = -offsets; q <= offsets; ++q)
                    {
                        const Vector2 y = at + dx*Vector2(p, q);
                        if ((p == 0 && q == 0) || (y - at).norm() >= kernel.support()) continue;
                        if (laid.anyCloserThan(y, 0.8*dx)) continue;
                        const bool atGear = std::any_of(near.begin(), near.end(),
                                                        [&](const GearOutlineDistance& o) { return o(y) < 1.5*dx; });
                        if (!atGear) return false;
                    }
                }
                return true;
            };
            for (std::size_t i = 0; i < x.size(); ++i)
            {
                volume[i] = particles.mass[i]/particles.rho[i];
                if (!atRest(particles, i)) continue;
                for (const GearOutlineDistance& o : near)
                {
                    if (o(x[i]) < reach) moving[i] = 1;
                }
                if (moving[i] && inRegion(i) && !reachClosed(x[i]))
                {
                    moving[i] = 0;
                    ++heldBySurface;
                }
                packed += moving[i];
            }
            if (layout.depth)
            {
                for (const Vector2& site : poolLattice(layout.width, *layout.depth + reach + dx, dx))
                {
                    // (Not where a region or the jet already holds a particle.)
                    if (site[1] < *layout.depth || insideGear(site) || nearOutline(site)
                        || laid.anyCloserThan(site, 0.5*dx))
                    {
                        continue;
                    }
                    x.push_back(site);
                    volume.push_back(dx*dx);
                    moving.push_back(0);
                }
            }
            // Kept clear of (0.75 dx): the walls (tank and wall regions), the
            // moving fluid (jet, moving regions) and the region fluid not
            // packed; not of the pool's (the packing spaces it). (All region
            // particles once were, which held every one where it was laid.)
            PointGrid keptClear(dx);
            for (std::size_t i = 0; i < particles.size(); ++i)
            {
                const Kind kind = particles.kind[i];
                if (kind == Kind::wall || (kind == Kind::fluid && (!atRest(particles, i) || (inRegion(i) && !moving[i]))))
                {
                    keptClear.insert(particles.x[i]);
                }
            }
            const double wallKeepOut = 0.75*dx, gearParticleKeepOut = 0.6*dx;
            auto allowed = [&](const Vector2& to)
            {
                return !insideGear(to) && !nearOutline(to) && !keptClear.anyCloserThan(to, wallKeepOut)
                    && !gearGrid.anyCloserThan(to, gearParticleKeepOut);
            };
            // The residual falls within ~100 iterations; after that it only
            // creeps (particles held in the gaps between meshing teeth).
            packing = packParticles(x, volume, moving, kernel, allowed, 200, 1e-3);
            for (std::size_t i = 0; i < particles.size(); ++i) particles.x[i] = particles.x0[i] = x[i];
        }

        // ----------------------------------------------------------- summary
        std::cout << "particleGen: case " << fs::absolute(run->dir()).lexically_normal().string() << "\n";
        std::cout << "    dx " << dx << " m, h/dx " << hOverDx << ": kernel support 2h = "
                  << 2*hOverDx*dx << " m, "
                  << (layout.tank ? "filled by " : "to be filled by (wall regions) ") << layers
                  << " wall layers\n";
        if (layout.tank)
        {
            std::cout << "    tank " << layout.width << " x " << layout.height << " m (open at the top)";
            const double gapRight = layout.width - std::floor(layout.width/dx + 1e-9)*dx;
            if (gapRight > 1e-9*dx)
            {
                std::cout << "; width not a multiple of dx: the lattice leaves " << gapRight*1e3
                          << " mm more at the right wall";
            }
            std::cout << "\n";
        }
        else
        {
            std::cout << "    no tank\n";
        }
        if (layout.depth) std::cout << "    pool depth " << *layout.depth << " m\n";
        std::cout << "    clearance of fluid from other particles " << layout.clearance << " m";
        if (!gears.empty())
        {
            std::cout << ", from gear particles " << layout.gearClearance << " m, from gear outlines "
                      << 0.5*dx << " m (dx/2)";
        }
        std::cout << "\n";
        std::cout << "    oil " << oil.name << ": rho " << oil.rho << " kg/m^3, T " << oil.T << " K\n";
        for (const Gear& g : gears)
        {
            const Material& m = gearMaterials[g.body];
            std::cout << "    gear " << g.name << " of " << m.name << ": rho " << m.rho << " kg/m^3\n";
        }
        if (eos) std::cout << "    Tait equation of state for region pressures: c0 " << eos->c0 << " m/s\n";
        printDefaults(genDict);
        if (sphDict) printDefaults(*sphDict);
        if (gearDict) printDefaults(*gearDict);
        if (jetDict) printDefaults(*jetDict);

        if (!gears.empty())
        {
            // One column per gear.
            auto row = [&](const std::string& label, auto&& cell)
            {
                std::printf("    %-22s", label.c_str());
                for (const Gear& g : gears) std::printf(" %16s", cell(g).c_str());
                std::printf("\n");
            };
            auto mm = [](double v) { char t[32]; std::snprintf(t, sizeof t, "%.3f", v*1e3); return std::string(t); };
            std::cout << "\nGears\n";
            row("", [](const Gear& g) { return g.name; });
            row("body", [](const Gear& g) { return std::to_string(g.body); });
            // Tooth data; a plain cylinder shows "-" there.
            auto teeth = [&](const std::string& label, std::function<std::string(const Gear&)> cell)
            {
                row(label, [&](const Gear& g) { return g.shape.isCylinder() ? std::string("-") : cell(g); });
            };
            row("teeth", [](const Gear& g)
            {
                return g.shape.isCylinder() ? std::string("0 (cylinder)") : std::to_string(g.shape.teeth());
            });
            teeth("module [mm]", [](const Gear& g) { return str(g.shape.module()*1e3); });
            teeth("pressure angle [deg]", [](const Gear& g) { return str(g.shape.pressureAngle()*180/pi); });
            teeth("profile shift [module]", [](const Gear& g) { return str(g.shape.parameters().profileShift); });
            teeth("pitch diameter [mm]", [&](const Gear& g) { return mm(2*g.shape.pitchRadius()); });
            teeth("base diameter [mm]", [&](const Gear& g) { return mm(2*g.shape.baseRadius()); });
            row("tip diameter [mm]", [&](const Gear& g) { return mm(2*g.shape.tipRadius()); });
            teeth("root diameter [mm]", [&](const Gear& g) { return mm(2*g.shape.rootRadius()); });
            teeth("form diameter [mm]", [&](const Gear& g) { return mm(2*g.shape.formRadius()); });
            teeth("tooth on pitch [mm]", [&](const Gear& g) { return mm(g.shape.toothThicknessAtRadius(g.shape.pitchRadius())); });
            row("centre [m]", [](const Gear& g) { return "(" + str(g.centre[0]) + " " + str(g.centre[1]) + ")"; });
            row("phase [deg]", [](const Gear& g) { return str(g.phase*180/pi, 5); });
            row("speed [rpm]", [](const Gear& g)
            {
                return str(std::abs(g.omega)*60/(2*pi)) + (g.omega > 0 ? " ccw" : g.omega < 0 ? " cw" : "");
            });
            row("ramp time [s]", [](const Gear& g) { return str(g.rampTime); });
            row("temperature [K]", [](const Gear& g) { return str(g.temperature); });
            row("bore radius [m]", [](const Gear& g) { return str(g.boreRadius); });
            row("rim thickness [m]", [](const Gear& g) { return str(g.rimThickness); });
            auto laid = [&](const Gear& g) -> const GearParticles& { return gearPoints[g.body]; };
            row("surface layers", [&](const Gear& g)
            {
                return std::to_string(laid(g).surfaceLayers)
                     + (g.innerRadius() > 0 ? " + bore" : "");
            });
            row("surface particles", [&](const Gear& g)
            {
                return std::to_string(laid(g).count(GearParticleSource::surface));
            });
            row("bore particles", [&](const Gear& g)
            {
                return std::to_string(laid(g).count(GearParticleSource::bore));
            });
            row("interior particles", [&](const Gear& g)
            {
                return std::to_string(laid(g).count(GearParticleSource::interior));
            });
            row("solid area [mm^2]", [&](const Gear& g) { return str(laid(g).solidArea*1e6, 7); });
            row("particle area [mm^2]", [&](const Gear& g) { return str(laid(g).totalArea()*1e6, 7); });
            row("mass - rho A [%]", [&](const Gear& g)
            {
                char t[32];
                std::snprintf(t, sizeof t, "%+.3f", 100*(laid(g).totalArea()/laid(g).solidArea - 1));
                return std::string(t);
            });
            for (const Gear& g : gears)
            {
                if (g.meshesWith < 0) continue;
                const Gear& p = gears[g.meshesWith];
                std::cout << "    pair " << p.name << "-" << g.name << ": centre distance "
                          << str(g.centreDistance*1e3, 6) << " mm (working "
                          << str(workingCentreDistance(p.shape, g.shape)*1e3, 6)
                          << " mm), contact ratio " << str(contactRatio(p.shape, g.shape, g.centreDistance), 4)
                          << ", ratio " << str(static_cast<double>(g.shape.teeth())/p.shape.teeth(), 4) << "\n";
            }
        }
        if (!layout.regions.empty())
        {
            std::cout << "\nRegions (in file order)\n";
            for (std::size_t i = 0; i < layout.regions.size(); ++i)
            {
                const Region& r = layout.regions[i];
                const RegionCount& c = regionCounts[i];
                std::cout << "    " << r.name << ": " << r.describe() << "; " << r.velocity.describe();
                if (r.pressure) std::cout << "; " << r.pressure->describe();
                std::cout << "; T " << r.temperature.value_or(oil.T) << " K\n";
                std::cout << "        " << c.count << " particles, mass " << str(c.mass, 8) << " kg/m";
                if (c.overlapped > 0)
                {
                    std::cout << "; " << c.overlapped << " sites left empty within dx/2 of earlier particles";
                }
                if (c.cleared > 0)
                {
                    std::cout << "; " << c.cleared << " sites left empty inside gears or within the"
                              << " clearance of tank wall, gear or jet particles (or dx/2 of a gear's outline)";
                }
                std::cout << "\n";
            }
        }
        if (jet)
        {
            std::cout << "\nJet: inlet (" << jet->inlet[0] << " " << jet->inlet[1] << ") m, direction ("
                      << jet->direction[0] << " " << jet->direction[1] << "), " << jet->width << " x "
                      << jet->length << " m = " << jetRowParticles(*jet, dx) << " x "
                      << jetColumnRows(*jet, dx) << " particles, " << jet->speed << " m/s, "
                      << jet->temperature << " K, inlet zone " << jet->inletRows << " rows\n";
            // Whole particles across: the flow is the laid width's.
            const double laid = jetRowParticles(*jet, dx)*dx;
            if (std::abs(laid - jet->width) > 0.01*jet->width)
            {
                const double change = 100*(laid/jet->width - 1);
                std::cout << "    laid " << laid << " m wide (whole particles across): the jet's flow is "
                          << (change > 0 ? "+" : "") << str(change, 2) << " % against width " << jet->width
                          << " m's\n";
            }
        }

        std::cout << "\nParticles\n";
        std::printf("    %-22s %10s %14s\n", "", "count", "mass [kg/m]");
        auto massOf = [&](auto&& select)
        {
            double m = 0;
            std::size_t n = 0;
            for (std::size_t i = 0; i < particles.size(); ++i)
            {
                if (select(i)) { m += particles.mass[i]; ++n; }
            }
            return std::make_pair(n, m);
        };
        for (Kind k : {Kind::fluid, Kind::wall, Kind::gear})
        {
            const auto [n, m] = massOf([&](std::size_t i) { return particles.kind[i] == k; });
            std::printf("    %-22s %10zu %14.6g\n", kindName(k), n, m);
            if (k == Kind::fluid && (jet || layout.depth))  // the fluid's parts, under it
            {
                std::printf("      %-20s %10zu\n", "of which jet", jetCount);
                std::printf("      %-20s %10zu\n", "of which pool", poolCount);
            }
        }
        for (std::size_t i = 0; i < layout.regions.size(); ++i)
        {
            const std::string label = "region " + layout.regions[i].name + " ("
                                    + regionKindName(layout.regions[i].kind) + ")";
            std::printf("    %-22s %10zu %14.6g\n", label.c_str(), regionCounts[i].count,
                        regionCounts[i].mass);
        }
        for (const Gear& g : gears)
        {
            const auto [n, m] = massOf([&](std::size_t i) { return particles.body[i] == g.body; });
            const std::string label = "body " + std::to_string(g.body) + " " + g.name;
            std::printf("    %-22s %10zu %14.6g\n", label.c_str(), n, m);
        }
        const auto [n, m] = massOf([](std::size_t) { return true; });
        std::printf("    %-22s %10zu %14.6g\n", "total", n, m);
        if (poolDropped > 0)
        {
            std::cout << "    (" << poolDropped << " pool lattice sites left empty: inside gears or"
                      << " within the clearance of gear, wall, jet or region particles, in a gap"
                      << " between gears narrower than dx, or moved onto another site)\n";
        }
        if (packed > 0)
        {
            std::printf("    (%zu resting fluid particles near the gears packed in %d iterations: kernel "
                        "gradient residual %.3g -> %.3g, largest move %.3g dx)\n", packed,
                        packing.iterations, packing.initialResidual, packing.finalResidual,
                        packing.maxDisplacement/dx);
        }
        if (heldBySurface > 0)
        {
            std::printf("    (%zu resting region fluid particles near the gears not packed: their kernel's reach is "
                        "not filled, by a free surface or a gap a clearance leaves)\n", heldBySurface);
        }
        if (poolMoved > 0)
        {
            std::cout << "    (" << poolMoved << " pool sites within dx/2 of a gear's outline moved out"
                      << " to dx/2 along its normal)\n";
        }

        refuseParticlesWrappedOntoOthers(*run, periodicity, dx, particles);
        if (control) refuseWritesRoundingPositions(run->dir(), *control, particles.largestCoordinate(), dx);
        if (!later.empty())
        {
            warn({}, "time folders after 0 are kept (" + timeList(later) + "): they were computed "
                 "from the old 0/", "gearSPHFoam with startFrom latestTime continues from the newest of them");
        }
        TimeState state;
        writeTimeFolder(run->dir(), "0", particles, state, writeOptions, true);
        std::cout << "\nWrote " << particles.size() << " particles to "
                  << (run->dir()/"0").lexically_normal().string() << " ("
                  << (writeOptions.format == WriteFormat::ascii ? "ascii" : "binary") << ")\nEnd\n";
        return 0;
    });
}
