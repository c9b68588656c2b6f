#include "case/WholeFile.H"

#include "dictionary/FatalError.H"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include <unistd.h>

namespace gearSPH
{

namespace fs = std::filesystem;

void writeWholeFile(const fs::path& file, const std::string& text, std::optional<fs::perms> mode)
{
    // Hidden and with the pid: two processes writing the file never share
    // it, and the solver's watch of system/ passes it by (RunTime).
    const fs::path temporary = file.parent_path()
        /("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
    std::error_code ec;
    auto fail = [&](const std::string& why)
    {
        fs::remove(temporary, ec);
        throw FatalError("cannot write " + file.string() + (why.empty() ? "" : ": " + why));
    };
    {
        errno = 0;
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out.write(text.data(), std::streamsize(text.size()));
        out.close();
        if (!out) fail(errno ? std::strerror(errno) : "");
    }
    // Best effort, as cp -p: some file systems (CIFS, some FUSE mounts)
    // refuse a chmod, and the text is what matters.
    if (mode) fs::permissions(temporary, *mode, ec);
    fs::rename(temporary, file, ec);
    if (ec) fail(ec.message());
}

}  // namespace gearSPH
