// particlesToVTK: the particles of each selected time as VTK for ParaView,
//     CASE/VTK/particles_<time>.vtp   one PolyData file a time
//     CASE/VTK/particles.pvd          the time series (open this one)

#include "case/Case.H"
#include "dictionary/FatalError.H"
#include "particles/FieldIO.H"
#include "particles/VtkWriter.H"

#include <iostream>
#include <map>

using namespace gearSPH;

int main(int argc, char* argv[])
{
    return runGuarded([&]
    {
        ApplicationInfo info;
        info.name = "particlesToVTK";
        info.description =
            "Writes the particles of each selected time as CASE/VTK/particles_<time>.vtp"
            " and the series CASE/VTK/particles.pvd for ParaView.";
        info.postProcessing = true;
        info.extra.add_options()
            ("ascii", "write readable ascii numbers instead of base64 binary");
        const std::optional<Case> run = Case::fromCommandLine(argc, argv, std::move(info));
        if (!run)
        {
            return 0;
        }
        const VtkFormat format =
            run->options().count("ascii") ? VtkFormat::ascii : VtkFormat::binary;
        const std::filesystem::path vtkDir = run->dir()/"VTK";

        // VTK/ appears only once there is something to put in it: a bad
        // selection or an unreadable first time leaves no output behind.
        for (const TimeDirectory& time : run->selectedTimes())
        {
            const ParticleSet particles = readTimeFolder(time.path);
            std::filesystem::create_directories(vtkDir);
            const std::string name = "particles_" + time.name + ".vtp";
            writeVtp(vtkDir/name, particles, time.value, format);
            std::cout << "Time = " << time.name << ": wrote " << (vtkDir/name).string()
                      << " (" << particles.size() << " particles)" << std::endl;
        }

        // The series holds every time converted so far, this run or an
        // earlier one (-latestTime during a run adds one time after
        // another), but no file whose time folder is gone.
        std::map<std::string, double> times;
        for (const TimeDirectory& time : run->times())
        {
            times[time.name] = time.value;
        }
        std::vector<VtkSeriesEntry> series;
        for (const auto& entry : std::filesystem::directory_iterator(vtkDir))
        {
            const std::string file = entry.path().filename().string();
            const std::string prefix = "particles_", suffix = ".vtp";
            if (file.size() > prefix.size() + suffix.size()
                && file.compare(0, prefix.size(), prefix) == 0
                && file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0)
            {
                const std::string name = file.substr(
                    prefix.size(), file.size() - prefix.size() - suffix.size());
                const auto found = times.find(name);
                if (found != times.end())
                {
                    series.push_back({found->second, file});
                }
            }
        }
        writePvd(vtkDir/"particles.pvd", series);
        std::cout << "Wrote " << (vtkDir/"particles.pvd").string() << " ("
                  << series.size() << (series.size() == 1 ? " time)" : " times)")
                  << std::endl;
        return 0;
    });
}
