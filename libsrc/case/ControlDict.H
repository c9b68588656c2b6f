#pragma once
// system/controlDict with OpenFOAM's keywords (design.md §3). Invalid values
// are errors listing the valid ones.

#include "case/TimeDirectory.H"
#include "dictionary/Dictionary.H"

#include <optional>
#include <string>
#include <vector>

namespace gearSPH
{

enum class StartFrom { startTime, firstTime, latestTime };
enum class StopAt { endTime, writeNow, nextWrite, noWriteNow };
enum class WriteControl { timeStep, runTime, adjustableRunTime };
enum class WriteFormat { ascii, binary };

// writeControl and writeInterval, as controlDict and the run-time outputs
// read them: writeControl timeStep when absent (OpenFOAM's default);
// writeInterval positive, and a whole number of steps with timeStep, where
// defaultInterval stands for it when absent (seconds always need it).
struct WriteSchedule
{
    WriteControl control;
    double interval;  // [s], or steps for timeStep
};
WriteSchedule readWriteSchedule(const Dictionary& dict,
                                std::optional<double> defaultInterval = std::nullopt);
// The words readWriteSchedule takes for writeControl: timeStep, runTime,
// adjustableRunTime and ESI OpenFOAM's adjustable.
const std::vector<std::string>& writeControlWords();

// Entries of OpenFOAM's controlDicts and function objects that gearSPH has
// no use for (maxCo, maxAlphaCo, libs, graphFormat, log, executeControl,
// executeInterval, writeCompression on):
// each is refused as such, with what to do instead, not as a misspelling;
// writeCompression off is what gearSPH does, so it is taken.
void refuseOpenFoamOnlyKeys(const Dictionary& dict);

struct ControlDict;

// writeFormat ascii writes each scalar to writePrecision significant
// digits, which round a coordinate as large as `largest` [m] by up to half
// a unit in its last digit. Past a tenth of dx, a start from such a time
// folder no longer finds its particles where particleGen lays them (the
// match of checkGearParticles): why control's writes do so, and the
// digits that hold the positions, or empty (binary writes every bit).
std::string positionsRoundedBy(const ControlDict& control, double largest, double dx);
// The same as a FatalError at caseDir's controlDict writePrecision (or
// writeFormat where it gives none): for a writer that starts.
void refuseWritesRoundingPositions(const std::filesystem::path& caseDir, const ControlDict& control,
                                   double largest, double dx);
struct ControlDict
{
    std::string application;
    StartFrom startFrom = StartFrom::latestTime;
    double startTime = 0;         // [s]
    StopAt stopAt = StopAt::endTime;
    double endTime = 0;           // [s]
    double deltaT = 0;            // [s] initial (or fixed) time step
    bool adjustTimeStep = false;
    double maxDeltaT = 1;         // [s]
    WriteControl writeControl = WriteControl::timeStep;
    double writeInterval = 0;     // [s], or steps for timeStep
    int purgeWrite = 0;           // keep only the newest N time folders; 0 = all
    WriteFormat writeFormat = WriteFormat::ascii;
    int writePrecision = 6;       // significant digits in ascii files
    TimeFormat timeFormat = TimeFormat::general;
    int timePrecision = 6;
    bool runTimeModifiable = true;
    // Run-time outputs (function objects), read by them; always set by
    // read() (empty when absent). Optional only because a Dictionary comes
    // from a file and has no default state.
    std::optional<Dictionary> functions;
    // "key value" for every default taken, so that a log shows them.
    std::vector<std::string> defaultsUsed;
    // The files controlDict #includes: a run watches them as it does
    // controlDict.
    std::vector<std::filesystem::path> includes;

    // Reads and validates caseDir/system/controlDict; unknown keywords are
    // errors.
    static ControlDict read(const std::filesystem::path& caseDir);

    std::string timeName(double t) const
    { return gearSPH::timeName(t, timeFormat, timePrecision); }
};

}  // namespace gearSPH
