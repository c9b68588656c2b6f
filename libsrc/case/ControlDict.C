#include "case/ControlDict.H"

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace gearSPH
{

namespace
{

// The position of word in valid, which getWord has already checked.
template<class Enum>
Enum toEnum(const std::string& word, const std::vector<std::string>& valid)
{
    for (std::size_t i = 0; i < valid.size(); ++i)
    {
        if (valid[i] == word)
        {
            return static_cast<Enum>(i);
        }
    }
    return static_cast<Enum>(0);
}

std::string number(double value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", value);
    return text;
}

int precisionEntry(const Dictionary& dict, const std::string& key, int fallback)
{
    const int value = dict.getOrDefault<int>(key, fallback);
    // A double carries 17 significant digits; more prints noise, fewer than
    // one is nothing.
    if (value < 1 || value > 17)
    {
        dict.fail(key, key + " must be between 1 and 17, not "
                       + std::to_string(value));
    }
    return value;
}

// Half a unit in the last of `digits` significant digits of a number as
// large as `largest`.
double asciiRounding(double largest, int digits)
{
    return 0.5*std::pow(10.0, std::floor(std::log10(largest)) - digits + 1);
}

}  // namespace

std::string positionsRoundedBy(const ControlDict& control, double largest, double dx)
{
    const double allowed = 0.1*dx;
    if (control.writeFormat != WriteFormat::ascii || !(largest > 0)
        || asciiRounding(largest, control.writePrecision) <= allowed)
    {
        return {};
    }
    int needed = control.writePrecision;
    while (needed < 17 && asciiRounding(largest, needed) > allowed) ++needed;
    char text[400];
    std::snprintf(text, sizeof text, "writeFormat ascii at writePrecision %d rounds positions as large as %g m "
                  "by up to %.2g m, more than dx/10 (%g m): a run started from the time folders so "
                  "written would not find its particles where particleGen lays them; writePrecision %d or "
                  "more holds them",
                  control.writePrecision, largest, asciiRounding(largest, control.writePrecision), allowed, needed);
    return text;
}

void refuseWritesRoundingPositions(const std::filesystem::path& caseDir, const ControlDict& control,
                                   double largest, double dx)
{
    const std::string why = positionsRoundedBy(control, largest, dx);
    if (why.empty()) return;
    const Dictionary dict = Dictionary::read(caseDir/"system"/"controlDict");
    dict.fail(dict.found("writePrecision") ? "writePrecision" : "writeFormat", why,
              "raise writePrecision in system/controlDict; writePrecision 17, or writeFormat binary, "
              "restarts exactly");
}

const std::vector<std::string>& writeControlWords()
{
    // In the order of the C++ enum, so that the index of a word is its
    // value; then ESI OpenFOAM's "adjustable" for adjustableRunTime.
    static const std::vector<std::string> words{"timeStep", "runTime", "adjustableRunTime", "adjustable"};
    return words;
}

WriteSchedule readWriteSchedule(const Dictionary& dict, std::optional<double> defaultInterval)
{
    const std::vector<std::string>& accepted = writeControlWords();
    std::string control = dict.getWordOrDefault("writeControl", accepted, "timeStep");
    if (control == "adjustable") control = "adjustableRunTime";
    WriteSchedule s;
    s.control = toEnum<WriteControl>(control, accepted);
    const bool defaulted = defaultInterval && s.control == WriteControl::timeStep
                           && !dict.found("writeInterval");
    s.interval = defaulted ? *defaultInterval : dict.getPositive("writeInterval");
    if (s.control == WriteControl::timeStep && s.interval != std::floor(s.interval))
    {
        dict.fail("writeInterval",
                  "writeInterval counts time steps with writeControl timeStep"
                  + std::string(dict.found("writeControl") ? "" : " (OpenFOAM's default, as no"
                                " writeControl is given)") + " and must be a whole number",
                  "use writeControl adjustableRunTime to write every so many seconds");
    }
    return s;
}

void refuseOpenFoamOnlyKeys(const Dictionary& dict)
{
    if (dict.span("writeCompression"))
    {
        const std::vector<std::string> words{"off", "no", "false", "uncompressed", "on", "yes", "true", "compressed"};
        const std::string w = dict.getWordOrDefault("writeCompression", words, "off");
        if (w == "on" || w == "yes" || w == "true" || w == "compressed")
        {
            dict.fail("writeCompression", "gearSPH writes its fields uncompressed (writeCompression " + w
                      + " is OpenFOAM's gzip of them)",
                      "set writeCompression off or remove it; writeFormat binary is the compact form");
        }
    }
    const std::vector<std::pair<const char*, const char*>> unused{
        {"maxCo", "gearSPH's time step is set in system/sphDict, not in controlDict: set sphDict's maxCo, the "
                  "SPH acoustic Courant number h/(c0 + |v|) on its own scale (0.1 to 0.4), beside the viscous, "
                  "force and heat limits"},
        {"maxAlphaCo", "gearSPH has no phase fraction to limit the step by: remove it"},
        {"libs", "gearSPH's run-time outputs are built in, with no library to load: remove it"},
        {"graphFormat", "gearSPH writes its tables as .dat files and postGearTemp its plots as PNG: remove it"},
        {"log", "a gearSPH run-time output writes its rows to postProcessing/NAME/STARTTIME/TYPE.dat, not to the "
                "solver's log: remove it (tail -f that file to follow the rows)"},
        {"executeControl", "a gearSPH run-time output works out each row as it writes it, when its writeControl "
                           "and writeInterval say: remove it"},
        {"executeInterval", "a gearSPH run-time output works out each row as it writes it, when its writeControl "
                            "and writeInterval say: remove it"}};
    for (const auto& [key, hint] : unused)
    {
        // span asks nothing: these are no keys of ours to list as known.
        if (dict.span(key)) dict.fail(key, std::string("'") + key + "' is OpenFOAM's, and not used by gearSPH", hint);
    }
}

ControlDict ControlDict::read(const std::filesystem::path& caseDir)
{
    const Dictionary dict = Dictionary::read(caseDir/"system"/"controlDict");
    ControlDict c;

    // The enumerations in the order of their C++ enum, so that the index of
    // a word is its value.
    const std::vector<std::string> startFroms{"startTime", "firstTime", "latestTime"};
    const std::vector<std::string> stopAts{"endTime", "writeNow", "nextWrite", "noWriteNow"};
    const std::vector<std::string> writeFormats{"ascii", "binary"};
    const std::vector<std::string> timeFormats{"general", "fixed", "scientific"};

    c.application = dict.getOrDefault<std::string>("application", "");
    c.startFrom = toEnum<StartFrom>(
        dict.getWordOrDefault("startFrom", startFroms, "latestTime"), startFroms);
    c.startTime = dict.getOrDefault<double>("startTime", 0.0);
    c.stopAt = toEnum<StopAt>(
        dict.getWordOrDefault("stopAt", stopAts, "endTime"), stopAts);
    c.endTime = dict.getPositive("endTime");
    if (c.startFrom == StartFrom::startTime && !(c.endTime > c.startTime))
    {
        dict.fail("endTime", "endTime " + dict.get<std::string>("endTime")
                  + " is not after startTime " + number(c.startTime)
                  + ": there is nothing to run");
    }
    c.deltaT = dict.getPositive("deltaT");
    c.adjustTimeStep = dict.getOrDefault<bool>("adjustTimeStep", false);
    c.maxDeltaT = dict.getOrDefault<double>("maxDeltaT", 1.0);
    if (!(c.maxDeltaT > 0))
    {
        dict.fail("maxDeltaT", "maxDeltaT must be > 0");
    }
    // The outputs' writeControl (OutputSchedule), which the time folders
    // cannot take: said as such, not as a misspelling.
    if (dict.found("writeControl") && !dict.isDict("writeControl"))
    {
        const std::string given = dict.get<std::string>("writeControl");
        if (given == "writeTime" || given == "outputTime")
        {
            dict.fail("writeControl", "writeControl " + given + " is the run-time outputs' (in functions: at "
                      "the time folders' writes); the time folders' own are " + joined(writeControlWords()),
                      "e.g. writeControl adjustableRunTime; writeInterval 0.01; (seconds)");
        }
    }
    const WriteSchedule write = readWriteSchedule(dict);
    c.writeControl = write.control;
    c.writeInterval = write.interval;
    c.purgeWrite = dict.getOrDefault<int>("purgeWrite", 0);
    if (c.purgeWrite < 0)
    {
        dict.fail("purgeWrite", "purgeWrite must be >= 0 (0 keeps every time)");
    }
    c.writeFormat = toEnum<WriteFormat>(
        dict.getWordOrDefault("writeFormat", writeFormats, "ascii"), writeFormats);
    c.writePrecision = precisionEntry(dict, "writePrecision", 6);
    c.timeFormat = toEnum<TimeFormat>(
        dict.getWordOrDefault("timeFormat", timeFormats, "general"), timeFormats);
    c.timePrecision = precisionEntry(dict, "timePrecision", 6);
    c.runTimeModifiable = dict.getOrDefault<bool>("runTimeModifiable", true);

    // functions belongs to the function objects, which check its contents;
    // asking for it only after rejectUnknownKeys keeps that check here to
    // this level.
    const bool hasFunctions = dict.found("functions");
    if (hasFunctions && !dict.isDict("functions"))
    {
        dict.fail("functions", "functions must be a sub-dictionary",
                  "write functions { name { type ...; } }");
    }
    refuseOpenFoamOnlyKeys(dict);
    dict.rejectUnknownKeys();
    c.functions = hasFunctions ? dict.subDict("functions")
                               : Dictionary::parse("", dict.file());
    c.defaultsUsed = dict.defaultsUsed();
    const std::vector<std::string> files = dict.sourceFiles();
    c.includes.assign(files.begin() + (files.empty() ? 0 : 1), files.end());
    return c;
}

}  // namespace gearSPH
