// libFuzzer target: the dictionary reader. Any text must either parse or be
// refused with a FatalError, and so must every typed access to every entry
// of what parsed. A crash, a hang, a sanitizer report or any other exception
// is a bug. Build and run: tests/fuzz/run (see its header).

#include "dictionary/Dictionary.H"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace
{

using namespace gearSPH;

// Each typed reading of one entry, each on its own: one refusal must not
// hide a crash in the next.
template<class T>
void tryGet(const Dictionary& dict, const std::string& key)
{
    try
    {
        (void)dict.get<T>(key);
    }
    catch (const FatalError& error)
    {
        (void)error.report();
    }
}

void visit(const Dictionary& dict, int depth)
{
    for (const std::string& key : dict.keys())
    {
        (void)dict.where(key);
        (void)dict.span(key);
        if (dict.isDict(key))
        {
            if (depth < 64)
            {
                visit(dict.subDict(key), depth + 1);
            }
            continue;
        }
        tryGet<double>(dict, key);
        tryGet<int>(dict, key);
        tryGet<long>(dict, key);
        tryGet<bool>(dict, key);
        tryGet<std::string>(dict, key);
        tryGet<Vector2>(dict, key);
        tryGet<std::vector<double>>(dict, key);
        tryGet<std::vector<std::string>>(dict, key);
        tryGet<std::vector<Vector2>>(dict, key);
        try
        {
            (void)dict.getWord(key, {"ascii", "binary"});
        }
        catch (const FatalError& error)
        {
            (void)error.report();
        }
    }
    // Asking for an absent key and for unknown keys must be refusals too.
    tryGet<double>(dict, "noSuchKey");
    try
    {
        dict.rejectUnknownKeys();
    }
    catch (const FatalError& error)
    {
        (void)error.report();
    }
    (void)dict.defaultsUsed();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    // Parsed as a file of an empty folder: an #include finds nothing beside
    // it, and #includeEtc reads the project's etc/. The variables an
    // #include may expand ($FOAM_CASE, <case>, ~) are pinned to that folder,
    // so that a run reads the same files wherever it runs.
    static const std::filesystem::path folder =
        std::filesystem::temp_directory_path()/"gearSPH-fuzz-dictionary";
    static const std::string file = (folder/"fuzzDict").string();
    static const bool pinned = ::setenv("FOAM_CASE", folder.c_str(), 1) == 0
                               && ::setenv("HOME", folder.c_str(), 1) == 0;
    (void)pinned;
    const std::string text(reinterpret_cast<const char*>(data), size);
    try
    {
        visit(Dictionary::parse(text, file), 0);
    }
    catch (const FatalError& error)
    {
        (void)error.report();
    }
    return 0;
}
