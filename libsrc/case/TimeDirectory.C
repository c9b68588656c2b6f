#include "case/TimeDirectory.H"

#include "dictionary/FatalError.H"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <system_error>

namespace gearSPH
{

std::string timeName(double t, TimeFormat format, int precision)
{
    // -0 and values that round to zero must not make a folder "-0".
    if (t == 0)
    {
        t = 0;
    }
    char buffer[512];
    switch (format)
    {
        case TimeFormat::fixed:
            std::snprintf(buffer, sizeof buffer, "%.*f", precision, t);
            break;
        case TimeFormat::scientific:
            std::snprintf(buffer, sizeof buffer, "%.*e", precision, t);
            break;
        case TimeFormat::general:
        default:
            // std::ostream's default float format at this precision is %g.
            std::snprintf(buffer, sizeof buffer, "%.*g", precision, t);
            break;
    }
    return buffer;
}

bool namesTime(const std::string& name, double t)
{
    for (const TimeFormat format : {TimeFormat::general, TimeFormat::fixed, TimeFormat::scientific})
    {
        for (int precision = 0; precision <= 17; ++precision)
        {
            if (timeName(t, format, precision) == name) return true;
        }
    }
    return false;
}

namespace
{

// The whole of text as a finite number, or false. Leading blanks and signs
// that strtod would skip are not accepted: "  1" or "+1" is no folder name
// OpenFOAM writes, and "inf"/"nan" are no times.
bool parseTime(const std::string& text, double& value)
{
    if (text.empty())
    {
        return false;
    }
    const char c = text[0];
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.'))
    {
        return false;
    }
    const char* begin = text.c_str();
    char* end = nullptr;
    value = std::strtod(begin, &end);
    return end == begin + text.size() && std::isfinite(value);
}

// Two times are the same within a relative 1e-9 (OpenFOAM compares times
// with a tolerance too): -time 0.3 finds the folder 0.3 whatever the
// rounding of the value that named it.
bool sameTime(double a, double b)
{
    return std::abs(a - b) <= 1e-9*std::max(std::abs(a), std::abs(b));
}

std::string caseName(const std::vector<TimeDirectory>& times)
{
    if (times.empty())
    {
        return "the case";
    }
    return displayPath(times.front().path.parent_path());
}

std::string available(const std::vector<TimeDirectory>& times)
{
    if (times.empty())
    {
        return "none";
    }
    // A long run has hundreds of times; the first and last few say enough.
    std::string list;
    const std::size_t n = times.size();
    for (std::size_t i = 0; i < n; ++i)
    {
        if (n > 12 && i == 5)
        {
            list += ", ...";
            i = n - 5;
        }
        list += (list.empty() ? "" : ", ") + times[i].name;
    }
    return list;
}

struct TimeRange
{
    std::string text;
    bool single = false;
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
};

const char* rangeHint =
    "-time takes comma-separated times and ranges, e.g. "
    "-time '0.1,0.5:1' or -time ':0.5' or -time '1:'";

std::string trim(const std::string& s)
{
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos)
    {
        return {};
    }
    const auto e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

double parseBound(const std::string& bound, const std::string& item)
{
    double value = 0;
    if (!parseTime(bound, value) && !(bound.size() > 1 && bound[0] == '+'
                                      && parseTime(bound.substr(1), value)))
    {
        throw FatalError("malformed -time '" + item + "': '" + bound
                         + "' is not a number", {}, rangeHint);
    }
    return value;
}

std::vector<TimeRange> parseRanges(const std::string& ranges)
{
    std::vector<TimeRange> result;
    std::size_t start = 0;
    while (true)
    {
        const std::size_t comma = ranges.find(',', start);
        const std::string item = trim(ranges.substr(start, comma - start));
        if (item.empty())
        {
            throw FatalError("malformed -time '" + ranges + "': empty item",
                             {}, rangeHint);
        }
        TimeRange range;
        range.text = item;
        const std::size_t colon = item.find(':');
        if (colon == std::string::npos)
        {
            range.single = true;
            range.lower = range.upper = parseBound(item, item);
        }
        else
        {
            if (item.find(':', colon + 1) != std::string::npos)
            {
                throw FatalError("malformed -time '" + item
                                 + "': more than one ':'", {}, rangeHint);
            }
            const std::string lo = trim(item.substr(0, colon));
            const std::string hi = trim(item.substr(colon + 1));
            if (!lo.empty())
            {
                range.lower = parseBound(lo, item);
            }
            if (!hi.empty())
            {
                range.upper = parseBound(hi, item);
            }
            if (range.lower > range.upper)
            {
                throw FatalError("malformed -time '" + item
                                 + "': the lower bound is above the upper",
                                 {}, "a range is written low:high");
            }
        }
        result.push_back(range);
        if (comma == std::string::npos)
        {
            break;
        }
        start = comma + 1;
    }
    return result;
}

}  // namespace

std::string displayPath(const std::filesystem::path& dir)
{
    std::error_code ec;
    std::filesystem::path p = std::filesystem::absolute(dir, ec).lexically_normal();
    if (ec)
    {
        return dir.string();
    }
    if (p.filename().empty() && p.has_relative_path())
    {
        p = p.parent_path();
    }
    return p.string();
}

std::string setAsideName(const std::string& timeName)
{
    return "." + timeName + ".old.writing";
}

namespace
{

bool endsWith(const std::string& name, const std::string& suffix)
{
    return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Listed first: the repairs rename and remove entries.
std::vector<std::string> entryNames(const std::filesystem::path& caseDir)
{
    std::vector<std::string> names;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(caseDir, ec), end; !ec && it != end; it.increment(ec))
    {
        names.push_back(it->path().filename().string());
    }
    return names;
}

// The time a set-aside name holds (".0.1.old.writing": "0.1"); "" for any
// other name.
std::string setAsideTime(const std::string& name)
{
    const std::string setAside = setAsideName("").substr(1);  // ".old.writing"
    if (name.size() <= setAside.size() + 1 || name[0] != '.' || !endsWith(name, setAside)) return "";
    const std::string time = name.substr(1, name.size() - 1 - setAside.size());
    double value = 0;
    return parseTime(time, value) ? time : "";
}

}  // namespace

bool isUnfinishedWrite(const std::string& name)
{
    const std::string suffix = ".writing";
    return name.size() > suffix.size() + 1 && name[0] == '.' && endsWith(name, suffix);
}

std::vector<std::string> putBackSetAsideTimes(const std::filesystem::path& caseDir)
{
    std::vector<std::string> putBack;
    for (const std::string& name : entryNames(caseDir))
    {
        const std::string time = setAsideTime(name);
        std::error_code ec;
        if (time.empty() || std::filesystem::exists(caseDir/time, ec) || ec) continue;
        std::filesystem::rename(caseDir/name, caseDir/time, ec);
        if (!ec) putBack.push_back(time);
    }
    std::sort(putBack.begin(), putBack.end());
    return putBack;
}

std::vector<std::string> removeUnfinishedWrites(const std::filesystem::path& caseDir)
{
    std::vector<std::string> removed;
    for (const std::string& name : entryNames(caseDir))
    {
        if (!isUnfinishedWrite(name)) continue;
        std::error_code ec;
        // A set-aside time whose folder is missing is that time's only copy:
        // it is the writer's to put back (putBackSetAsideTimes), not to remove.
        const std::string time = setAsideTime(name);
        if (!time.empty() && !std::filesystem::exists(caseDir/time, ec)) continue;
        // Only folders (a link is not followed, and left).
        const std::filesystem::path path = caseDir/name;
        if (!std::filesystem::is_directory(std::filesystem::symlink_status(path, ec))) continue;
        if (std::filesystem::remove_all(path, ec) != static_cast<std::uintmax_t>(-1) && !ec) removed.push_back(name);
    }
    std::sort(removed.begin(), removed.end());
    return removed;
}

std::vector<TimeDirectory> findTimes(const std::filesystem::path& caseDir)
{
    std::vector<TimeDirectory> times;
    std::error_code ec;
    std::filesystem::directory_iterator it(caseDir, ec);
    if (ec)
    {
        throw FatalError("cannot list the case folder " + caseDir.string()
                         + ": " + ec.message());
    }
    for (const auto& entry : it)
    {
        const std::string name = entry.path().filename().string();
        double value = 0;
        // Hidden names are not times: folders being written (".0.1.writing"),
        // set aside (".0.1.old.writing") or purged (".0.1.purged.writing").
        if (name.empty() || name[0] == '.' || !parseTime(name, value))
        {
            continue;
        }
        std::error_code dirEc;
        if (!entry.is_directory(dirEc))
        {
            continue;
        }
        times.push_back({value, name, entry.path()});
    }
    std::sort(times.begin(), times.end(),
              [](const TimeDirectory& a, const TimeDirectory& b)
              { return a.value < b.value || (a.value == b.value && a.name < b.name); });
    // Two names of one time (0.05 and 0.050): which is the run's cannot be
    // told, and each would be read, or written to ParaView, as that time.
    for (std::size_t k = 1; k < times.size(); ++k)
    {
        if (times[k].value != times[k - 1].value) continue;
        throw FatalError("the time folders " + times[k - 1].name + " and " + times[k].name + " in "
                         + displayPath(caseDir) + " name one time, t = " + str(times[k].value) + " s", {},
                         "remove the one that is not this run's (a copy, a folder renamed, or a time "
                         "written again under another timeFormat or timePrecision)");
    }
    return times;
}

std::string fieldFilesHint()
{
    std::string names;
    for (const char* name : fieldFileNames) names += std::string(name) + ", ";
    return "every time folder holds " + names.substr(0, names.size() - 2) + " and uniform/time";
}

void requireFieldFiles(const std::filesystem::path& timeDir, bool withState)
{
    std::vector<std::string> missing;
    std::size_t present = 0;
    std::error_code ec;
    std::vector<std::string> names(fieldFileNames.begin(), fieldFileNames.end());
    if (withState) names.push_back("uniform/time");
    for (const std::string& name : names)
    {
        if (std::filesystem::is_regular_file(timeDir/name, ec)) ++present;
        else missing.push_back(name);
    }
    if (missing.empty()) return;
    const std::string hint = fieldFilesHint() + "; remove the folder if it is not a time of this case";
    if (present == 0)
    {
        throw FatalError("time folder " + timeDir.string() + " holds no field files (it is empty or not a "
                         "time folder)", inFile(timeDir), hint);
    }
    throw FatalError("missing field file" + std::string(missing.size() > 1 ? "s" : "") + " in time folder "
                     + timeDir.string() + ": " + joined(missing), inFile(timeDir/missing.front()), hint);
}

namespace
{

// The candidates a time of -time names, marked in take. OpenFOAM takes the
// nearest time however far it is, so a mistyped -time silently
// post-processes another time; here only a time that matches counts, and a
// missing one is an error.
void takeSingleTime(const std::vector<TimeDirectory>& times, const std::vector<TimeDirectory>& candidates,
                    const TimeSelection& selection, const TimeRange& range, std::vector<char>& take)
{
    bool found = false;
    for (std::size_t i = 0; i < candidates.size(); ++i)
    {
        if (sameTime(candidates[i].value, range.lower))
        {
            take[i] = found = true;
        }
    }
    if (!found && selection.noZero && sameTime(range.lower, 0)
        && std::any_of(times.begin(), times.end(), [](const TimeDirectory& t) { return t.value == 0; }))
    {
        throw FatalError("time " + range.text + " (from -time) is left out by -noZero", {},
                         "give -noZero or -time 0, not both");
    }
    if (!found && !candidates.empty())
    {
        const auto nearest = std::min_element(candidates.begin(), candidates.end(),
            [&](const TimeDirectory& a, const TimeDirectory& b)
            { return std::abs(a.value - range.lower) < std::abs(b.value - range.lower); });
        throw FatalError("time " + range.text + " (from -time) is not a"
                         " time folder in " + caseName(times)
                         + " (available: " + available(candidates)
                         + ")", {}, "the nearest is " + nearest->name + ": give -time "
                         + nearest->name + " (OpenFOAM would take it without a word)");
    }
}

// The candidates in -time's range, marked in take.
void takeRange(const std::vector<TimeDirectory>& candidates, const TimeRange& range, std::vector<char>& take)
{
    for (std::size_t i = 0; i < candidates.size(); ++i)
    {
        const double t = candidates[i].value;
        if ((t >= range.lower || sameTime(t, range.lower))
            && (t <= range.upper || sameTime(t, range.upper)))
        {
            take[i] = true;
        }
    }
}

// The FatalError of a selection that takes no time.
[[noreturn]] void refuseEmptySelection(const std::vector<TimeDirectory>& times, const TimeSelection& selection)
{
    std::string what;
    if (!trim(selection.ranges).empty())
    {
        what += " -time '" + selection.ranges + "'";
    }
    if (selection.noZero)
    {
        what += " -noZero";
    }
    if (selection.latestTime)
    {
        what += " -latestTime";
    }
    throw FatalError("no time folders selected in " + caseName(times)
                     + " (available: " + available(times) + ")", {},
                     what.empty() ? std::string{}
                                  : "the selection was" + what);
}

}  // namespace

std::vector<TimeDirectory> selectTimes(const std::vector<TimeDirectory>& times,
                                       const TimeSelection& selection)
{
    if (times.empty())
    {
        throw FatalError("no time folders in " + caseName(times));
    }
    std::vector<TimeDirectory> candidates;
    for (const auto& t : times)
    {
        if (!(selection.noZero && t.value == 0))
        {
            candidates.push_back(t);
        }
    }

    std::vector<TimeDirectory> chosen;
    if (trim(selection.ranges).empty())
    {
        chosen = candidates;
    }
    else
    {
        std::vector<char> take(candidates.size(), false);
        for (const TimeRange& range : parseRanges(selection.ranges))
        {
            if (range.single) takeSingleTime(times, candidates, selection, range, take);
            else takeRange(candidates, range, take);
        }
        for (std::size_t i = 0; i < candidates.size(); ++i)
        {
            if (take[i])
            {
                chosen.push_back(candidates[i]);
            }
        }
    }

    // -latestTime alone takes the latest time; with -time, the latest as
    // well as those -time selects (OpenFOAM's timeSelector::select).
    if (selection.latestTime && !candidates.empty())
    {
        if (trim(selection.ranges).empty()) chosen.clear();
        if (chosen.empty() || chosen.back().name != candidates.back().name) chosen.push_back(candidates.back());
    }
    if (chosen.empty()) refuseEmptySelection(times, selection);
    return chosen;
}

}  // namespace gearSPH
