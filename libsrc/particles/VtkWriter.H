#pragma once
// Particles for ParaView (design.md §5): one VTK XML PolyData file (.vtp) a
// time, each particle a vertex, with point data velocity, pressure,
// density, temperature, mass, kind and bodyId; and a .pvd collection that makes
// the files a time series.

#include "particles/ParticleSet.H"

#include <filesystem>
#include <string>
#include <vector>

namespace gearSPH
{

// binary: base64 inline data, a third the size of ascii and read much
// faster; ascii: readable numbers, for checking by eye.
enum class VtkFormat { ascii, binary };

// Writes file, in a folder that exists (writeWholeFile: ParaView never reads
// half a file). time is stored as the field data TimeValue.
void writeVtp(const std::filesystem::path& file, const ParticleSet& particles,
              double time, VtkFormat format = VtkFormat::binary);

struct VtkSeriesEntry
{
    double time;
    std::string file;  // relative to the .pvd
};

// Writes a .pvd collection of the entries, sorted by time.
void writePvd(const std::filesystem::path& file, std::vector<VtkSeriesEntry> entries);

}  // namespace gearSPH
