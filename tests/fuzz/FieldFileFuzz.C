// libFuzzer target: the field-file reader (readTimeFolder). An input is one
// byte that picks a file of a valid three-particle time folder (bits 0-3:
// which of the ten files, modulo ten; bit 4: the ascii or the binary
// folder), then that file's new content. Reading the folder must either
// succeed or be refused with a FatalError; a crash, a hang, a sanitizer
// report or any other exception is a bug. Build and run: tests/fuzz/run.

#include "particles/FieldIO.H"

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include <unistd.h>

namespace
{

using namespace gearSPH;
namespace fs = std::filesystem;

const std::array<const char*, 10> fileNames{
    "positions", "U", "rho", "p", "T", "mass", "kind", "bodyId",
    "referencePositions", "uniform/time"};

// The two valid folders the inputs edit: written once per process, removed
// at its end.
struct TemplateFolders
{
    fs::path dir = fs::temp_directory_path()
                 /("gearSPH-fuzz-fields-" + std::to_string(::getpid()));

    TemplateFolders()
    {
        fs::remove_all(dir);
        fs::create_directories(dir);
        ParticleSet s;
        s.add(Vector2(0.001, 0.002), Vector2(0.1, -0.2), 800, 293, 0.0032, Kind::fluid, -1);
        s.add(Vector2(0.003, 0.004), Vector2(0, 0), 801, 333, 0.0063, Kind::gear, 0);
        s.add(Vector2(-0.005, 0.006), Vector2(0, 0), 799, 293, 0.0032, Kind::wall, -1);
        TimeState state;
        state.value = 0.05;
        state.index = 5000;
        state.deltaT = 1e-5;
        state.deltaT0 = 1e-5;
        state.extra["jet.inserted"] = 12;
        writeTimeFolder(dir, "ascii", s, state, {WriteFormat::ascii, 6});
        writeTimeFolder(dir, "binary", s, state, {WriteFormat::binary, 6});
    }
    ~TemplateFolders()
    {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

const fs::path& caseFolder()
{
    static const TemplateFolders folders;
    return folders.dir;
}

std::string contents(const fs::path& file)
{
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void put(const fs::path& file, const char* data, std::size_t size)
{
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(data, std::streamsize(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size == 0)
    {
        return 0;
    }
    const fs::path folder = caseFolder()/((data[0] & 0x10) ? "binary" : "ascii");
    const fs::path file = folder/fileNames[(data[0] & 0x0f) % fileNames.size()];
    const std::string original = contents(file);
    put(file, reinterpret_cast<const char*>(data + 1), size - 1);
    try
    {
        TimeState state;
        (void)readTimeFolder(folder, &state);
    }
    catch (const FatalError& error)
    {
        (void)error.report();
    }
    put(file, original.data(), original.size());
    return 0;
}
