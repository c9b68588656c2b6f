#include "sph/Scene.H"

#include "geometry/Lattice.H"
#include "particles/ParticleSet.H"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gearSPH
{

Scene Scene::read(const Case& run)
{
    Scene scene;
    scene.sph = SphParameters::read(run.system("sphDict"));
    scene.oil = Material::read(run.constant("oilProperties"), true);
    {
        const Dictionary g = Dictionary::read(run.constant("g"));
        g.getOrDefault<std::string>("dimensions", "");
        scene.g = g.get<Vector2>("value");
        g.rejectUnknownKeys();
    }
    {
        // particleGen owns this dictionary; the solver needs its spacing and
        // tank only, so it does not reject the other keys.
        const Dictionary gen = Dictionary::read(run.system("particleGenDict"));
        scene.dx = gen.getPositive("dx");
        if (gen.found("tank"))
        {
            const Dictionary tank = gen.subDict("tank");
            scene.tank = Tank{tank.getPositive("width"), tank.getPositive("height"),
                              wallLayers(scene.sph.hOverDx)*scene.dx};
        }
    }
    if (std::filesystem::exists(run.system("gearDict")))
    {
        scene.gears = readGears(Dictionary::read(run.system("gearDict")));
        if (!scene.gears.empty())
        {
            scene.gearMaterial = Material::read(run.constant("gearProperties"), false);
        }
    }
    if (scene.sph.wallHeat == WallHeat::conducting && !scene.gearMaterial)
    {
        if (!std::filesystem::exists(run.constant("gearProperties")))
        {
            Dictionary::read(run.system("sphDict")).fail("wallHeat",
                "'wallHeat conducting' makes the walls solids of constant/gearProperties, but there "
                "is no constant/gearProperties",
                "add constant/gearProperties (e.g. #includeEtc \"materials/steel\"), or set "
                "wallHeat adiabatic or fixedTemperature");
        }
        scene.gearMaterial = Material::read(run.constant("gearProperties"), false);
    }
    if (std::filesystem::exists(run.system("jetDict")))
    {
        scene.jet = readJet(Dictionary::read(run.system("jetDict")));
    }
    return scene;
}

SoundSpeed soundSpeed(const Scene& scene, const ParticleSet& particles)
{
    std::ostringstream why;
    if (scene.sph.c0)
    {
        why << "c0 = " << *scene.sph.c0 << " m/s (given in sphDict)";
        return {*scene.sph.c0, why.str()};
    }
    double vMax = scene.sph.referenceVelocity;
    std::ostringstream parts;
    if (scene.sph.referenceVelocity > 0)
    {
        parts << "reference " << scene.sph.referenceVelocity << " m/s";
    }
    for (const Gear& gear : scene.gears)
    {
        const double tip = std::abs(gear.omega)*gear.shape.tipRadius();
        vMax = std::max(vMax, tip);
        parts << (parts.tellp() > 0 ? ", " : "") << gear.name << " tip " << tip << " m/s";
    }
    if (scene.jet)
    {
        vMax = std::max(vMax, scene.jet->speed);
        parts << (parts.tellp() > 0 ? ", " : "") << "jet " << scene.jet->speed << " m/s";
    }
    // Free fall from the highest fluid particle to the lowest particle of
    // any kind: the deepest column a pool or a jet can form.
    double yLow = 0, yHigh = 0;
    bool anyFluid = false;
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        const double y = particles.x[i][1];
        if (i == 0) yLow = y;
        yLow = std::min(yLow, y);
        if (particles.kind[i] == Kind::fluid)
        {
            yHigh = anyFluid ? std::max(yHigh, y) : y;
            anyFluid = true;
        }
    }
    const double gNorm = scene.g.norm();
    if (anyFluid && gNorm > 0)
    {
        const double H = std::max(0.0, yHigh - yLow);
        const double fall = std::sqrt(2*gNorm*H);
        // A jet speeds up as it falls.
        const double jetFall = scene.jet
            ? std::sqrt(scene.jet->speed*scene.jet->speed + 2*gNorm*H) : 0;
        vMax = std::max({vMax, fall, jetFall});
        parts << (parts.tellp() > 0 ? ", " : "") << "free fall sqrt(2 g " << H
              << " m) = " << fall << " m/s";
        if (scene.jet) parts << ", jet after the fall " << jetFall << " m/s";
    }
    if (!(vMax > 0))
    {
        throw FatalError("cannot choose the speed of sound: the scene has no "
            "velocity scale (no gears, jet or gravity)", {},
            "give c0 or referenceVelocity in system/sphDict");
    }
    const double c0 = scene.sph.c0Factor*vMax;
    why << "c0 = " << c0 << " m/s = " << scene.sph.c0Factor << " x max(" << parts.str() << ")";
    return {c0, why.str()};
}

}  // namespace gearSPH
