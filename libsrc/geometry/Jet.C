#include "geometry/Jet.H"

#include <algorithm>
#include <cmath>

namespace gearSPH
{

Jet readJet(const Dictionary& d)
{
    Jet jet;
    jet.inlet = d.get<Vector2>("inlet");                 // [m] centre of the inlet plane
    Vector2 direction = d.get<Vector2>("direction");     // [-] downstream, any length
    if (!(direction.norm() > 0))
    {
        d.fail("direction", "the jet direction must not be the zero vector",
               "e.g. direction (0 -1 0) for a jet pointing down");
    }
    jet.direction = direction.normalized();
    jet.width = d.getPositive("width");                  // [m]
    jet.length = d.getPositive("length");                // [m]
    jet.speed = d.getPositive("speed");                  // [m/s]
    // Lubricating jets run at 1 to 100 m/s; 1000 is mm/s, which made c0
    // 50,000 m/s and the settling alone take minutes.
    if (jet.speed > maxJetSpeed)
    {
        d.fail("speed", "a jet speed of " + str(jet.speed) + " m/s is past " + str(maxJetSpeed)
               + " m/s: the speed is in m/s", "lubricating oil jets run at 1 to 100 m/s ("
               + str(jet.speed) + " mm/s would be " + str(jet.speed/1000) + " m/s)");
    }
    jet.temperature = d.getTemperature("temperature");   // [K]
    jet.inletRows = d.getOrDefault<int>("inletRows", 6); // [-] rows of the inlet zone
    if (jet.inletRows < 1)
    {
        d.fail("inletRows", "the inlet zone needs at least one row, not "
               + std::to_string(jet.inletRows), "the paper uses 6");
    }
    d.rejectUnknownKeys();
    return jet;
}

int jetRowParticles(const Jet& jet, double dx)
{
    return std::max(1, static_cast<int>(std::lround(jet.width/dx)));
}

int jetColumnRows(const Jet& jet, double dx)
{
    return std::max(1, static_cast<int>(std::lround(jet.length/dx)));
}

Vector2 jetRowPoint(const Jet& jet, double distanceDownstream, double dx, int j)
{
    const int m = jetRowParticles(jet, dx);
    const Vector2 centre = jet.inlet + distanceDownstream*jet.direction;
    return centre + (j + 0.5 - 0.5*m)*dx*jet.across();
}

std::vector<Vector2> jetRow(const Jet& jet, double distanceDownstream, double dx)
{
    const int m = jetRowParticles(jet, dx);
    std::vector<Vector2> row;
    row.reserve(m);
    for (int j = 0; j < m; ++j) row.push_back(jetRowPoint(jet, distanceDownstream, dx, j));
    return row;
}

std::vector<Vector2> jetColumn(const Jet& jet, double dx)
{
    std::vector<Vector2> column;
    const int n = jetColumnRows(jet, dx);
    for (int i = 0; i < n; ++i)
    {
        const std::vector<Vector2> row = jetRow(jet, (i + 0.5)*dx, dx);
        column.insert(column.end(), row.begin(), row.end());
    }
    return column;
}

void refuseJetColumnAt(const Dictionary& jetDict, const Jet& jet, const Vector2& x, const std::string& what)
{
    jetDict.fail("inlet", "the jet column starts " + what + ": its particle at " + str(x) + " m",
                 "move the inlet or shorten the column (length " + str(jet.length) + " m along "
                 + str(jet.direction) + " from the inlet)");
}

}  // namespace gearSPH
