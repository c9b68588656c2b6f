#include "particles/VtkWriter.H"

#include "case/WholeFile.H"
#include "dictionary/FatalError.H"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>

namespace gearSPH
{

namespace fs = std::filesystem;

namespace
{

// Appends the base64 of n bytes (VTK XML's alphabet and '=' padding).
void base64(std::string& out, const unsigned char* bytes, std::size_t n)
{
    static const char* alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const std::size_t begin = out.size();
    out.resize(begin + (n + 2)/3*4);
    char* p = out.data() + begin;
    std::size_t i = 0;
    for (; i + 3 <= n; i += 3)
    {
        const unsigned v = unsigned(bytes[i]) << 16 | unsigned(bytes[i + 1]) << 8 | bytes[i + 2];
        *p++ = alphabet[v >> 18];
        *p++ = alphabet[(v >> 12) & 63];
        *p++ = alphabet[(v >> 6) & 63];
        *p++ = alphabet[v & 63];
    }
    if (i < n)
    {
        const unsigned a = bytes[i];
        const unsigned b = i + 1 < n ? bytes[i + 1] : 0;
        *p++ = alphabet[a >> 2];
        *p++ = alphabet[((a & 3) << 4) | (b >> 4)];
        *p++ = i + 1 < n ? alphabet[(b & 15) << 2] : '=';
        *p++ = '=';
    }
}

std::string shortest(double value)
{
    char buffer[32];
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

// One <DataArray>; value(i, c) gives component c of tuple i.
template<class T, class Value>
void dataArray(std::string& out, const char* type, const std::string& name,
               int components, std::size_t tuples, VtkFormat format, Value value)
{
    out += "        <DataArray type=\"";
    out += type;
    out += "\"";
    if (!name.empty())
    {
        out += " Name=\"" + name + "\"";
    }
    if (components > 1)
    {
        out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
    }
    out += format == VtkFormat::binary ? " format=\"binary\">\n" : " format=\"ascii\">\n";
    if (format == VtkFormat::binary)
    {
        // The byte count and the data are encoded separately, as VTK writes
        // them (header_type UInt64).
        std::vector<T> data(tuples*std::size_t(components));
        for (std::size_t i = 0; i < tuples; ++i)
        {
            for (int c = 0; c < components; ++c)
            {
                data[i*components + c] = static_cast<T>(value(i, c));
            }
        }
        const std::uint64_t bytes = data.size()*sizeof(T);
        base64(out, reinterpret_cast<const unsigned char*>(&bytes), sizeof bytes);
        base64(out, reinterpret_cast<const unsigned char*>(data.data()), bytes);
        out += '\n';
    }
    else
    {
        char buffer[32];
        for (std::size_t i = 0; i < tuples; ++i)
        {
            for (int c = 0; c < components; ++c)
            {
                const T v = static_cast<T>(value(i, c));
                out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
                out += c + 1 < components ? ' ' : '\n';
            }
        }
    }
    out += "        </DataArray>\n";
}

std::string escape(const std::string& s)
{
    std::string r;
    for (const char c : s)
    {
        switch (c)
        {
            case '&': r += "&amp;"; break;
            case '<': r += "&lt;"; break;
            case '>': r += "&gt;"; break;
            case '"': r += "&quot;"; break;
            default: r += c;
        }
    }
    return r;
}

}  // namespace

void writeVtp(const fs::path& file, const ParticleSet& s, double time, VtkFormat format)
{
    const std::size_t n = s.size();
    if (s.v.size() != n || s.p.size() != n || s.rho.size() != n || s.T.size() != n
        || s.mass.size() != n || s.kind.size() != n || s.body.size() != n)
    {
        throw FatalError("cannot write " + file.string()
                         + ": the particle fields differ in length");
    }
    std::string out;
    out.reserve(format == VtkFormat::binary ? n*120 + 4096 : n*200 + 4096);
    out += "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\""
           " header_type=\"UInt64\">\n"
           "  <PolyData>\n"
           "    <FieldData>\n";
    // ParaView takes TimeValue as the time of a file read on its own.
    dataArray<double>(out, "Float64", "TimeValue", 1, 1, VtkFormat::ascii,
                      [time](std::size_t, int) { return time; });
    out += "    </FieldData>\n";
    out += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\""
           + std::to_string(n) + "\" NumberOfLines=\"0\" NumberOfStrips=\"0\""
           " NumberOfPolys=\"0\">\n";
    out += "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
    dataArray<double>(out, "Float64", "velocity", 3, n, format,
                      [&s](std::size_t i, int c) { return c < 2 ? s.v[i][c] : 0.0; });
    dataArray<double>(out, "Float64", "pressure", 1, n, format,
                      [&s](std::size_t i, int) { return s.p[i]; });
    dataArray<double>(out, "Float64", "density", 1, n, format,
                      [&s](std::size_t i, int) { return s.rho[i]; });
    dataArray<double>(out, "Float64", "temperature", 1, n, format,
                      [&s](std::size_t i, int) { return s.T[i]; });
    dataArray<double>(out, "Float64", "mass", 1, n, format,
                      [&s](std::size_t i, int) { return s.mass[i]; });
    dataArray<std::int32_t>(out, "Int32", "kind", 1, n, format,
                            [&s](std::size_t i, int) { return std::int32_t(s.kind[i]); });
    dataArray<std::int32_t>(out, "Int32", "bodyId", 1, n, format,
                            [&s](std::size_t i, int) { return s.body[i]; });
    out += "      </PointData>\n"
           "      <Points>\n";
    dataArray<double>(out, "Float64", "", 3, n, format,
                      [&s](std::size_t i, int c) { return c < 2 ? s.x[i][c] : 0.0; });
    out += "      </Points>\n"
           "      <Verts>\n";
    // One vertex cell per particle, so that ParaView draws every point.
    dataArray<std::int64_t>(out, "Int64", "connectivity", 1, n, format,
                            [](std::size_t i, int) { return std::int64_t(i); });
    dataArray<std::int64_t>(out, "Int64", "offsets", 1, n, format,
                            [](std::size_t i, int) { return std::int64_t(i + 1); });
    out += "      </Verts>\n"
           "    </Piece>\n"
           "  </PolyData>\n"
           "</VTKFile>\n";
    writeWholeFile(file, out);
}

void writePvd(const fs::path& file, std::vector<VtkSeriesEntry> entries)
{
    std::stable_sort(entries.begin(), entries.end(),
                     [](const VtkSeriesEntry& a, const VtkSeriesEntry& b)
                     { return a.time < b.time; });
    std::string out =
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <Collection>\n";
    for (const auto& e : entries)
    {
        out += "    <DataSet timestep=\"" + shortest(e.time)
               + "\" group=\"\" part=\"0\" file=\"" + escape(e.file) + "\"/>\n";
    }
    out += "  </Collection>\n"
           "</VTKFile>\n";
    writeWholeFile(file, out);
}

}  // namespace gearSPH
