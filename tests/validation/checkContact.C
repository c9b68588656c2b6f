// Two materials in contact (docs/validation.md): a solid (x < 0, constant/
// gearProperties, the walls of a wallHeat conducting case) against the
// fluid (x > 0, constant/oilProperties), periodic in y. Exact solution of
// two half-spaces in perfect contact: the interface stays at
//   Ts = (e1 T1 + e2 T2)/(e1 + e2),  e = sqrt(k rho c_p),
// each side T = Ts + (Ti - Ts) erf(|x|/(2 sqrt(alpha_i t))), and the heat
// crossed per unit length of interface is
//   Q = 2 e1 e2/(e1 + e2) (T2 - T1) sqrt(t/pi).
// Bounds: interface temperature within 2 % of T2 - T1, heat crossed within
// 3 %; with real steel and oil (steelOil) the heat crossed must not exceed
// 1.2 x Q (the arithmetic mean of k overstates it: 4.2 x in steelGearOil),
// and must be there (at least 0.1 x Q: 0.29 x at the paper's dx).
// Or one gear in oil (steelGearOil), its particles the solid: held to the
// same two bounds per unit length of its outline, the interface there (the
// oil's heat front is a sixth of dx deep, far inside the teeth's curvature).

#include "ReferenceTable.H"
#include "ValidationReport.H"

#include "case/Case.H"
#include "sph/Scene.H"

#include <cmath>
#include <map>

using namespace gearSPH;

