#include "particles/ParticleSet.H"

#include "dictionary/FatalError.H"
#include "particles/Buffers.H"

#include <algorithm>
#include <stdexcept>

namespace gearSPH
{

const char* kindName(Kind kind)
{
    switch (kind)
    {
        case Kind::fluid: return "fluid";
        case Kind::wall: return "wall";
        case Kind::gear: return "gear";
    }
    return "unknown";
}

namespace
{

// Calls f on every per-particle field, so that a field added to ParticleSet
// is added once here and every operation follows.
template<class Set, class F>
void forEachField(Set& s, F&& f)
{
    f(s.x);
    f(s.v);
    f(s.rho);
    f(s.p);
    f(s.T);
    f(s.mass);
    f(s.kind);
    f(s.body);
    f(s.x0);
}

template<class T>
void removeFrom(std::vector<T>& field, const std::vector<char>& remove)
{
    std::size_t kept = 0;
    for (std::size_t i = 0; i < field.size(); ++i)
    {
        if (!remove[i])
        {
            field[kept++] = field[i];
        }
    }
    field.resize(kept);
}

}  // namespace

void ParticleSet::add(const Vector2& position, const Vector2& velocity,
                      double density, double temperature, double particleMass,
                      Kind particleKind, std::int32_t bodyId)
{
    x.push_back(position);
    v.push_back(velocity);
    rho.push_back(density);
    p.push_back(0);
    T.push_back(temperature);
    mass.push_back(particleMass);
    kind.push_back(particleKind);
    body.push_back(bodyId);
    x0.push_back(position);
}

void ParticleSet::permute(const std::vector<std::size_t>& order)
{
    const std::size_t n = size();
    if (order.size() != n)
    {
        throw std::invalid_argument("ParticleSet::permute: order has "
                                    + std::to_string(order.size())
                                    + " entries for " + std::to_string(n)
                                    + " particles");
    }
    // A repeated or missing index would silently duplicate or lose
    // particles; checking costs one pass.
    thread_local std::vector<char> seen;
    refill(seen, n, false);
    for (const std::size_t i : order)
    {
        if (i >= n || seen[i])
        {
            throw std::invalid_argument("ParticleSet::permute: order is not a"
                                        " permutation (index "
                                        + std::to_string(i) + ")");
        }
        seen[i] = true;
    }
    forEachField(*this, [&order](auto& field) { permuteField(field, order); });
}

void ParticleSet::removeIf(const std::vector<char>& remove)
{
    if (remove.size() != size())
    {
        throw std::invalid_argument("ParticleSet::removeIf: " + std::to_string(remove.size())
                                    + " flags for " + std::to_string(size())
                                    + " particles");
    }
    forEachField(*this, [&remove](auto& field) { removeFrom(field, remove); });
}

std::size_t ParticleSet::count(Kind k) const
{
    return static_cast<std::size_t>(std::count(kind.begin(), kind.end(), k));
}

double ParticleSet::largestCoordinate() const
{
    double largest = 0;
    for (std::size_t i = 0; i < size(); ++i)
    {
        largest = std::max({largest, x[i].cwiseAbs().maxCoeff(), x0[i].cwiseAbs().maxCoeff()});
    }
    return largest;
}

void checkGearBodies(const ParticleSet& particles, const std::vector<std::string>& gearNames,
                     const std::string& bodyIdSource)
{
    const std::string names = joined(gearNames);
    const std::string gears = names.empty() ? "no gears" : "gears: " + names;
    const std::string hint = "body ids count the gears of gearDict from 0. Were the particles made "
                             "(particleGen) with another gearDict?";
    std::vector<std::size_t> count(gearNames.size(), 0);
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] != Kind::gear) continue;
        const std::int32_t body = particles.body[i];
        if (body < 0 || static_cast<std::size_t>(body) >= gearNames.size())
        {
            throw FatalError("particle body id " + std::to_string(body) + " in " + bodyIdSource
                             + " has no gear in system/gearDict (" + gears + ")",
                             {}, "gear particle " + std::to_string(i) + " has it; " + hint);
        }
        ++count[static_cast<std::size_t>(body)];
    }
    for (std::size_t g = 0; g < gearNames.size(); ++g)
    {
        if (count[g] > 0) continue;
        throw FatalError("gear '" + gearNames[g] + "' of system/gearDict (body id " + std::to_string(g)
                         + ") has no particles in " + bodyIdSource, {}, hint);
    }
}

void checkWallsInPlace(const ParticleSet& particles, const std::string& timeName)
{
    for (std::size_t i = 0; i < particles.size(); ++i)
    {
        if (particles.kind[i] != Kind::wall || particles.x[i] == particles.x0[i]) continue;
        throw FatalError("wall particle " + std::to_string(i) + " stands at " + str(particles.x[i]) + " m in "
                         + timeName + "/positions, " + str((particles.x[i] - particles.x0[i]).norm(), 3)
                         + " m from where it was laid, " + str(particles.x0[i]) + " m (" + timeName
                         + "/referencePositions), and walls never move", {},
                         "was positions edited? Put it back, or run particleGen again (./Allclean; ./Allrun)");
    }
}

}  // namespace gearSPH
