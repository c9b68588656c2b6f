// etc/caseDicts: each dictionary with every entry that has a default at
// that default. Read by the solver's own readers, each takes no default
// (every such entry is written), and each default a dictionary of the
// required entries alone takes is the value written there.

#include "case/ControlDict.H"
#include "dictionary/Dictionary.H"
#include "dictionary/FatalError.H"
#include "geometry/GearTrain.H"
#include "geometry/Jet.H"
#include "sph/SphParameters.H"
#include "TestSupport.H"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

using namespace gearSPH;
namespace fs = std::filesystem;

namespace
{

const fs::path caseDicts = fs::path(GEARSPH_PROJECT_DIR)/"etc"/"caseDicts";

// "file: key value" lines (defaultsUsed) as key -> value.
std::map<std::string, std::string> byKey(const std::vector<std::string>& lines)
{
    std::map<std::string, std::string> defaults;
    for (const std::string& line : lines)
    {
        const std::size_t colon = line.find(": "), space = line.find(' ', colon + 2);
        defaults[line.substr(colon + 2, space - colon - 2)] = line.substr(space + 1);
    }
    return defaults;
}

// A value's words, brackets dropped, a switch as on/off, and a trailing z
// of 0 dropped ((1 0 0) is (1 0)).
std::vector<std::string> words(const std::string& text)
{
    std::string plain = text;
    for (char& c : plain) if (c == '(' || c == ')') c = ' ';
    std::istringstream in(plain);
    std::vector<std::string> w;
    for (std::string word; in >> word;)
    {
        if (word == "yes" || word == "true") word = "on";
        if (word == "no" || word == "false") word = "off";
        w.push_back(word);
    }
    if (w.size() == 3 && w[2] == "0") w.pop_back();
    return w;
}

bool sameValue(const std::string& a, const std::string& b)
{
    const std::vector<std::string> x = words(a), y = words(b);
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
        char* endX = nullptr;
        char* endY = nullptr;
        const double u = std::strtod(x[i].c_str(), &endX), v = std::strtod(y[i].c_str(), &endY);
        const bool numbers = *endX == '\0' && *endY == '\0';
        if (numbers ? u != v : x[i] != y[i]) return false;
    }
    return true;
}

// The etc dictionary takes none of the defaults (every entry that has one
// is written), and writes each default the minimal one took, as taken;
// except the keys whose default is another entry's (left out of both).
void expectEveryDefaultWritten(const fs::path& etcFile, const std::vector<std::string>& etcDefaults,
                               const std::vector<std::string>& minimalDefaults,
                               const std::vector<std::string>& another = {})
{
    std::map<std::string, std::string> defaults = byKey(minimalDefaults), left = byKey(etcDefaults);
    for (const std::string& key : another)
    {
        EXPECT_EQ(defaults.erase(key), 1u) << key << " takes no default";
        left.erase(key);
    }
    EXPECT_TRUE(left.empty()) << etcFile << " leaves out " << left.begin()->first;
    EXPECT_FALSE(defaults.empty());
    const Dictionary etc = Dictionary::read(etcFile);
    for (const auto& [key, value] : defaults)
    {
        const auto written = etc.tree().get_child_optional(boost::property_tree::ptree::path_type(key, '/'));
        ASSERT_TRUE(written) << etcFile << " has no " << key << " (default " << value << ")";
        EXPECT_TRUE(sameValue(written->data(), value))
            << etcFile << ": " << key << " " << written->data() << ", the reader's default " << value;
    }
}

// Each entry whose comment says "(required": the file less its line is
// refused by read (the reader given the file's folder's case or file).
void expectEachRequiredEntryRequired(const fs::path& etcFile, std::size_t marked,
                                     const std::function<void(const fs::path&)>& read)
{
    std::ifstream in(etcFile);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    const auto isComment = [](const std::string& line)
    {
        const std::size_t first = line.find_first_not_of(' ');
        return first == std::string::npos || line.compare(first, 2, "//") == 0;
    };
    // A mark on an entry's line, or on the comment lines aligned after it
    // (a comment from column 0 is the file's own prose).
    std::set<std::size_t> required;  // the entries' lines
    std::size_t entry = lines.size();
    for (std::size_t k = 0; k < lines.size(); ++k)
    {
        if (!isComment(lines[k])) entry = k;
        else if (lines[k].find("//") == 0) entry = lines.size();
        if (lines[k].find("(required") != std::string::npos && entry < lines.size()) required.insert(entry);
    }
    EXPECT_EQ(required.size(), marked) << etcFile;
    for (const std::size_t line : required)
    {
        SCOPED_TRACE(lines[line]);
        const test::TempDir tmp("CaseDictsTest");
        std::string text;
        for (std::size_t k = 0; k < lines.size(); ++k) if (k != line) text += lines[k] + "\n";
        const fs::path file = tmp.write("system/" + etcFile.filename().string(), text);
        EXPECT_THROW(read(file), FatalError);
    }
}

