#pragma once
// Temperature statistics of the gears and of the oil of a particle set:
// mass-weighted mean, min and max per gear (by body id) and for the fluid.
// One place for what the gearTemperature function object writes at run time
// and what postGearTemp computes from time folders.

#include "particles/ParticleSet.H"

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace gearSPH
{

struct TemperatureStatistics
{
    std::size_t count = 0;  // particles
    double mass = 0;        // sum m [kg/m]
    double massT = 0;       // sum m T [kg K/m]; heat content = Cp massT [J/m]
    double min = std::numeric_limits<double>::infinity();   // [K]
    double max = -std::numeric_limits<double>::infinity();  // [K]

    void add(double particleMass, double temperature);
    bool empty() const { return count == 0; }
    // sum m T / sum m [K]; NaN when empty (or of zero mass).
    double mean() const;
};

struct GearAndOilTemperatures
{
    std::vector<TemperatureStatistics> gears;  // by body id
    TemperatureStatistics oil;                 // Kind::fluid
};

// The statistics of every gear (Kind::gear, by body id) and of the oil
// (Kind::fluid); walls are left out. A gear particle whose body id names no
// gear, or a gear with no particle (checkGearBodies), is a FatalError:
//   particle body id 2 in 0.1/bodyId has no gear in system/gearDict
//   (gears: wheel, pinion)
// bodyIdSource names the field for that message (e.g. "0.1/bodyId").
GearAndOilTemperatures temperatureStatistics(const ParticleSet& particles,
                                             const std::vector<std::string>& gearNames,
                                             const std::string& bodyIdSource = "bodyId");

}  // namespace gearSPH
