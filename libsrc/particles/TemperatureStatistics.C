#include "particles/TemperatureStatistics.H"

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
    checkGearBodies(particles, gearNames, bodyIdSource);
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
            result.gears[std::size_t(particles.body[i])].add(m, T);
        }
    }
    return result;
}

}  // namespace gearSPH