std::string header(const std::string& object)
{
    return "FoamFile { version 2.0; format ascii; class dictionary; object " + object + "; }\n";
}

}  // namespace

TEST(CaseDicts, sphDictWritesEveryDefault)
{
    const test::TempDir tmp("CaseDictsTest");
    const fs::path minimal = tmp.write("system/sphDict", header("sphDict"));
    expectEveryDefaultWritten(caseDicts/"sphDict", SphParameters::read(caseDicts/"sphDict").defaultsUsed,
                              SphParameters::read(minimal).defaultsUsed);
}

TEST(CaseDicts, controlDictWritesEveryDefault)
{
    const test::TempDir tmp("CaseDictsTest");
    tmp.write("minimal/system/controlDict", header("controlDict") + "endTime 1; deltaT 1e-5; writeInterval 100;\n");
    fs::create_directories(tmp.dir/"etc/system");
    fs::copy_file(caseDicts/"controlDict", tmp.dir/"etc/system/controlDict");
    // application has no default: "" (not given) is not a value to write.
    std::vector<std::string> minimal = ControlDict::read(tmp.dir/"minimal").defaultsUsed;
    minimal.erase(std::remove_if(minimal.begin(), minimal.end(),
                                 [](const std::string& line) { return line.find(": application ") != std::string::npos; }),
                  minimal.end());
    expectEveryDefaultWritten(caseDicts/"controlDict", ControlDict::read(tmp.dir/"etc").defaultsUsed, minimal);
}

TEST(CaseDicts, jetDictWritesEveryDefault)
{
    const test::TempDir tmp("CaseDictsTest");
    const Dictionary minimal = Dictionary::read(tmp.write("system/jetDict", header("jetDict")
        + "inlet (0.44 0.53 0); direction (0 -1 0); width 0.015; length 0.16; speed 1; temperature 293;\n"));
    readJet(minimal);
    const Dictionary etc = Dictionary::read(caseDicts/"jetDict");
    readJet(etc);
    expectEveryDefaultWritten(caseDicts/"jetDict", etc.defaultsUsed(), minimal.defaultsUsed());
}

TEST(CaseDicts, gearDictWritesEveryDefault)
{
    const test::TempDir tmp("CaseDictsTest");
    const Dictionary minimal = Dictionary::read(tmp.write("system/gearDict", header("gearDict")
        + "gears\n{\n    wheel { teeth 60; module 4e-3; centre (0.28 0.14 0); speed 15; sense clockwise; "
          "temperature 333; }\n    pinion { teeth 45; meshWith wheel; }\n}\n"));
    readGears(minimal);
    const Dictionary etc = Dictionary::read(caseDicts/"gearDict");
    readGears(etc);
    // A meshWith gear's pressureAngle and rampTime are its partner's.
    expectEveryDefaultWritten(caseDicts/"gearDict", etc.defaultsUsed(), minimal.defaultsUsed(),
                              {"gears/pinion/pressureAngle", "gears/pinion/rampTime"});
}

// The entries marked required are: the reader refuses each file without one.
TEST(CaseDicts, theEntriesMarkedRequiredAreRequired)
{
    expectEachRequiredEntryRequired(caseDicts/"controlDict", 3,
                                    [](const fs::path& file) { ControlDict::read(file.parent_path().parent_path()); });
    expectEachRequiredEntryRequired(caseDicts/"gearDict", 7,
                                    [](const fs::path& file) { readGears(Dictionary::read(file)); });
    expectEachRequiredEntryRequired(caseDicts/"jetDict", 6,
                                    [](const fs::path& file) { readJet(Dictionary::read(file)); });
}
