#pragma once
// Time-folder names as OpenFOAM makes them, and finding, sorting and
// selecting the time folders of a case.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace gearSPH
{

enum class TimeFormat { general, fixed, scientific };

// OpenFOAM's Time::timeName: general = shortest of %g at `precision`
// significant digits; fixed = %.{precision}f; scientific = %.{precision}e.
std::string timeName(double t, TimeFormat format, int precision);

// Whether some timeFormat and timePrecision name time t so: a time folder's
// name is its time (the folder a run raised timePrecision for included).
bool namesTime(const std::string& name, double t);

struct TimeDirectory
{
    double value;                // the time, parsed from the name
    std::string name;            // the folder name as on disk
    std::filesystem::path path;  // case/name
};

// A folder as a message names it: absolute, without "/." or a trailing "/"
// (dir as given when it cannot be made absolute).
std::string displayPath(const std::filesystem::path& dir);

// Where a write that cannot exchange folders in one step (FieldIO) puts the
// time folder it replaces, before it renames the new one in: ".0.1.old.writing".
std::string setAsideName(const std::string& timeName);

// A time folder set aside by a write killed before the new one took its
// place is put back (it is the whole old time): for the writer at its
// start, never for tools that only read (the writer may be between its two
// renames). Returns the times put back, sorted.
std::vector<std::string> putBackSetAsideTimes(const std::filesystem::path& caseDir);

// A hidden folder of a write under way or cut off: ".0.1.writing",
// ".0.1.old.writing" (setAsideName), RunTime's ".0.1.purged.writing".
bool isUnfinishedWrite(const std::string& name);

// Removes such folders, which a run cut off left: never a time, never
// needed (a set-aside time whose folder is missing is kept for
// putBackSetAsideTimes). Returns the names removed.
std::vector<std::string> removeUnfinishedWrites(const std::filesystem::path& caseDir);

// Every sub-folder of caseDir whose whole name is a number, sorted by value.
// Folders being written (temporary names) are not times.
std::vector<TimeDirectory> findTimes(const std::filesystem::path& caseDir);

// The field files of a time folder, beside its uniform/time, in the order
// FieldIO writes them.
inline constexpr std::array<const char*, 9> fieldFileNames{
    "positions", "U", "rho", "p", "T", "mass", "kind", "bodyId", "referencePositions"};

// "every time folder holds positions, U, ... and uniform/time": the hint of
// an error about a missing field file.
std::string fieldFilesHint();

// A time folder holds every field file (and, withState, uniform/time): a
// FatalError naming all that is missing at once (an empty or half-copied
// folder is one mistake, not ten), or that it holds none (a folder with a
// time's name that is no time of this case).
void requireFieldFiles(const std::filesystem::path& timeDir, bool withState);

// OpenFOAM's -time / -latestTime / -noZero selection.
// ranges: "" (all), or comma-separated items "0.1", "0.1:0.5", ":0.5", "0.5:".
// Throws FatalError for a malformed range, or when nothing is selected.
struct TimeSelection
{
    std::string ranges;
    bool latestTime = false;
    bool noZero = false;
};
std::vector<TimeDirectory> selectTimes(const std::vector<TimeDirectory>& times,
                                       const TimeSelection& selection);

}  // namespace gearSPH
