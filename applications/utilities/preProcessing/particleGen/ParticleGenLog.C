#include "ParticleGenLog.H"

#include "dictionary/FatalError.H"
#include "geometry/Jet.H"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>

namespace gearSPH::particleGen
{

namespace
{

namespace fs = std::filesystem;

void printDefaults(const Dictionary& d)
{
    for (const std::string& line : d.defaultsUsed())
    {
        std::cout << "    default " << line << "\n";
    }
}

// What was read: the lattice, the tank, the clearances, the materials and
// the defaults each dictionary took.
void logSettings(const Case& run, const ParticleGenInputs& in)
{
    const Layout& layout = in.layout;
    const double dx = layout.dx, hOverDx = in.hOverDx;
    const Material& oil = in.oil;
    const std::vector<Gear>& gears = in.gears;

    std::cout << "particleGen: case " << fs::absolute(run.dir()).lexically_normal().string() << "\n";
    std::cout << "    dx " << dx << " m, h/dx " << hOverDx << ": kernel support 2h = "
              << 2*hOverDx*dx << " m, "
              << (layout.tank ? "filled by " : "to be filled by (wall regions) ") << in.wallLayers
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
        const Material& m = in.gearMaterials[g.body];
        std::cout << "    gear " << g.name << " of " << m.name << ": rho " << m.rho << " kg/m^3\n";
    }
    if (in.eos) std::cout << "    Tait equation of state for region pressures: c0 " << in.eos->c0 << " m/s\n";
    printDefaults(in.genDict);
    if (in.sphDict) printDefaults(*in.sphDict);
    if (in.gearDict) printDefaults(*in.gearDict);
    if (in.jetDict) printDefaults(*in.jetDict);
}

// The gears' data, one column a gear, and each meshing pair's.
void logGears(const ParticleGenInputs& in, const ParticleLaying& laid)
{
    const std::vector<Gear>& gears = in.gears;
    if (gears.empty()) return;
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
    row("centre [m]", [](const Gear& g) { return str(g.centre); });
    row("phase [deg]", [](const Gear& g) { return str(g.phase*180/pi, 5); });
    row("speed [rpm]", [](const Gear& g)
    {
        return str(std::abs(g.omega)*60/(2*pi)) + (g.omega > 0 ? " ccw" : g.omega < 0 ? " cw" : "");
    });
    row("ramp time [s]", [](const Gear& g) { return str(g.rampTime); });
    row("temperature [K]", [](const Gear& g) { return str(g.temperature); });
    row("bore radius [m]", [](const Gear& g) { return str(g.boreRadius); });
    row("rim thickness [m]", [](const Gear& g) { return str(g.rimThickness); });
    auto gearLaid = [&](const Gear& g) -> const GearParticles& { return laid.gearPoints()[g.body]; };
    row("surface layers", [&](const Gear& g)
    {
        return std::to_string(gearLaid(g).surfaceLayers)
             + (g.innerRadius() > 0 ? " + bore" : "");
    });
    row("surface particles", [&](const Gear& g)
    {
        return std::to_string(gearLaid(g).count(GearParticleSource::surface));
    });
    row("bore particles", [&](const Gear& g)
    {
        return std::to_string(gearLaid(g).count(GearParticleSource::bore));
    });
    row("interior particles", [&](const Gear& g)
    {
        return std::to_string(gearLaid(g).count(GearParticleSource::interior));
    });
    row("solid area [mm^2]", [&](const Gear& g) { return str(gearLaid(g).solidArea*1e6, 7); });
    row("particle area [mm^2]", [&](const Gear& g) { return str(gearLaid(g).totalArea()*1e6, 7); });
    row("mass - rho A [%]", [&](const Gear& g)
    {
        char t[32];
        std::snprintf(t, sizeof t, "%+.3f", 100*(gearLaid(g).totalArea()/gearLaid(g).solidArea - 1));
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

// Each region as read and as laid: its particles, mass and empty sites.
void logRegions(const ParticleGenInputs& in, const ParticleLaying& laid)
{
    const Layout& layout = in.layout;
    const Material& oil = in.oil;
    const LaidCounts& counts = laid.counts();
    if (layout.regions.empty()) return;
    std::cout << "\nRegions (in file order)\n";
    for (std::size_t i = 0; i < layout.regions.size(); ++i)
    {
        const Region& r = layout.regions[i];
        const RegionCount& c = counts.regions[i];
        std::cout << "    " << r.name << ": " << r.describe() << "; " << r.velocity.describe();
        if (r.pressure) std::cout << "; " << r.pressure->describe();
        std::cout << "; T " << r.temperature.value_or(oil.T) << " K\n";
        std::cout << "        " << c.count << " particles, mass " << str(c.mass, 8) << " kg/m";
        if (c.overlapped > 0)
        {
            std::cout << "; " << c.overlapped << " sites left empty within dx/2 of earlier particles";
        }
        if (c.keptOut > 0)
        {
            std::cout << "; " << c.keptOut << " sites left empty inside gears or within the"
                      << " clearance of tank wall, gear or jet particles (or dx/2 of a gear's outline)";
        }
        std::cout << "\n";
    }
}

// The jet as read, and the width its whole particles across lay.
void logJet(const ParticleGenInputs& in)
{
    const std::optional<Jet>& jet = in.jet;
    const double dx = in.layout.dx;
    if (!jet) return;
    std::cout << "\nJet: inlet " << str(jet->inlet) << " m, direction " << str(jet->direction) << ", "
              << jet->width << " x "
              << jet->length << " m = " << jetRowParticles(*jet, dx) << " x "
              << jetColumnRows(*jet, dx) << " particles, " << jet->speed << " m/s, "
              << jet->temperature << " K, inlet zone " << jet->inletRows << " rows\n";
    // Whole particles across: the flow is the laid width's.
    const double laidWidth = jetRowParticles(*jet, dx)*dx;
    if (std::abs(laidWidth - jet->width) > 0.01*jet->width)
    {
        const double change = 100*(laidWidth/jet->width - 1);
        std::cout << "    laid " << laidWidth << " m wide (whole particles across): the jet's flow is "
                  << (change > 0 ? "+" : "") << str(change, 2) << " % against width " << jet->width
                  << " m's\n";
    }
}

// The particles by kind, region and body, with their mass, and what the
// laying left out, moved or packed.
void logParticles(const ParticleGenInputs& in, const ParticleLaying& laid)
{
    const Layout& layout = in.layout;
    const double dx = layout.dx;
    const ParticleSet& particles = laid.particles();
    const LaidCounts& counts = laid.counts();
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
        if (k == Kind::fluid && (in.jet || layout.depth))  // the fluid's parts, under it
        {
            std::printf("      %-20s %10zu\n", "of which jet", counts.jet);
            std::printf("      %-20s %10zu\n", "of which pool", counts.pool);
        }
    }
    for (std::size_t i = 0; i < layout.regions.size(); ++i)
    {
        const std::string label = "region " + layout.regions[i].name + " ("
                                + regionKindName(layout.regions[i].kind) + ")";
        std::printf("    %-22s %10zu %14.6g\n", label.c_str(), counts.regions[i].count,
                    counts.regions[i].mass);
    }
    for (const Gear& g : in.gears)
    {
        const auto [n, m] = massOf([&](std::size_t i) { return particles.body[i] == g.body; });
        const std::string label = "body " + std::to_string(g.body) + " " + g.name;
        std::printf("    %-22s %10zu %14.6g\n", label.c_str(), n, m);
    }
    const auto [n, m] = massOf([](std::size_t) { return true; });
    std::printf("    %-22s %10zu %14.6g\n", "total", n, m);
    if (counts.poolDropped > 0)
    {
        std::cout << "    (" << counts.poolDropped << " pool lattice sites left empty: inside gears or"
                  << " within the clearance of gear, wall, jet or region particles, in a gap"
                  << " between gears narrower than dx, or moved onto another site)\n";
    }
    if (counts.packed > 0)
    {
        std::printf("    (%zu resting fluid particles near the gears packed in %d iterations: kernel "
                    "gradient residual %.3g -> %.3g, largest move %.3g dx)\n", counts.packed,
                    counts.packing.iterations, counts.packing.initialResidual, counts.packing.finalResidual,
                    counts.packing.maxDisplacement/dx);
    }
    if (counts.heldBySurface > 0)
    {
        std::printf("    (%zu resting region fluid particles near the gears not packed: their kernel's reach is "
                    "not filled, by a free surface or a gap a clearance leaves)\n", counts.heldBySurface);
    }
    if (counts.poolMoved > 0)
    {
        std::cout << "    (" << counts.poolMoved << " pool sites within dx/2 of a gear's outline moved out"
                  << " to dx/2 along its normal)\n";
    }
}

}  // namespace

void logParticleGen(const Case& run, const ParticleGenInputs& in, const ParticleLaying& laid)
{
    logSettings(run, in);
    logGears(in, laid);
    logRegions(in, laid);
    logJet(in);
    logParticles(in, laid);
}

}  // namespace gearSPH::particleGen
