// postGearTemp: gear and oil temperature over the selected times,
//     CASE/postProcessing/postGearTemp/<firstTime>/gearTemperature.dat
//         (with -gear NAME, in postGearTemp_NAME/<firstTime>/)
//         Time, then per gear of system/gearDict the mass-weighted mean, min
//         and max temperature, then the same for the oil ('#' header,
//         tab-separated, as OpenFOAM's postProcessing files)
//     .../gearTemperature.gp   gnuplot script of the mean temperatures
//     .../gearTemperature.png  its plot, when gnuplot is installed
//     .../toothTemperature.dat the mass-weighted temperature of each tooth
//         of each gear (its particles above the root circle, by the tooth
//         whose centre line is nearest, in the gear's own frame) and its
//         change since the first time; which teeth the oil has cooled
//     .../toothTemperature.gp, .png  the change by tooth and time, a map
//
// Everything is read before anything is written, and each file is written
// under a temporary name and renamed: an error leaves no partial output.

#include "case/Case.H"
#include "case/WholeFile.H"
#include "dictionary/Dictionary.H"
#include "dictionary/FatalError.H"
#include "geometry/GearTrain.H"
#include "particles/FieldIO.H"
#include "particles/TemperatureStatistics.H"
#include "sph/LeapFrog.H"
#include "sph/Scene.H"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <utility>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

const char* const datName = "gearTemperature.dat";
const char* const plotName = "gearTemperature.png";
const char* const scriptName = "gearTemperature.gp";
const char* const toothDatName = "toothTemperature.dat";
const char* const toothPlotName = "toothTemperature.png";
const char* const toothScriptName = "toothTemperature.gp";

// A tooth counts as cooled when its drop since the first time is more than
// this share of the most-cooled tooth's (the paper's "about 3/4 of the
// small gear's circumference shows cooling", model.md §7).
constexpr double cooledShare = 0.1;
// Nor when that drop is round-off: a tooth's mean over its particles at
// 333 K moves by some 1e-13 K in a run whose oil has not reached it yet.
// 1e-10 of its temperature (3e-8 K) is far above that, far below any
// cooling the tutorials show (3e-4 K the least).
constexpr double roundOffShare = 1e-10;

struct Sample
{
    TimeDirectory time;
    GearAndOilTemperatures temperatures;
    std::vector<std::vector<TemperatureStatistics>> teeth;  // by body, by tooth
    double heatLag = 0;  // [s] how far its temperatures lag its time (a stop's write, heatInterval)
};

// The parts of a gear's surface that the tooth table averages: one per tooth
// (the particles above the root circle), or for a cylinder 36 sectors of
// 10 degrees over its outer tenth of radius.
struct Sectors
{
    int count;
    double innerRadius;  // [m] particles nearer the centre are left out
};

Sectors sectorsOf(const Gear& gear)
{
    if (gear.shape.isCylinder()) return {36, 0.9*gear.shape.tipRadius()};
    return {gear.shape.teeth(), gear.shape.rootRadius()};
}

// The temperature of each sector of a gear's particles, each taken to the
// gear's own frame (gearDict's tooth 0 on its +x, counted counter-clockwise)
// from where it was laid (its reference position, at t = 0): the angle the
// gear has turned through is the run's, which a restart that changed its
// speed or ramp keeps in the time state, not gearDict's. (gearDict's centre
// and phase must still be the run's.)
std::vector<TemperatureStatistics> toothTemperatures(const ParticleSet& particles, const Gear& gear)
{
    const Sectors sectors = sectorsOf(gear);
    std::vector<TemperatureStatistics> teeth(sectors.count);
    const double pitch = 2*pi/sectors.count;
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] != Kind::gear || particles.body[i] != gear.body) continue;
        const Vector2 p = rotated(particles.x0[i] - gear.centre, -gear.phase);
        if (p.norm() < sectors.innerRadius) continue;
        const long k = std::lround(std::atan2(p.y(), p.x())/pitch) % sectors.count;
        teeth[(k + sectors.count) % sectors.count].add(particles.mass[i], particles.T[i]);
    }
    return teeth;
}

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

