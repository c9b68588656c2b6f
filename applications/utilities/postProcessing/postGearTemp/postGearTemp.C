// postGearTemp: gear and oil temperature over the selected times,
//     CASE/postProcessing/postGearTemp/<firstTime>/gearTemperature.dat
//         Time, then per gear of system/gearDict the mass-weighted mean, min
//         and max temperature, then the same for the oil ('#' header,
//         tab-separated, as OpenFOAM's postProcessing files)
//     .../gearTemperature.gp   gnuplot script of the mean temperatures
//     .../gearTemperature.png  its plot, when gnuplot is installed
//
// Everything is read before anything is written, and each file is written
// under a temporary name and renamed: an error leaves no partial output.

#include "case/Case.H"
#include "dictionary/Dictionary.H"
#include "dictionary/FatalError.H"
#include "geometry/GearTrain.H"
#include "particles/FieldIO.H"
#include "particles/TemperatureStatistics.H"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

const char* const datName = "gearTemperature.dat";
const char* const plotName = "gearTemperature.png";
const char* const scriptName = "gearTemperature.gp";

struct Sample
{
    TimeDirectory time;
    GearAndOilTemperatures temperatures;
};

std::string number(double value, int digits = 12)
{
    char text[64];
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    return text;
}

// The gears of system/gearDict, in body order.
std::vector<Gear> gearsOf(const Case& run)
{
    const fs::path file = run.system("gearDict");
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
    {
        throw FatalError("no gears: " + file.string() + " does not exist", {},
                         "postGearTemp averages the temperature of the gears that"
                         " system/gearDict defines (see tutorials/oilPool/system/gearDict)");
    }
    const Dictionary gearDict = Dictionary::read(file);
    std::vector<Gear> gears = readGears(gearDict);
    if (gears.empty())
    {
        gearDict.fail("gears", "no gears in " + file.string(),
                      "its 'gears' dictionary names each gear as a sub-dictionary");
    }
    return gears;
}

// The bodies to write: all, or the one -gear names.
std::vector<std::size_t> chosenGears(const Case& run, const std::vector<std::string>& names)
{
    std::vector<std::size_t> bodies;
    if (!run.options().count("gear"))
    {
        for (std::size_t body = 0; body < names.size(); ++body)
        {
            bodies.push_back(body);
        }
        return bodies;
    }
    const std::string wanted = run.options()["gear"].as<std::string>();
    for (std::size_t body = 0; body < names.size(); ++body)
    {
        if (names[body] == wanted)
        {
            return {body};
        }
    }
    const std::string near = Dictionary::nearest(wanted, names);
    throw FatalError("-gear '" + wanted + "': no such gear in system/gearDict"
                     + (near.empty() ? "" : "; did you mean '" + near + "'?"),
                     {}, "gears: " + joined(names));
}

Sample readSample(const TimeDirectory& time, const std::vector<std::string>& names)
{
    ParticleSet particles;
    try
    {
        particles = readTimeFolder(time.path);
    }
    catch (const FatalError& e)
    {
        throw FatalError("cannot read time " + time.name + " (" + time.path.string()
                         + "): " + e.message(), e.where(), e.hint());
    }
    return {time, temperatureStatistics(particles, names, time.name + "/bodyId")};
}

