#include "case/ControlDict.H"

#include <cmath>
#include <cstdio>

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

}  // namespace

WriteSchedule readWriteSchedule(const Dictionary& dict, std::optional<double> defaultInterval)
{
    // In the order of the C++ enum, so that the index of a word is its value.
    const std::vector<std::string> writeControls{"timeStep", "runTime", "adjustableRunTime"};
    // ESI OpenFOAM also takes "adjustable" for adjustableRunTime.
    std::vector<std::string> accepted = writeControls;
    accepted.push_back("adjustable");
    std::string control = dict.getWordOrDefault("writeControl", accepted, "timeStep");
    if (control == "adjustable") control = "adjustableRunTime";
    WriteSchedule s;
    s.control = toEnum<WriteControl>(control, writeControls);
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
    dict.rejectUnknownKeys();
    c.functions = hasFunctions ? dict.subDict("functions")
                               : Dictionary::parse("", dict.file());
    c.defaultsUsed = dict.defaultsUsed();
    return c;
}

}  // namespace gearSPH
