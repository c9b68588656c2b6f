#include "particles/TemperatureStatistics.H"

#include "dictionary/FatalError.H"

#include <algorithm>

namespace gearSPH
{

void TemperatureStatistics::add(double particleMass, double temperature)
{
    ++count;
    mass += particleMass;
    massT += particleMass*temperature;
    min = std::min(min, temperature);
    max = std::max(max, temperature);
}

double TemperatureStatistics::mean() const
{
    return mass > 0 ? massT/mass : std::numeric_limits<double>::quiet_NaN();
}

GearAndOilTemperatures temperatureStatistics(const ParticleSet& particles,
                                             const std::vector<std::string>& gearNames,
                                             const std::string& bodyIdSource)
{
    GearAndOilTemperatures result;
    result.gears.resize(gearNames.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        const double m = particles.mass[i], T = particles.T[i];
        if (particles.kind[i] == Kind::fluid)
        {
            result.oil.add(m, T);
        }
        else if (particles.kind[i] == Kind::gear)
        {
            const std::int32_t body = particles.body[i];
            if (body < 0 || std::size_t(body) >= gearNames.size())
            {
                std::string names;
                for (const std::string& name : gearNames)
                {
                    names += (names.empty() ? "" : ", ") + name;
                }
                throw FatalError(
                    "particle body id " + std::to_string(body) + " in " + bodyIdSource
                    + " has no gear in system/gearDict ("
                    + (names.empty() ? "no gears" : "gears: " + names) + ")",
                    {},
                    "gear particle " + std::to_string(i) + " has it; body ids count the"
                    " gears of gearDict from 0. Were the particles made (particleGen)"
                    " with another gearDict?");
            }
            result.gears[std::size_t(body)].add(m, T);
        }
    }
    return result;
}

}  // namespace gearSPH
