#pragma once
// A case directory and the OpenFOAM-style command line of every application
// (single dash: -case DIR, -help; post-processing also -latestTime,
// -time RANGES, -noZero), parsed with Boost.Program_options.

#include "case/TimeDirectory.H"

#include <boost/program_options.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gearSPH
{

struct ApplicationInfo
{
    std::string name;         // "gearSPHFoam"
    std::string description;  // one line for -help
    bool postProcessing = false;  // adds -latestTime, -time, -noZero
    // Application-specific options (e.g. -overwrite); each is single-dash.
    boost::program_options::options_description extra{"Application options"};
};

// $FOAM_CASE and $FOAM_CASENAME, as OpenFOAM's applications set them, for
// #include "$FOAM_CASE/..." and "<case>/...": the folder made absolute.
void setFoamCase(const std::filesystem::path& dir);

// A boost::program_options message with its options as OpenFOAM writes
// them: '--case' -> '-case'.
std::string singleDashed(std::string message);

// The options as OpenFOAM's usage lists them: one a line, single dash,
// argument named, the descriptions in one column.
std::string optionsTable(const boost::program_options::options_description& options);

class Case
{
public:
    // Parses argv. -help prints usage and returns std::nullopt (the caller
    // exits 0); a bad option is a FatalError with the valid options.
    static std::optional<Case> fromCommandLine(int argc, char* argv[],
                                               ApplicationInfo info);
    // A case without a command line (tests, scripts).
    explicit Case(std::filesystem::path dir);

    const std::filesystem::path& dir() const { return dir_; }
    std::filesystem::path system(const std::string& name) const
    { return dir_/"system"/name; }
    std::filesystem::path constant(const std::string& name) const
    { return dir_/"constant"/name; }

    std::vector<TimeDirectory> times() const { return findTimes(dir_); }
    // The times chosen by -time/-latestTime/-noZero (all when none given).
    std::vector<TimeDirectory> selectedTimes() const;

    const TimeSelection& selection() const { return selection_; }
    const boost::program_options::variables_map& options() const { return options_; }

private:
    std::filesystem::path dir_;
    TimeSelection selection_;
    boost::program_options::variables_map options_;
};

}  // namespace gearSPH
