#pragma once
// Run-time outputs, as OpenFOAM's function objects: each entry of
// controlDict's `functions` names a type and writes a time series to
// postProcessing/<name>/<startTime>/<type>.dat ('#' header, tab-separated).
//
//   functions
//   {
//       gearForces       { type gearForces;      writeInterval 10; }  // steps
//       gearTemperature  { type gearTemperature; writeInterval 100; }
//       wallForces       { type wallForces; writeInterval 10; centre (0 0 0); }
//   }

#include "case/Case.H"
#include "case/ControlDict.H"
#include "particles/FieldIO.H"
#include "particles/ParticleSet.H"
#include "sph/LeapFrog.H"
#include "sph/Scene.H"

#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace gearSPH
{

class FunctionObject
{
public:
    virtual ~FunctionObject() = default;
    // Called after every step; writes every writeInterval steps.
    void execute(const TimeState& state, const ParticleSet& particles,
                 const LeapFrog& integrator);

protected:
    FunctionObject(const Case& run, const Dictionary& dict, const std::string& name,
                   const std::string& startTime);
    std::ofstream& file() { return file_; }
    long interval() const { return interval_; }  // writeInterval [steps]
    virtual void writeHeader() = 0;
    virtual void write(const TimeState& state, const ParticleSet& particles,
                       const LeapFrog& integrator) = 0;
    std::string path_;

private:
    std::ofstream file_;
    long interval_;
    bool headerWritten_ = false;
};

class FunctionObjects
{
public:
    // Outputs that need work of the integrator (gearForces, wallForces) ask
    // it for it.
    FunctionObjects(const Case& run, const ControlDict& control, const Scene& scene,
                    const std::string& startTime, LeapFrog& integrator);
    void execute(const TimeState& state, const ParticleSet& particles,
                 const LeapFrog& integrator);

private:
    std::vector<std::unique_ptr<FunctionObject>> functions_;
};

// Per-gear fluid force, torque and power T.Omega (model.md §3).
class GearForces : public FunctionObject
{
public:
    GearForces(const Case& run, const Dictionary& dict, const std::string& name,
               const std::string& startTime, const Scene& scene, LeapFrog& integrator);
private:
    void writeHeader() override;
    void write(const TimeState&, const ParticleSet&, const LeapFrog&) override;
    const Scene& scene_;
};

// The fluid's force on all walls together and its torque about `centre`
// [m] (e.g. the outer cylinder of a Taylor-Couette cell).
class WallForces : public FunctionObject
{
public:
    WallForces(const Case& run, const Dictionary& dict, const std::string& name,
               const std::string& startTime, LeapFrog& integrator);
private:
    void writeHeader() override;
    void write(const TimeState&, const ParticleSet&, const LeapFrog&) override;
    Vector2 centre_;
};

// Per gear and for the oil: mass-weighted mean, min and max temperature and
// heat content sum(m c_p T); and the total, conserved when walls are
// adiabatic.
class GearTemperature : public FunctionObject
{
public:
    GearTemperature(const Case& run, const Dictionary& dict, const std::string& name,
                    const std::string& startTime, const Scene& scene);
private:
    void writeHeader() override;
    void write(const TimeState&, const ParticleSet&, const LeapFrog&) override;
    const Scene& scene_;
    std::vector<std::string> gearNames_;
};

}  // namespace gearSPH
