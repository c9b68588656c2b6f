#include "case/Case.H"

#include "dictionary/Dictionary.H"
#include "dictionary/FatalError.H"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace gearSPH
{

namespace po = boost::program_options;

namespace
{

std::vector<std::string> optionNames(const po::options_description& options)
{
    std::vector<std::string> names;
    for (const auto& option : options.options())
    {
        names.push_back(option->long_name());
    }
    return names;
}

std::string listOptions(const std::vector<std::string>& names)
{
    std::string list;
    for (const auto& name : names)
    {
        list += (list.empty() ? "-" : ", -") + name;
    }
    return list;
}

std::string usage(const ApplicationInfo& info, const po::options_description& options)
{
    std::ostringstream os;
    os << "Usage: " << info.name << " [OPTIONS]\n";
    if (!info.description.empty())
    {
        os << '\n' << info.description << '\n';
    }
    os << "\nOptions:\n" << optionsTable(options);
    return os.str();
}

// The option name as the user typed it, without dashes or "=value".
std::string bareName(std::string name)
{
    name.erase(0, name.find_first_not_of('-'));
    return name.substr(0, name.find('='));
}

}  // namespace

std::string optionsTable(const po::options_description& options)
{
    std::vector<std::pair<std::string, std::string>> rows;
    std::size_t width = 0;
    for (const auto& option : options.options())
    {
        std::string left = "  -" + option->long_name();
        if (option->semantic()->max_tokens() > 0)
        {
            left += " " + option->semantic()->name();
        }
        width = std::max(width, left.size());
        rows.emplace_back(left, option->description());
    }
    std::string table;
    for (const auto& [left, text] : rows)
    {
        table += left + std::string(width + 2 - left.size(), ' ') + text + '\n';
    }
    return table;
}

std::string singleDashed(std::string message)
{
    for (std::size_t at = message.find("'--"); at != std::string::npos; at = message.find("'--", at))
    {
        message.erase(at + 1, 1);
    }
    return message;
}

void setFoamCase(const std::filesystem::path& dir)
{
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(dir, ec).lexically_normal();
    if (!absolute.has_filename()) absolute = absolute.parent_path();  // "DIR/." is "DIR/"
    ::setenv("FOAM_CASE", absolute.string().c_str(), 1);
    ::setenv("FOAM_CASENAME", absolute.filename().string().c_str(), 1);
}

Case::Case(std::filesystem::path dir)
:
    dir_(std::move(dir))
{}

namespace
{

// The command line as a variables map; none after -help (the usage
// printed). A bad option is a FatalError with the valid options.
std::optional<po::variables_map> parseOptions(int argc, char* argv[], const ApplicationInfo& info)
{
    po::options_description options;
    options.add_options()
        ("case", po::value<std::string>()->value_name("DIR"),
         "the case folder (default: the current folder)")
        ("help", "print this usage and exit");
    if (info.postProcessing)
    {
        options.add_options()
            ("time", po::value<std::string>()->value_name("RANGES"),
             "times to process: comma-separated times and ranges,"
             " e.g. '0.1,0.5:1', ':0.5', '1:'")
            ("latestTime", po::bool_switch(), "the latest time (alone, or besides -time's)")
            ("noZero", po::bool_switch(), "leave out time 0");
    }
    options.add(info.extra);

    // OpenFOAM spells options with one dash; two are accepted too. No
    // abbreviations: OpenFOAM has none, and a guessed option is a surprise.
    const int style = (po::command_line_style::default_style
                       | po::command_line_style::allow_long_disguise)
                      & ~po::command_line_style::allow_guessing;

    po::variables_map vm;
    const std::string hint = "valid options: " + listOptions(optionNames(options))
                             + "; see " + info.name + " -help";
    try
    {
        const po::parsed_options parsed = po::command_line_parser(argc, argv)
                                              .options(options)
                                              .style(style)
                                              .run();
        // Words that are no option: OpenFOAM utilities take none, and a
        // case name without -case must not silently run in ".".
        const std::vector<std::string> stray =
            po::collect_unrecognized(parsed.options, po::include_positional);
        if (!stray.empty())
        {
            std::string words;
            for (const auto& word : stray)
            {
                words += (words.empty() ? "'" : " '") + word + "'";
            }
            throw FatalError(info.name + " takes options only, not " + words, {},
                             stray.size() == 1 && stray[0].find('-') != 0
                                 ? "for a case folder write -case " + stray[0]
                                 : hint);
        }
        po::store(parsed, vm);
        if (vm.count("help"))
        {
            std::cout << usage(info, options);
            return std::nullopt;
        }
        po::notify(vm);
    }
    catch (const po::unknown_option& e)
    {
        const std::string name = bareName(e.get_option_name());
        const std::string near = Dictionary::nearest(name, optionNames(options));
        // OpenFOAM's for a decomposed case: gearSPH shares memory instead.
        const bool parallel = name == "parallel";
        throw FatalError("unknown option '" + e.get_option_name() + "' for "
                         + info.name
                         + (parallel ? ": gearSPH runs on the threads of one machine, with no decomposed case"
                                     : near.empty() ? "" : "; did you mean '-" + near + "'?"),
                         {}, parallel ? "OMP_NUM_THREADS=N sets the threads (all cores by default); there is "
                                        "nothing to decomposePar" : hint);
    }
    catch (const po::error& e)
    {
        throw FatalError(std::string("bad command line for ") + info.name + ": " + singleDashed(e.what()), {},
                         hint);
    }
    return vm;
}

// A folder that can be the case: it exists and holds system/ (or time
// folders alone, results particlesToVTK can read).
void requireCaseFolder(const std::filesystem::path& dir)
{
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
    {
        throw FatalError("case folder '" + dir.string() + "' does not exist"
                         + (std::filesystem::exists(dir, ec) ? " (it is a file)" : ""),
                         {}, "-case names the folder that holds system/ and constant/");
    }
    if (!std::filesystem::is_directory(dir/"system", ec) && findTimes(dir).empty())
    {
        // Run from inside a case's system/ or constant/, or from a folder above the case.
        std::filesystem::path here = std::filesystem::absolute(dir, ec).lexically_normal();
        if (here.filename().empty()) here = here.parent_path();  // "/a/case/system/"
        const std::string inside = here.filename().string();
        const bool inCasePart = (inside == "system" || inside == "constant")
                                && std::filesystem::is_directory(dir/".."/"system", ec);
        throw FatalError("'" + dir.string() + "' (" + here.string() + ") is not a case folder: it has no "
                         "system/ folder and no time folders", {},
                         inCasePart ? "this is the case's " + inside + "/: run from the case folder above "
                                      "it (cd ..), or give -case .."
                                    : "cd to the case folder (the one that holds system/ and constant/), or "
                                      "give -case DIR");
    }
}

// -time, -latestTime and -noZero.
TimeSelection timeSelection(const po::variables_map& vm)
{
    TimeSelection selection;
    selection.latestTime = vm["latestTime"].as<bool>();
    selection.noZero = vm["noZero"].as<bool>();
    if (vm.count("time"))
    {
        selection.ranges = vm["time"].as<std::string>();
        if (selection.ranges.find_first_not_of(" \t") == std::string::npos)
        {
            throw FatalError("-time needs times or ranges", {},
                             "e.g. -time '0.1,0.5:1'");
        }
    }
    return selection;
}

}  // namespace

std::optional<Case> Case::fromCommandLine(int argc, char* argv[],
                                          ApplicationInfo info)
{
    std::optional<po::variables_map> vm = parseOptions(argc, argv, info);
    if (!vm) return std::nullopt;
    Case run(vm->count("case") ? (*vm)["case"].as<std::string>() : std::string("."));
    requireCaseFolder(run.dir_);
    setFoamCase(run.dir_);
    if (info.postProcessing) run.selection_ = timeSelection(*vm);
    run.options_ = std::move(*vm);
    return run;
}

std::vector<TimeDirectory> Case::selectedTimes() const
{
    const std::vector<TimeDirectory> all = times();
    if (all.empty())
    {
        throw FatalError("no time folders in " + displayPath(dir_), {},
                         "a case starts with its 0/ folder (see particleGen)");
    }
    return selectTimes(all, selection_);
}

}  // namespace gearSPH
