#include "sph/SphParameters.H"

#include <cstdio>

namespace gearSPH
{

double SphParameters::readHOverDx(const Dictionary& sphDict)
{
    const double hOverDx = sphDict.getOrDefault<double>("hOverDx", SphParameters{}.hOverDx);
    if (!(hOverDx >= 1.0 && hOverDx <= 3.0))
    {
        sphDict.fail("hOverDx", "hOverDx must lie in [1, 3]",
            "the paper found 0.8 unstable and 1.2 as accurate as 2.0 at half the cost");
    }
    return hOverDx;
}

namespace
{

// A FatalError at key where value maxCo passes stable (the dam break blew
// up from measured).
void refuseUnstableProduct(const Dictionary& dict, const char* key, double value, double stable,
                           double maxCo, double measured, const char* usual)
{
    if (value*maxCo <= stable*(1 + 1e-9)) return;  // 3 x 0.1 is 0.30000000000000004
    char text[400], hint[300];
    std::snprintf(text, sizeof text, "%s %g at maxCo %g (%s x maxCo = %g) is past %g, beyond which the "
                  "explicit step amplifies what the term should damp, and the run blows up (the dam break "
                  "does from %g; a larger c0 does not help)", key, value, maxCo, key, value*maxCo, stable,
                  measured);
    std::snprintf(hint, sizeof hint, "give %s %g or less (%g/maxCo), or a smaller maxCo; %s", key,
                  stable/maxCo, stable, usual);
    dict.fail(key, text, hint);
}

// c0 (given, or c0Factor times the scene's speeds), the background
// pressure and the speed the c0 rule takes besides the scene's.
void readEquationOfState(const Dictionary& dict, SphParameters& s)
{
    if (dict.found("c0")) s.c0 = dict.getPositive("c0");
    s.c0Factor = dict.getOrDefault<double>("c0Factor", s.c0Factor);
    s.c0FactorUnused = s.c0 && dict.found("c0Factor");
    if (s.c0Factor < 1) dict.fail("c0Factor", "c0Factor must be >= 1 (10 keeps density variation near 1 %)");
    s.backgroundPressure = dict.getOrDefault<double>("backgroundPressure", s.backgroundPressure);
    if (s.backgroundPressure < 0) dict.fail("backgroundPressure", "backgroundPressure must be >= 0");
    s.referenceVelocity = dict.getOrDefault<double>("referenceVelocity", s.referenceVelocity);
    if (!(s.referenceVelocity >= 0))
    {
        dict.fail("referenceVelocity", "referenceVelocity must be >= 0 (a speed the c0 rule takes "
                  "besides the scene's)");
    }
}

// The time step's limits, with the products of maxCo and the explicit
// damping terms (read before them) that blow up.
void readStepLimits(const Dictionary& dict, SphParameters& s)
{
    s.maxCo = dict.getOrDefault<double>("maxCo", s.maxCo);
    s.maxViscousNumber = dict.getOrDefault<double>("maxViscousNumber", s.maxViscousNumber);
    s.maxForceNumber = dict.getOrDefault<double>("maxForceNumber", s.maxForceNumber);
    s.maxHeatNumber = dict.getOrDefault<double>("maxHeatNumber", s.maxHeatNumber);
    const std::pair<const char*, double> numbers[] = {{"maxCo", s.maxCo},
        {"maxViscousNumber", s.maxViscousNumber}, {"maxForceNumber", s.maxForceNumber},
        {"maxHeatNumber", s.maxHeatNumber}};
    for (const auto& [key, value] : numbers)
    {
        if (!(value > 0 && value <= 1)) dict.fail(key, std::string(key) + " must lie in (0, 1]");
    }
    // Both terms are explicit, with a rate of about delta (or alpha) c0/h
    // against a step of maxCo h/c0: past a product the step amplifies what
    // they should damp. Measured on validation/damBreak (0.05 s; WendlandC2
    // and cubicSpline at h = 1.2, 1.5 and 2 dx; maxCo 0.1 and 0.25): the
    // density blows up from delta maxCo 0.33 (cubicSpline 0.375), and
    // from alpha maxCo 2.5 (WendlandC2, h = 1.5 dx), where raising c0 (the
    // compression stop's remedy) changes nothing.
    refuseUnstableProduct(dict, "densityDiffusion", s.delta, 0.3, s.maxCo, 0.33,
                          "0.1 is usual (Molteni & Colagrossi 2009)");
    refuseUnstableProduct(dict, "artificialViscosity", s.alpha, 2, s.maxCo, 2.5,
                          "0.01 to 0.1 is usual (Monaghan 1992)");
}

// The compression the run stops at and warns at, and the expansion past
// which splash is removed.
void readDensityBounds(const Dictionary& dict, SphParameters& s)
{
    s.maxDensityVariation = dict.getOrDefault<double>("maxDensityVariation", s.maxDensityVariation);
    if (!(s.maxDensityVariation > 0)) dict.fail("maxDensityVariation", "maxDensityVariation must be > 0");
    s.warnDensityVariation = dict.getOrDefault<double>("warnDensityVariation", s.warnDensityVariation);
    if (!(s.warnDensityVariation > 0))
    {
        dict.fail("warnDensityVariation", "warnDensityVariation must be > 0; to turn the warning "
                  "off, set it at or above maxDensityVariation (the run stops first)");
    }
    if (dict.found("maxExpansion"))
    {
        s.maxExpansion = dict.get<double>("maxExpansion");
        if (!(*s.maxExpansion > 0 && *s.maxExpansion < 1))
        {
            dict.fail("maxExpansion", "maxExpansion must lie in (0, 1)",
                "0.3 removes only splash clumps (DualSPHysics's default range for water is"
                " 700 to 1300 kg/m^3); leave it out to remove none");
        }
    }
}

// The domain's box, and which of its directions are periodic.
void readDomain(const Dictionary& domain, SphParameters& s)
{
    s.domainMin = domain.get<Vector2>("min");
    s.domainMax = domain.get<Vector2>("max");
    if (!((*s.domainMax - *s.domainMin).minCoeff() > 0))
    {
        domain.fail("max", "domain max must lie above and right of min");
    }
    const auto periodic = domain.getOrDefault<std::vector<std::string>>("periodic", {});
    for (const std::string& axis : periodic)
    {
        if (axis != "x" && axis != "y")
        {
            domain.fail("periodic", "periodic directions are x and y, got '" + axis + "'");
        }
        s.periodicity.periodic[axis == "x" ? 0 : 1] = true;
    }
    s.periodicity.min = *s.domainMin;
    s.periodicity.max = *s.domainMax;
    domain.rejectUnknownKeys();
}

}  // namespace

SphParameters SphParameters::read(const std::filesystem::path& file)
{
    const Dictionary dict = Dictionary::read(file);
    SphParameters s;
    const std::string kernel = dict.getWordOrDefault(
        "kernel", {kernelName(KernelType::wendlandC2), kernelName(KernelType::cubicSpline)},
        kernelName(s.kernel));
    s.kernel = kernel == kernelName(KernelType::cubicSpline) ? KernelType::cubicSpline : KernelType::wendlandC2;
    s.hOverDx = readHOverDx(dict);
    const std::string gradient = dict.getWordOrDefault("kernelGradient",
        {kernelGradientName(KernelGradient::latticeNormalised), kernelGradientName(KernelGradient::analytic)},
        kernelGradientName(s.kernelGradient));
    s.kernelGradient = gradient == kernelGradientName(KernelGradient::analytic)
                     ? KernelGradient::analytic : KernelGradient::latticeNormalised;
    s.viscousForm = dict.getWordOrDefault("viscousForm", {"Morris", "strainRate"}, "Morris") == "strainRate"
                  ? ViscousForm::strainRate : ViscousForm::Morris;
    s.continuityAtMidpoint = dict.getWordOrDefault("continuity", {"midpoint", "endOfDrift"}, "midpoint")
                           == "midpoint";
    s.alpha = dict.getOrDefault<double>("artificialViscosity", s.alpha);
    s.delta = dict.getOrDefault<double>("densityDiffusion", s.delta);
    if (s.alpha < 0) dict.fail("artificialViscosity", "artificialViscosity must be >= 0");
    if (s.delta < 0) dict.fail("densityDiffusion", "densityDiffusion must be >= 0");
    readEquationOfState(dict, s);
    readStepLimits(dict, s);
    s.particleShifting = dict.getOrDefault<double>("particleShifting", s.particleShifting);
    if (s.particleShifting < 0 || s.particleShifting > 10)
    {
        dict.fail("particleShifting", "particleShifting must lie in [0, 10]",
            "Sun et al. (2017) use 4; 0 switches shifting off");
    }
    s.heatTransfer = dict.getOrDefault<bool>("heatTransfer", s.heatTransfer);
    s.heatInterval = dict.getOrDefault<int>("heatInterval", s.heatInterval);
    if (s.heatInterval < 1 || s.heatInterval > 10000)
    {
        dict.fail("heatInterval", "heatInterval must lie in [1, 10000] flow steps",
            "1 advances heat every step; the conduction limit of the time step"
            " is shared out over the interval");
    }
    const std::string wallHeat = dict.getWordOrDefault(
        "wallHeat", {"adiabatic", "fixedTemperature", "conducting"}, "adiabatic");
    s.wallHeat = wallHeat == "fixedTemperature" ? WallHeat::fixedTemperature
               : wallHeat == "conducting" ? WallHeat::conducting : WallHeat::adiabatic;
    s.solidPressureFloor = dict.getWordOrDefault(
        "solidPressureFloor", {"none", "ambient"}, "none") == "ambient";
    s.hydrostaticStart = dict.getOrDefault<bool>("hydrostaticStart", s.hydrostaticStart);
    s.settleTime = dict.getOrDefault<double>("settleTime", s.settleTime);
    if (s.settleTime < 0) dict.fail("settleTime", "settleTime must be >= 0 (0 = no settling)");
    readDensityBounds(dict, s);

    if (dict.found("domain")) readDomain(dict.subDict("domain"), s);
    dict.rejectUnknownKeys();
    s.defaultsUsed = dict.defaultsUsed();
    return s;
}

}  // namespace gearSPH