int main(int argc, char* argv[])
{
    return runGuarded([&]
    {
        const std::optional<Case> checked = checkedCase(argc, argv,
            "two materials in contact in the case against the exact solution");
        if (!checked) return 0;
        const Case& run = *checked;
        const Scene scene = Scene::read(run);
        const bool gear = scene.gears.size() == 1 && !scene.wallMaterial;
        // The solid's particles: the gear's, or the conducting walls'.
        const Kind solidKind = gear ? Kind::gear : Kind::wall;
        if (!gear && !scene.wallMaterial)
        {
            throw FatalError("checkContact: the case's walls must conduct (sphDict's wallHeat conducting), or "
                             "the case must have one gear (system/gearDict)");
        }
        const std::vector<TimeDirectory> times = requireTimes(run.dir());
        ValidationReport report(gear ? "a gear in contact with oil" : "two materials in contact", run.dir());

        const Material& solid = gear ? scene.gearMaterials.at(scene.gears.front().body) : *scene.wallMaterial;
        const Material& fluid = scene.oil;
        const double rc1 = solid.rho*solid.Cp, rc2 = fluid.rho*fluid.Cp;
        const double k1 = solid.kappa, k2 = fluid.kappa;
        const double e1 = std::sqrt(k1*rc1), e2 = std::sqrt(k2*rc2);
        const double alpha1 = k1/rc1, alpha2 = k2/rc2;
        const double dx = scene.dx;
        // The interface's length: the periodic height, or the gear's outline.
        double interfaceLength = scene.sph.periodicity.length()[1];
        if (gear)
        {
            const std::vector<Vector2>& outline = scene.gears.front().shape.outline();
            interfaceLength = 0;
            for (std::size_t k = 0; k < outline.size(); ++k)
            {
                interfaceLength += (outline[(k + 1) % outline.size()] - outline[k]).norm();
            }
        }
        if (!(interfaceLength > 0)) throw FatalError("checkContact: the case must be periodic in y, or have a gear");
        const bool metalAgainstOil = e1 > 10*e2;
        if (gear && !metalAgainstOil)
        {
            throw FatalError("checkContact: a gear's case is held to the bound of a metal against an oil only (e of "
                             "the gear over the oil's more than 10)");
        }

        const ParticleSet start = readTimeFolder(times.front().path);
        const ParticleSet end = readTimeFolder(times.back().path);
        const double t = times.back().value - times.front().value;
        double T1 = 0, T2 = 0;
        for (std::size_t i = 0; i < start.size(); ++i)
        {
            if (start.kind[i] == Kind::fluid) T2 = start.T[i];
            if (start.kind[i] == solidKind) T1 = start.T[i];
        }
        const double dT = T2 - T1;
        const double Ts = (e1*T1 + e2*T2)/(e1 + e2);
        auto exact = [&](double x)
        {
            const double alpha = x < 0 ? alpha1 : alpha2, Ti = x < 0 ? T1 : T2;
            return Ts + (Ti - Ts)*std::erf(std::abs(x)/(2*std::sqrt(alpha*t)));
        };
        const double Q = 2*e1*e2/(e1 + e2)*dT*std::sqrt(t/pi);

        // The checker's own formula against the tabulated case a.
        if (std::abs(k1/k2 - 10) < 1e-12 && rc1 == 1 && rc2 == 1 && std::abs(t - 0.05) < 1e-9)
        {
            const ReferenceTable table = ReferenceTable::read("conduction_references.csv");
            double worst = 0;
            for (const auto& row : table.rows)
            {
                if (row[0] != "contact_k10_t0.05") continue;
                const double x = std::stod(row[1]), theta = std::stod(row[2]);
                worst = std::max(worst, std::abs((exact(x) - T1)/dT - theta));
            }
            report.check("erf solution here against conduction_references.csv", worst, 1e-4);
        }

        // Column means of the end state, and the heat the solid took up.
        std::map<long, std::pair<double, int>> columns;
        double heatIntoSolid = 0, contentStart = 0, contentEnd = 0;
        auto content = [&](const ParticleSet& p, std::size_t i)
        {
            const double V = p.mass[i]/p.rho[i];
            return (p.kind[i] == Kind::fluid ? fluid.Cp*p.mass[i] : p.kind[i] == solidKind ? rc1*V : 0)*p.T[i];
        };
        for (std::size_t i = 0; i < end.size(); ++i)
        {
            auto& c = columns[std::lround(std::floor(end.x[i][0]/dx))];
            c.first += end.T[i];
            ++c.second;
            if (end.kind[i] == solidKind)
            {
                heatIntoSolid += rc1*end.mass[i]/end.rho[i]*(end.T[i] - T1);
            }
            contentEnd += content(end, i);
        }
        for (std::size_t i = 0; i < start.size(); ++i) contentStart += content(start, i);
        const double crossed = heatIntoSolid/interfaceLength;
        report.note("t = " + std::to_string(t) + " s, k1/k2 = " + std::to_string(k1/k2)
                    + ", Ts = " + std::to_string(Ts) + " K, Q = " + std::to_string(Q) + " J/m"
                    + (gear ? " of outline (" + std::to_string(interfaceLength) + " m)" : ""));
        double interfaceError = 0;
        if (!gear)
        {
            auto columnT = [&](long c) { return columns.at(c).first/columns.at(c).second; };
            double profile = 0;
            for (const auto& [c, sum] : columns)
            {
                profile = std::max(profile, std::abs(sum.first/sum.second - exact((c + 0.5)*dx))/std::abs(dT));
            }
            report.note("largest column-mean deviation from the erf profile: "
                        + std::to_string(100*profile) + " % of T2 - T1");
            // The interface lies between the columns at -dx/2 and +dx/2; flux
            // continuity weights their temperatures by k.
            const double interface = (k1*columnT(-1) + k2*columnT(0))/(k1 + k2);
            interfaceError = std::abs(interface - Ts)/std::abs(dT);
        }
        if (metalAgainstOil)
        {
            // The oil's diffusion length is below dx, so only the bound on
            // the heat crossed applies.
            if (!gear)
            {
                report.note("interface temperature error " + std::to_string(100*interfaceError)
                            + " % of T2 - T1 (not resolved: 2 sqrt(alpha_oil t) = "
                            + std::to_string(2*std::sqrt(alpha2*t)/dx) + " dx)");
            }
            report.check("heat crossed / continuum (metal against oil; at most 1.2)", crossed/Q, 1.2);
            report.checkAtLeast("heat crossed / continuum (it crosses: at least 0.1)", crossed/Q, 0.1);
        }
        else
        {
            report.check("interface temperature error / (T2 - T1)", interfaceError, 0.02);
            report.check("heat crossed: relative error", std::abs(crossed - Q)/std::abs(Q), 0.03);
        }
        report.check("total heat content drift (relative, adiabatic outer ends)",
                     std::abs(contentEnd - contentStart)/std::abs(contentStart), 1e-12);
        checkEveryStepSinceStart(report, times.back(), scene.dx);
        return report.finish();
    });
}
