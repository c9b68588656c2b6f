#include "particles/VtkWriter.H"
#include "particles/FieldIO.H"

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>

using namespace gearSPH;
namespace fs = std::filesystem;
namespace pt = boost::property_tree;

namespace
{

struct TempCase
{
    fs::path dir;
    TempCase()
    {
        std::random_device rd;
        dir = fs::temp_directory_path() / ("gearSPH-VtkTest-" + std::to_string(rd()));
        fs::create_directories(dir);
    }
    ~TempCase() { fs::remove_all(dir); }
};

ParticleSet threeParticles()
{
    ParticleSet s;
    s.add({0.1, 0.2}, {1.5, -2.5}, 870, 313.15, 1e-4, Kind::fluid, -1);
    s.add({0.3, -0.4}, {0, 0}, 1000, 300, 1e-4, Kind::wall, -1);
    s.add({-0.5, 0.6}, {0.25, 0.125}, 7850, 350.5, 8e-4, Kind::gear, 1);
    s.p = {101325.5, -3.25, 0};
    return s;
}

pt::ptree readXml(const fs::path& file)
{
    pt::ptree tree;
    pt::read_xml(file.string(), tree);
    return tree;
}

std::vector<unsigned char> base64Decode(const std::string& text)
{
    static const std::string alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::vector<unsigned char> bytes;
    unsigned buffer = 0;
    int bits = 0;
    for (const char c : text)
    {
        const auto at = alphabet.find(c);
        if (at == std::string::npos)
        {
            continue;  // '=' padding and blanks
        }
        buffer = (buffer << 6) | unsigned(at);
        bits += 6;
        if (bits >= 8)
        {
            bits -= 8;
            bytes.push_back(static_cast<unsigned char>((buffer >> bits) & 0xff));
        }
    }
    return bytes;
}

// The values of a DataArray, decoded from ascii or VTK's base64 (a UInt64
// byte count and the data, encoded separately).
template<class T>
std::vector<T> values(const pt::ptree& array)
{
    std::vector<T> result;
    const std::string text = array.data();
    if (array.get<std::string>("<xmlattr>.format") == "ascii")
    {
        std::istringstream in(text);
        T v;
        while (in >> v)
        {
            result.push_back(v);
        }
        return result;
    }
    std::istringstream in(text);
    std::string word;
    in >> word;
    const std::string header = word.substr(0, 12);  // 8 bytes -> 12 characters
    const auto countBytes = base64Decode(header);
    std::uint64_t count = 0;
    std::memcpy(&count, countBytes.data(), sizeof count);
    const auto data = base64Decode(word.substr(12));
    EXPECT_EQ(count, data.size());
    result.resize(data.size()/sizeof(T));
    std::memcpy(result.data(), data.data(), result.size()*sizeof(T));
    return result;
}

std::map<std::string, pt::ptree> pointData(const pt::ptree& piece)
{
    std::map<std::string, pt::ptree> arrays;
    for (const auto& [tag, node] : piece.get_child("PointData"))
    {
        if (tag == "DataArray")
        {
            arrays[node.get<std::string>("<xmlattr>.Name")] = node;
        }
    }
    return arrays;
}

void expectParticles(const fs::path& vtp, const ParticleSet& s, const std::string& format)
{
    const pt::ptree tree = readXml(vtp);
    EXPECT_EQ(tree.get<std::string>("VTKFile.<xmlattr>.type"), "PolyData");
    const pt::ptree& piece = tree.get_child("VTKFile.PolyData.Piece");
    EXPECT_EQ(piece.get<std::size_t>("<xmlattr>.NumberOfPoints"), s.size());
    EXPECT_EQ(piece.get<std::size_t>("<xmlattr>.NumberOfVerts"), s.size());

    const auto arrays = pointData(piece);
    for (const char* name : {"velocity", "pressure", "density", "temperature", "mass", "kind", "bodyId"})
    {
        ASSERT_TRUE(arrays.count(name)) << name;
        EXPECT_EQ(arrays.at(name).get<std::string>("<xmlattr>.format"), format);
    }
    EXPECT_EQ(arrays.at("velocity").get<int>("<xmlattr>.NumberOfComponents"), 3);
    EXPECT_EQ(values<double>(arrays.at("velocity")),
              (std::vector<double>{1.5, -2.5, 0, 0, 0, 0, 0.25, 0.125, 0}));
    EXPECT_EQ(values<double>(arrays.at("pressure")), s.p);
    EXPECT_EQ(values<double>(arrays.at("density")), s.rho);
    EXPECT_EQ(values<double>(arrays.at("temperature")), s.T);
    EXPECT_EQ(values<double>(arrays.at("mass")), s.mass);
    EXPECT_EQ(values<std::int32_t>(arrays.at("kind")), (std::vector<std::int32_t>{0, 1, 2}));
    EXPECT_EQ(values<std::int32_t>(arrays.at("bodyId")), s.body);

    const pt::ptree& points = piece.get_child("Points.DataArray");
    EXPECT_EQ(values<double>(points),
              (std::vector<double>{0.1, 0.2, 0, 0.3, -0.4, 0, -0.5, 0.6, 0}));
    std::vector<std::int64_t> connectivity, offsets;
    for (const auto& [tag, node] : piece.get_child("Verts"))
    {
        if (tag == "DataArray" && node.get<std::string>("<xmlattr>.Name") == "connectivity")
        {
            connectivity = values<std::int64_t>(node);
        }
        if (tag == "DataArray" && node.get<std::string>("<xmlattr>.Name") == "offsets")
        {
            offsets = values<std::int64_t>(node);
        }
    }
    EXPECT_EQ(connectivity, (std::vector<std::int64_t>{0, 1, 2}));
    EXPECT_EQ(offsets, (std::vector<std::int64_t>{1, 2, 3}));
}

}  // namespace