// The scene of a case particleGen made (system/particleGenDict and sphDict
// there, as in every case gearSPHFoam runs), to check the gears' particles
// against gearDict as the solver does: a gearDict edited since particleGen
// (teeth, centre, phase...) would put the particles into another gear's
// teeth. A case of particles made otherwise has nothing to check them by.
struct GearCheck
{
    Scene scene;
    MadeGears made;  // laid once for every time folder
};
std::optional<GearCheck> gearCheckOf(const Case& run)
{
    std::error_code ec;
    for (const char* file : {"particleGenDict", "sphDict", "gearDict"})
    {
        if (!fs::is_regular_file(run.system(file), ec)) return std::nullopt;
    }
    Scene scene = Scene::read(run);
    if (scene.gears.empty()) return std::nullopt;  // gearsOf says so
    MadeGears made = madeGears(scene);
    return GearCheck{std::move(scene), std::move(made)};
}

Sample readSample(const Case& run, const TimeDirectory& time, const std::vector<Gear>& gears,
                  const std::vector<std::string>& names, const std::optional<GearCheck>& check)
{
    ParticleSet particles;
    TimeState state;
    try
    {
        particles = readTimeFolder(time.path, &state);
    }
    catch (const FatalError& e)
    {
        throw FatalError("cannot read time " + time.name + " (" + time.path.string()
                         + "): " + e.message(), e.where(), e.hint());
    }
    Sample sample{time, temperatureStatistics(particles, names, time.name + "/bodyId"), {}};
    // (Its warnings are the solver's, about a start's temperatures.)
    if (check) checkGearParticles(run, check->scene, check->made, particles, TimeState{}, time.name);
    for (const Gear& gear : gears) sample.teeth.push_back(toothTemperatures(particles, gear));
    sample.heatLag = LeapFrog::heatLag(state);
    return sample;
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
// The opening of a plot script: where it writes (`output` may be given
// with gnuplot -e "output='...'") and the PNG terminal of that size.
std::string scriptOpening(const std::string& what, const char* dat, const char* script,
                          const char* png, int width, int height)
{
    const std::string size = std::to_string(width) + "," + std::to_string(height);
    return "# " + what + ", from " + dat + " (written by postGearTemp).\n"
           "# Edit freely and re-plot in this folder with:  gnuplot " + script + "\n"
           "if (!exists(\"output\")) output = '" + png + "'\n"
           "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {\n"
           "    set terminal pngcairo size " + size + " font \",11\"\n"
           "} else {\n"
           "    set terminal png size " + size + "\n"
           "}\n"
           "set output output\n"
           "set datafile separator \"\\t\"\n";
}

std::string scriptText(const std::vector<std::string>& names, const std::vector<std::size_t>& bodies)
{
    std::ostringstream os;
    os << scriptOpening("Gear and oil mean temperature against time", datName, scriptName,
                        plotName, 1000, 800)
       << "set grid\n"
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

// A tooth's change since the first sample, at sample s (NaN where it has
// no particles then or at the first).
double toothChange(const std::vector<Sample>& samples, std::size_t s, std::size_t body,
                   std::size_t tooth)
{
    return samples[s].teeth[body][tooth].mean() - samples.front().teeth[body][tooth].mean();
}

// The centre line of a gear's tooth (or sector) k at t = 0, from +x,
// counter-clockwise in [0, 360) degrees: gearDict's tooth 0 lies at the
// gear's phase (on +x unless meshWith turned it).
double toothAngle(const Gear& gear, std::size_t k, std::size_t teeth)
{
    const double degrees = std::fmod(gear.phase*180/pi + 360.0*k/teeth, 360.0);
    return degrees < 0 ? degrees + 360 : degrees;
}

// What a gear's table parts are called: teeth, or a cylinder's sectors.
std::pair<const char*, const char*> partWords(const Gear& gear)
{
    return gear.shape.isCylinder() ? std::pair{"sector", "sectors"} : std::pair{"tooth", "teeth"};
}

// The teeth of a gear the oil has cooled by the last sample: those whose
// drop is more than cooledShare of the most-cooled tooth's and more than
// round-off (roundOffShare), of the teeth that have particles at the first
// and the last time.
struct CooledTeeth
{
    int cooled = 0;
    int teeth = 0;
    int mostCooled = -1;  // none cooled
    double largestDrop = 0;  // [K]
};

CooledTeeth cooledTeeth(const std::vector<Sample>& samples, std::size_t body)
{
    CooledTeeth c;
    const std::size_t last = samples.size() - 1;
    std::vector<double> drops;
    for (std::size_t k = 0; k < samples.front().teeth[body].size(); ++k)
    {
        drops.push_back(-toothChange(samples, last, body, k));
        if (!std::isnan(drops.back())) ++c.teeth;  // particles at both times
        if (drops.back() <= roundOffShare*std::abs(samples.front().teeth[body][k].mean())) drops.back() = 0;
        if (drops.back() > c.largestDrop) { c.largestDrop = drops.back(); c.mostCooled = int(k); }
    }
    if (c.largestDrop > 0)
    {
        c.cooled = int(std::count_if(drops.begin(), drops.end(),
                                     [&](double drop) { return drop > cooledShare*c.largestDrop; }));
    }
    return c;
}

std::string cooledSummary(const std::vector<Sample>& samples, const std::vector<Gear>& gears,
                          const std::vector<std::size_t>& bodies)
{
    std::ostringstream os;
    if (samples.size() < 2)
    {
        os << "Teeth cooled: one time selected (" << samples.front().time.name << "), and a change needs two "
              "(select more with -time, or give no time option for all)";
        return os.str();
    }
    os << "Teeth cooled since " << samples.front().time.name << " at " << samples.back().time.name
       << " (a drop of more than " << cooledShare << " of the most-cooled tooth's):";
    const char* separator = " ";
    for (std::size_t body : bodies)
    {
        const CooledTeeth c = cooledTeeth(samples, body);
        const auto [one, many] = partWords(gears[body]);
        os << separator << gears[body].name << " " << c.cooled << " of " << c.teeth << " " << many
           << " (" << std::lround(100.0*c.cooled/std::max(1, c.teeth)) << " %";
        if (c.mostCooled >= 0)
        {
            os << "; " << one << " " << c.mostCooled << " the most, by " << number(c.largestDrop, 4)
               << " K";
        }
        os << ")";
        separator = ", ";
    }
    return os.str();
}

// The heat each gear gave up from the first time to the last, Cp times
// the drop of its sum m T (a gear's particles keep their mass), and its
// mean rate: what a comparison of cooling methods compares, where the
// oil's mean temperature is diluted by the fresh oil a jet brings. ""
// without the case's materials (particles made otherwise) or two times.
std::string heatSummary(const std::vector<Sample>& samples, const std::vector<std::string>& names,
                        const std::vector<std::size_t>& bodies, const std::optional<GearCheck>& check)
{
    if (!check || samples.size() < 2) return "";
    // Over the times the temperatures hold (a stop's write lags its own).
    const double span = (samples.back().time.value - samples.back().heatLag)
                      - (samples.front().time.value - samples.front().heatLag);
    std::ostringstream os;
    os << "Heat the gears gave up from " << samples.front().time.name << " to " << samples.back().time.name
       << " (Cp x the drop of sum m T, per unit depth): ";
    std::string separator;
    for (std::size_t body : bodies)
    {
        const double heat = check->scene.gearMaterials[body].Cp
            *(samples.front().temperatures.gears[body].massT - samples.back().temperatures.gears[body].massT);
        os << separator << names[body] << " " << number(heat, 4) << " J/m (" << number(heat/span, 4)
           << " W/m on average)";
        separator = ", ";
    }
    for (const Sample* s : {&samples.front(), &samples.back()})
    {
        if (s->heatLag > 0)
        {
            os << "; " << s->time.name << "'s temperatures lag its time by " << number(s->heatLag, 3)
               << " s (a stop's write between write times, sphDict heatInterval)";
        }
    }
    return os.str();
}

std::string toothDatText(const std::vector<Sample>& samples, const std::vector<Gear>& gears,
                         const std::vector<std::size_t>& bodies, const std::string& summary)
{
    std::ostringstream os;
    os << "# Temperature of each tooth, mass-weighted over its particles above the root circle"
          " (a cylinder: 36 sectors of its outer tenth), taken in the gear's own frame, and its"
          " change since time " << samples.front().time.name << "; tooth 0 is gearDict's (at the"
          " gear's phase), counted counter-clockwise; angle: the tooth's centre line at t = 0,"
          " from +x\n# " << summary
       << "\n# One gnuplot block a gear (index";
    for (std::size_t b = 0; b < bodies.size(); ++b)
    {
        os << (b == 0 ? " " : ", ") << b << " " << gears[bodies[b]].name;
    }
    os << "), a line of teeth a time\n# Time [s]\ttooth\tangle [deg]\tT [K]\tchange [K]\n";
    for (std::size_t b = 0; b < bodies.size(); ++b)
    {
        if (b > 0) os << "\n\n";
        const std::size_t teeth = samples.front().teeth[bodies[b]].size();
        for (std::size_t s = 0; s < samples.size(); ++s)
        {
            if (s > 0) os << '\n';
            for (std::size_t k = 0; k < teeth; ++k)
            {
                os << number(samples[s].time.value) << '\t' << k << '\t'
                   << number(toothAngle(gears[bodies[b]], k, teeth)) << '\t'
                   << number(samples[s].teeth[bodies[b]][k].mean()) << '\t'
                   << number(toothChange(samples, s, bodies[b], k)) << '\n';
            }
        }
    }
    return os.str();
}

// The change by tooth and time, a map a gear: each (time, tooth) a box of
// its own colour, a tooth pitch high and the mean write interval wide, on
// one scale centred on no change (blue cooled, red heated).
std::string toothScriptText(const std::vector<Sample>& samples, const std::vector<Gear>& gears,
                            const std::vector<std::size_t>& bodies)
{
    double largest = 0;
    for (std::size_t body : bodies)
    {
        for (std::size_t s = 0; s < samples.size(); ++s)
        {
            for (std::size_t k = 0; k < samples[s].teeth[body].size(); ++k)
            {
                const double change = std::abs(toothChange(samples, s, body, k));
                if (change == change) largest = std::max(largest, change);
            }
        }
    }
    if (!(largest > 0)) largest = 1;
    const double halfInterval = 0.5*(samples.back().time.value - samples.front().time.value)
                                /double(samples.size() - 1);
    std::ostringstream os;
    os << scriptOpening("Each tooth's temperature change against time", toothDatName,
                        toothScriptName, toothPlotName, 1000, 150 + 350*int(bodies.size()))
       << "set palette defined (-1 \"blue\", 0 \"white\", 1 \"red\")\n"
          "set cbrange [" << number(-largest, 4) << ":" << number(largest, 4) << "]\n"
          "set cblabel \"Change since " << samples.front().time.name << " [K]\"\n"
          "set xlabel \"Time [s]\"\n"
          "set ylabel \"Tooth's centre at t = 0, from +x [deg]\"\n"
          "set xrange [" << number(samples.front().time.value - halfInterval) << ":"
       << number(samples.back().time.value + halfInterval) << "]\n"
          "set yrange [0:360]\n"
          "set ytics 45\n"
          "set multiplot layout " << bodies.size() << ",1 title \"Temperature change of each tooth\"\n";
    for (std::size_t b = 0; b < bodies.size(); ++b)
    {
        const double halfPitch = 180.0/double(samples.front().teeth[bodies[b]].size());
        os << "set title " << quotedForGnuplot(gears[bodies[b]].name) << " noenhanced\n"
           << "plot '" << toothDatName << "' index " << b << " using 1:3:(" << number(halfInterval)
           << "):(" << number(halfPitch) << "):5 with boxxyerror fillstyle solid noborder"
              " fillcolor palette notitle\n";
    }
    os << "unset multiplot\n";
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
bool plot(const fs::path& dir, const char* scriptName, const char* plotName)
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
            " plots the means (gearTemperature.png) when gnuplot is installed; and each"
            " tooth's temperature and change (toothTemperature.dat, .png), with the teeth"
            " the oil has cooled.";
        info.postProcessing = true;
        info.extra.add_options()
            ("gear", boost::program_options::value<std::string>()->value_name("NAME"),
             "only this gear of system/gearDict (and the oil), written to postProcessing/postGearTemp_NAME");
        const std::optional<Case> run = Case::fromCommandLine(argc, argv, std::move(info));
        if (!run)
        {
            return 0;
        }

        // (gearDict read once: its warnings said once.)
        const std::optional<GearCheck> check = gearCheckOf(*run);
        const std::vector<Gear> gears = check ? check->scene.gears : gearsOf(*run);
        const std::vector<std::string> names = gearNames(gears);
        const std::vector<std::size_t> bodies = chosenGears(*run, names);

        std::vector<Sample> samples;
        for (const TimeDirectory& time : run->selectedTimes())
        {
            samples.push_back(readSample(*run, time, gears, names, check));
        }
        warnEmpty(samples, names, bodies);
        printTable(samples, names, bodies);

        // One gear's files beside all gears', not over them (a script reads
        // the gears' columns by position).
        const std::string folder = run->options().count("gear")
            ? "postGearTemp_" + run->options()["gear"].as<std::string>() : "postGearTemp";
        const fs::path dir = run->dir()/"postProcessing"/folder/samples.front().time.name;
        fs::create_directories(dir);
        writeWholeFile(dir/datName, datText(samples, names, bodies));
        writeWholeFile(dir/scriptName, scriptText(names, bodies));
        const std::string summary = cooledSummary(samples, gears, bodies);
        writeWholeFile(dir/toothDatName, toothDatText(samples, gears, bodies, summary));
        const std::string heat = heatSummary(samples, names, bodies, check);
        std::cout << '\n' << summary << '\n' << (heat.empty() ? "" : heat + "\n") << "\nWrote "
                  << (dir/datName).string() << "\nWrote " << (dir/toothDatName).string() << std::endl;
        std::vector<std::pair<const char*, const char*>> plots{{scriptName, plotName}};
        std::error_code ec;
        // A map of change against time needs two times.
        if (samples.size() >= 2)
        {
            writeWholeFile(dir/toothScriptName, toothScriptText(samples, gears, bodies));
            plots.emplace_back(toothScriptName, toothPlotName);
        }
        else
        {
            fs::remove(dir/toothScriptName, ec);  // they would show older data
            fs::remove(dir/toothPlotName, ec);
            std::cout << "One time selected: no map of the teeth's change" << std::endl;
        }
        const bool gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
        for (const auto& [script, png] : plots)
        {
            if (gnuplot)
            {
                if (plot(dir, script, png)) std::cout << "Wrote " << (dir/png).string() << std::endl;
            }
            else
            {
                fs::remove(dir/png, ec);  // it would show older data
                std::cout << "gnuplot is not installed: no plot; " << (dir/script).string()
                          << " plots it once it is (Debian: gnuplot-nox)" << std::endl;
            }
        }
        return 0;
    });
}
