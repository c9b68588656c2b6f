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

#include "ParticleGenInputs.H"
#include "ParticleGenLog.H"
#include "ParticleLaying.H"

#include "case/Case.H"
#include "dictionary/FatalError.H"
#include "particles/FieldIO.H"
#include "sph/Scene.H"

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

using namespace gearSPH;
using namespace gearSPH::particleGen;

namespace
{

namespace fs = std::filesystem;

void warn(const SourceLocation& where, const std::string& message, const std::string& hint = {})
{
    std::cerr << FatalError(message, where, hint).reportAs("--> gearSPH WARNING") << std::endl;
}

std::string timeList(const std::vector<TimeDirectory>& times)
{
    std::vector<std::string> names;
    for (const TimeDirectory& t : times) names.push_back(t.name);
    return joinedAtMost(names, 5);
}

// The case's time folders after 0. They were computed from the present 0/:
// a new 0/ would silently disagree with them (design.md §4), so they are
// refused unless -overwrite is given.
std::vector<TimeDirectory> laterTimes(const Case& run, bool overwrite)
{
    std::vector<TimeDirectory> later;
    for (const TimeDirectory& t : run.times())
    {
        if (t.value > 0) later.push_back(t);
    }
    if (!later.empty() && !overwrite)
    {
        throw FatalError("the case " + fs::absolute(run.dir()).lexically_normal().string()
                         + " has time folders after 0 ("
                         + timeList(later) + "), computed from the present 0/; a new 0/ would "
                         "not match them, and gearSPHFoam (startFrom latestTime) would carry on "
                         "from them as if nothing had changed",
                         {},
                         "remove them first (./Allclean, or rm -r " + later.front().name
                         + " ...), or run particleGen -overwrite to write 0/ and keep them");
    }
    return later;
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
        const std::vector<TimeDirectory> later = laterTimes(*run, run->options().count("overwrite") > 0);

        const ParticleGenInputs in = readParticleGenInputs(*run);
        const ParticleLaying laid(in);
        logParticleGen(*run, in, laid);

        const ParticleSet& particles = laid.particles();
        refuseParticlesWrappedOntoOthers(*run, in.periodicity, in.layout.dx, particles);
        if (in.control)
        {
            refuseWritesRoundingPositions(run->dir(), *in.control, particles.largestCoordinate(), in.layout.dx);
        }
        if (!later.empty())
        {
            warn({}, "time folders after 0 are kept (" + timeList(later) + "): they were computed "
                 "from the old 0/", "gearSPHFoam with startFrom latestTime continues from the newest of them");
        }
        TimeState state;
        writeTimeFolder(run->dir(), "0", particles, state, in.writeOptions, true);
        std::cout << "\nWrote " << particles.size() << " particles to "
                  << (run->dir()/"0").lexically_normal().string() << " ("
                  << (in.writeOptions.format == WriteFormat::ascii ? "ascii" : "binary") << ")\nEnd\n";
        return 0;
    });
}