TEST(Vtk, writesAsciiPolyDataWithEveryField)
{
    TempCase c;
    const ParticleSet s = threeParticles();
    writeVtp(c.dir/"particles_0.1.vtp", s, 0.1, VtkFormat::ascii);
    expectParticles(c.dir/"particles_0.1.vtp", s, "ascii");
    const pt::ptree tree = readXml(c.dir/"particles_0.1.vtp");
    EXPECT_EQ(tree.get<double>("VTKFile.PolyData.FieldData.DataArray"), 0.1);
}

TEST(Vtk, writesBase64PolyDataWithEveryField)
{
    TempCase c;
    const ParticleSet s = threeParticles();
    writeVtp(c.dir/"p.vtp", s, 0.2, VtkFormat::binary);
    expectParticles(c.dir/"p.vtp", s, "binary");
    // Nothing left beside it: the temporary it was written through is renamed.
    EXPECT_EQ(std::distance(fs::directory_iterator(c.dir), fs::directory_iterator{}), 1);
}

TEST(Vtk, writesAnEmptySet)
{
    TempCase c;
    writeVtp(c.dir/"empty.vtp", ParticleSet{}, 0);
    EXPECT_EQ(readXml(c.dir/"empty.vtp").get<int>("VTKFile.PolyData.Piece.<xmlattr>.NumberOfPoints"), 0);
}

TEST(Vtk, writesACollectionSortedByTime)
{
    TempCase c;
    writePvd(c.dir/"particles.pvd", {{1, "particles_1.vtp"}, {0.05, "particles_0.05.vtp"},
                                     {0.1, "particles_0.1.vtp"}});
    const pt::ptree tree = readXml(c.dir/"particles.pvd");
    EXPECT_EQ(tree.get<std::string>("VTKFile.<xmlattr>.type"), "Collection");
    std::vector<std::pair<double, std::string>> sets;
    for (const auto& [tag, node] : tree.get_child("VTKFile.Collection"))
    {
        if (tag == "DataSet")
        {
            sets.emplace_back(node.get<double>("<xmlattr>.timestep"),
                              node.get<std::string>("<xmlattr>.file"));
        }
    }
    EXPECT_EQ(sets, (std::vector<std::pair<double, std::string>>{
                        {0.05, "particles_0.05.vtp"}, {0.1, "particles_0.1.vtp"},
                        {1, "particles_1.vtp"}}));
}

TEST(Vtk, particlesToVTKConvertsTheSelectedTimes)
{
    const fs::path app = fs::path(GEARSPH_BIN_DIR)/"particlesToVTK";
    if (!fs::exists(app))
    {
        GTEST_SKIP() << app << " is not built";
    }
    TempCase c;
    fs::create_directories(c.dir/"system");
    const ParticleSet s = threeParticles();
    for (const char* t : {"0", "0.05", "0.1"})
    {
        writeTimeFolder(c.dir, t, s, TimeState{}, {WriteFormat::binary, 6});
    }
    const std::string command = app.string() + " -case " + c.dir.string()
                                + " -noZero > " + (c.dir/"log").string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0);
    EXPECT_FALSE(fs::exists(c.dir/"VTK"/"particles_0.vtp"));
    expectParticles(c.dir/"VTK"/"particles_0.05.vtp", s, "binary");
    expectParticles(c.dir/"VTK"/"particles_0.1.vtp", s, "binary");

    // A later conversion adds to the series instead of replacing it.
    const std::string again = app.string() + " -case " + c.dir.string()
                              + " -time 0 -ascii >> " + (c.dir/"log").string() + " 2>&1";
    ASSERT_EQ(std::system(again.c_str()), 0);
    expectParticles(c.dir/"VTK"/"particles_0.vtp", s, "ascii");
    const pt::ptree pvd = readXml(c.dir/"VTK"/"particles.pvd");
    EXPECT_EQ(pvd.get_child("VTKFile.Collection").count("DataSet"), 3u);

    std::ifstream log(c.dir/"log");
    std::stringstream text;
    text << log.rdbuf();
    EXPECT_NE(text.str().find("particles_0.1.vtp"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("particles.pvd"), std::string::npos) << text.str();
}

TEST(Vtk, particlesToVTKFailsWithAnErrorForABadTime)
{
    const fs::path app = fs::path(GEARSPH_BIN_DIR)/"particlesToVTK";
    if (!fs::exists(app))
    {
        GTEST_SKIP() << app << " is not built";
    }
    TempCase c;
    writeTimeFolder(c.dir, "0", threeParticles(), TimeState{}, {WriteFormat::binary, 6});
    const std::string command = app.string() + " -case " + c.dir.string()
                                + " -time 0.5 > " + (c.dir/"log").string() + " 2>&1";
    EXPECT_NE(std::system(command.c_str()), 0);
    std::ifstream log(c.dir/"log");
    std::stringstream text;
    text << log.rdbuf();
    EXPECT_NE(text.str().find("0.5"), std::string::npos) << text.str();
}
