#include "case/WholeFile.H"

#include "dictionary/FatalError.H"

#include <fstream>
#include <system_error>

#include <unistd.h>

namespace gearSPH
{

namespace fs = std::filesystem;

void writeWholeFile(const fs::path& file, const std::string& text, std::optional<fs::perms> mode)
{
    // Hidden and with the pid: two writers of one file never share it, and
    // the solver's watch of system/ passes it by (RunTime).
    const fs::path temporary = file.parent_path()
        /("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
    std::error_code ec;
    auto fail = [&](const std::string& why)
    {
        fs::remove(temporary, ec);
        throw FatalError("cannot write " + file.string() + why);
    };
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out.write(text.data(), std::streamsize(text.size()));
        out.close();
        if (!out) fail("");
    }
    if (mode)
    {
        fs::permissions(temporary, *mode, ec);
        if (ec) fail(": " + ec.message());
    }
    fs::rename(temporary, file, ec);
    if (ec) fail(": " + ec.message());
}

}  // namespace gearSPH
