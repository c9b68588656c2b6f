#pragma once
// A file replaced in one step: written beside itself under a hidden name and
// renamed over the old one, so that a reader (ParaView, a script, a running
// solver watching system/) sees the old file or the whole new one, never a
// part, and a kill leaves at most the hidden temporary.

#include <filesystem>
#include <optional>
#include <string>

namespace gearSPH
{

// Writes text to file (its folder must exist); the new file takes mode where
// given and the file system allows it (foamSetEntry keeps an edited file's),
// else the umask's. Throws FatalError naming the file and why, having
// removed the temporary.
void writeWholeFile(const std::filesystem::path& file, const std::string& text,
                    std::optional<std::filesystem::perms> mode = std::nullopt);

}  // namespace gearSPH