// Writes text to file through a temporary file in the same folder, so that
// file is the old one or the whole new one, never a part.
void writeAtomically(const fs::path& file, const std::string& text)
{
    const fs::path temporary = file.parent_path()
        /("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
    {
        std::ofstream out(temporary, std::ios::binary);
        out << text;
        out.close();
        if (!out)
        {
            std::error_code ec;
            fs::remove(temporary, ec);
            throw FatalError("cannot write " + file.string());
        }
    }
    std::error_code ec;
    fs::rename(temporary, file, ec);
    if (ec)
    {
        fs::remove(temporary, ec);
        throw FatalError("cannot write " + file.string() + ": " + ec.message());
    }
}

std::string datText(const std::vector<Sample>& samples, const std::vector<std::string>& names,
                    const std::vector<std::size_t>& bodies)
{
    std::ostringstream os;
    os << "# Gear and oil temperature: mass-weighted mean sum(m T)/sum(m), min and max"
          " over the particles of each gear (system/gearDict) and of the oil\n";
    os << "# Time [s]";
    for (std::size_t body : bodies)
    {
        for (const char* q : {"mean", "min", "max"})
        {
            os << '\t' << names[body] << ':' << q << " [K]";
        }
    }
    for (const char* q : {"mean", "min", "max"})
    {
        os << "\toil:" << q << " [K]";
    }
    os << '\n';
    // NaN (no particles) is written "nan", which gnuplot skips.
    auto put = [&](const TemperatureStatistics& s)
    {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        os << '\t' << number(s.mean()) << '\t' << number(s.empty() ? nan : s.min)
           << '\t' << number(s.empty() ? nan : s.max);
    };
    for (const Sample& sample : samples)
    {
        os << number(sample.time.value);
        for (std::size_t body : bodies)
        {
            put(sample.temperatures.gears[body]);
        }
        put(sample.temperatures.oil);
        os << '\n';
    }
    return os.str();
}

// A gnuplot single-quoted string (a quote is doubled).
std::string quotedForGnuplot(const std::string& text)
{
    std::string quoted = "'";
    for (char c : text)
    {
        quoted += c == '\'' ? std::string("''") : std::string(1, c);
    }
    return quoted + "'";
}

// The plot script, to be run in its own folder; `output` may be given
// (gnuplot -e "output='...'") to plot elsewhere. Two panels, gears above
// and oil below, each on its own scale: in the paper's 0.7 s a gear with
// real properties changes by hundredths of a kelvin, which one axis from
// 293 K to 333 K would show as flat lines. The key gives each start value.
std::string scriptText(const std::vector<std::string>& names, const std::vector<std::size_t>& bodies)
{
    std::ostringstream os;
    os << "# Gear and oil mean temperature against time, from " << datName
       << " (written by postGearTemp).\n"
          "# Edit freely and re-plot in this folder with:  gnuplot " << scriptName << "\n"
          "if (!exists(\"output\")) output = '" << plotName << "'\n"
          "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {\n"
          "    set terminal pngcairo size 1000,800 font \",11\"\n"
          "} else {\n"
          "    set terminal png size 1000,800\n"
          "}\n"
          "set output output\n"
          "set datafile separator \"\\t\"\n"
          "set grid\n"
          "set key top right noenhanced\n"
          "set format y \"%.7g\"\n"
          "set multiplot layout 2,1 title \"Mass-weighted mean temperature of the gears and the oil\"\n"
          "set ylabel \"Gear temperature [K]\"\n"
          "plot";
    const char* separator = " ";
    int column = 2;
    for (std::size_t body : bodies)
    {
        os << separator << "'" << datName << "' using 1:" << column
           << " with linespoints title " << quotedForGnuplot(names[body] + " (gear)");
        separator = ", \\\n     ";
        column += 3;
    }
    os << "\nset xlabel \"Time [s]\"\n"
          "set ylabel \"Oil temperature [K]\"\n"
          "plot '" << datName << "' using 1:" << column
       << " with linespoints dashtype 2 title 'oil'\n"
          "unset multiplot\n";
    return os.str();
}

// A shell single-quoted word.
std::string quotedForShell(const std::string& text)
{
    std::string quoted = "'";
    for (char c : text)
    {
        quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return quoted + "'";
}

// Runs the script in dir into a temporary PNG and renames it; returns false
// (having said why, and left no PNG) if gnuplot fails.
bool plot(const fs::path& dir)
{
    const std::string pid = std::to_string(::getpid());
    const std::string temporary = "." + std::string(plotName) + ".tmp" + pid;
    const std::string log = "." + std::string(scriptName) + ".log" + pid;
    const std::string command = "cd " + quotedForShell(dir.string())
        + " && gnuplot -e " + quotedForShell("output=" + quotedForGnuplot(temporary))
        + " " + scriptName + " > " + log + " 2>&1";
    const int status = std::system(command.c_str());
    std::error_code ec;
    bool ok = status == 0 && fs::is_regular_file(dir/temporary, ec)
              && fs::file_size(dir/temporary, ec) > 0;
    if (ok)
    {
        fs::rename(dir/temporary, dir/plotName, ec);
        ok = !ec;
    }
    if (!ok)
    {
        std::ifstream in(dir/log);
        std::stringstream text;
        text << in.rdbuf();
        std::cerr << "--> gearSPH WARNING: gnuplot could not plot " << (dir/scriptName).string()
                  << "; no " << plotName << " written" << (text.str().empty() ? "" : ":\n")
                  << text.str() << std::endl;
        fs::remove(dir/temporary, ec);
        fs::remove(dir/plotName, ec);  // it would show older data
    }
    fs::remove(dir/log, ec);
    return ok;
}

void printTable(const std::vector<Sample>& samples, const std::vector<std::string>& names,
                const std::vector<std::size_t>& bodies)
{
    std::vector<std::string> headers{"Time [s]"};
    for (std::size_t body : bodies)
    {
        headers.push_back(names[body] + " [K]");
    }
    headers.push_back("oil [K]");
    std::size_t width = 12;
    for (const std::string& h : headers)
    {
        width = std::max(width, h.size() + 2);
    }
    std::cout << "Mass-weighted mean temperature\n";
    for (const std::string& h : headers)
    {
        std::cout << std::left << std::setw(int(width)) << h;
    }
    std::cout << '\n';
    for (const Sample& sample : samples)
    {
        std::cout << std::setw(int(width)) << sample.time.name;
        for (std::size_t body : bodies)
        {
            std::cout << std::setw(int(width)) << number(sample.temperatures.gears[body].mean(), 7);
        }
        std::cout << std::setw(int(width)) << number(sample.temperatures.oil.mean(), 7) << '\n';
    }
    std::cout << std::right << std::flush;
}

// One warning per gear (and for the oil) that has no particles at some time.
void warnEmpty(const std::vector<Sample>& samples, const std::vector<std::string>& names,
               const std::vector<std::size_t>& bodies)
{
    auto warn = [&](const std::string& what, auto empty)
    {
        std::vector<std::string> times;
        for (const Sample& sample : samples)
        {
            if (empty(sample)) times.push_back(sample.time.name);
        }
        if (!times.empty())
        {
            std::cerr << "--> gearSPH WARNING: " << what << " has no particles at time"
                      << (times.size() == 1 ? " " : "s ") << joined(times)
                      << "; its temperatures are written as nan" << std::endl;
        }
    };
    for (std::size_t body : bodies)
    {
        warn("gear '" + names[body] + "'",
             [body](const Sample& s) { return s.temperatures.gears[body].empty(); });
    }
    warn("the oil", [](const Sample& s) { return s.temperatures.oil.empty(); });
}

}  // namespace

int main(int argc, char* argv[])
{
    return runGuarded([&]
    {
        ApplicationInfo info;
        info.name = "postGearTemp";
        info.description =
            "Writes the mass-weighted mean, min and max temperature of each gear of"
            " system/gearDict and of the oil over the selected times to"
            " CASE/postProcessing/postGearTemp/<firstTime>/gearTemperature.dat, and"
            " plots the means (gearTemperature.png) when gnuplot is installed.";
        info.postProcessing = true;
        info.extra.add_options()
            ("gear", boost::program_options::value<std::string>()->value_name("NAME"),
             "only this gear of system/gearDict (and the oil)");
        const std::optional<Case> run = Case::fromCommandLine(argc, argv, std::move(info));
        if (!run)
        {
            return 0;
        }

        const std::vector<std::string> names = gearNames(gearsOf(*run));
        const std::vector<std::size_t> bodies = chosenGears(*run, names);

        std::vector<Sample> samples;
        for (const TimeDirectory& time : run->selectedTimes())
        {
            samples.push_back(readSample(time, names));
        }
        warnEmpty(samples, names, bodies);
        printTable(samples, names, bodies);

        const fs::path dir = run->dir()/"postProcessing"/"postGearTemp"/samples.front().time.name;
        fs::create_directories(dir);
        writeAtomically(dir/datName, datText(samples, names, bodies));
        writeAtomically(dir/scriptName, scriptText(names, bodies));
        std::cout << "\nWrote " << (dir/datName).string() << std::endl;
        if (std::system("command -v gnuplot > /dev/null 2>&1") == 0)
        {
            if (plot(dir))
            {
                std::cout << "Wrote " << (dir/plotName).string() << std::endl;
            }
        }
        else
        {
            std::error_code ec;
            fs::remove(dir/plotName, ec);  // it would show older data
            std::cout << "gnuplot is not installed: no plot; " << (dir/scriptName).string()
                      << " plots " << datName << " once it is (Debian: gnuplot-nox)"
                      << std::endl;
        }
        return 0;
    });
}
