#pragma once
// A particle set in a time folder: one OpenFOAM-format field file per field
// (FoamFile header, `N ( ... )` in ascii, `N(<raw bytes>)` in binary, as
// OpenFOAM writes lists), plus uniform/time with the time state. A time
// folder is written under a temporary name and renamed, so that it appears
// whole or not at all.
//
//   <time>/positions  vectorField  x [m]
//   <time>/U          vectorField  v [m/s]
//   <time>/rho        scalarField  [kg/m^3]
//   <time>/p          scalarField  [Pa]
//   <time>/T          scalarField  [K]
//   <time>/mass       scalarField  [kg/m]
//   <time>/kind       labelField   0 fluid, 1 wall, 2 gear
//   <time>/bodyId     labelField   gear index, -1 otherwise
//   <time>/referencePositions vectorField x0 [m]
//   <time>/uniform/time  dictionary  value, name, index, deltaT, deltaT0, ...

#include "case/ControlDict.H"
#include "particles/ParticleSet.H"

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace gearSPH
{

// What the integrator needs beyond the fields to continue exactly.
struct TimeState
{
    double value = 0;       // time [s]
    long index = 0;         // time-step index
    double deltaT = 0;      // the last step's Δt [s]
    double deltaT0 = 0;     // the same: what the leap-frog's next density rates read
    // Counters and state of run-time parts, by name (e.g. "jet.inserted",
    // "removed"): entries of uniform/time next to the ones above, written
    // with 17 significant digits so that they read back exactly.
    // std::less<>: found by a const char* key without making a string.
    std::map<std::string, double, std::less<>> extra;

    // Step 0 at t = 0: the folder particleGen wrote, whose fields are the
    // initial conditions its dictionaries gave.
    bool atStart() const { return index == 0 && value == 0; }

    // extra[key], none where missing.
    std::optional<double> find(std::string_view key) const
    {
        const auto found = extra.find(key);
        return found != extra.end() ? std::optional<double>(found->second) : std::nullopt;
    }
    // extra[key], made 0 where missing: only making an entry allocates,
    // so that the counters a step adds to cost no allocation after.
    double& entry(std::string_view key)
    {
        const auto found = extra.find(key);
        return found != extra.end() ? found->second : extra.emplace(std::string(key), 0.0).first->second;
    }
};

struct WriteOptions
{
    WriteFormat format = WriteFormat::binary;
    int precision = 6;  // significant digits of ascii scalars
};

// Writes caseDir/timeName atomically (temporary folder, then rename).
// Refuses to replace an existing folder unless overwrite is true.
void writeTimeFolder(const std::filesystem::path& caseDir,
                     const std::string& timeName,
                     const ParticleSet& particles,
                     const TimeState& state,
                     const WriteOptions& options,
                     bool overwrite = false);

// Reads a time folder. Every error (missing file, wrong field length,
// truncated binary data, bad header) is a FatalError naming the file.
ParticleSet readTimeFolder(const std::filesystem::path& timeDir,
                           TimeState* state = nullptr);

}  // namespace gearSPH
