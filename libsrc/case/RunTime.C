#include "case/RunTime.H"

#include "dictionary/FatalError.H"

#include <atomic>
#include <cmath>
#include <csignal>
#include <ostream>
#include <sstream>

namespace gearSPH
{

namespace
{

std::atomic<int> pendingSignal{0};

extern "C" void requestStop(int signal)
{
    pendingSignal = signal;
}

// t equals target within round-off of the accumulated steps.
bool hits(double t, double target)
{
    return std::abs(t - target) <= 1e-9*std::max(1.0, std::abs(target));
}

const char* stopAtName(StopAt s)
{
    switch (s)
    {
        case StopAt::endTime: return "endTime";
        case StopAt::writeNow: return "writeNow";
        case StopAt::nextWrite: return "nextWrite";
        case StopAt::noWriteNow: return "noWriteNow";
    }
    return "?";
}

}  // namespace

RunTime::RunTime(const Case& run, ControlDict control, bool overwrite, std::ostream& log)
:
    case_(run), control_(std::move(control)), log_(log)
{
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);

    const std::vector<TimeDirectory> times = run.times();
    const std::filesystem::path controlDict = run.system("controlDict");
    if (times.empty())
    {
        throw FatalError("no time folder to start from in " + run.dir().string(), {},
            "run particleGen first: it writes the 0 folder");
    }
    switch (control_.startFrom)
    {
        case StartFrom::firstTime: start_ = times.front(); break;
        case StartFrom::latestTime: start_ = times.back(); break;
        case StartFrom::startTime:
        {
            bool found = false;
            for (const TimeDirectory& t : times)
            {
                if (hits(t.value, control_.startTime)) { start_ = t; found = true; }
            }
            if (!found)
            {
                std::string available;
                for (const TimeDirectory& t : times) available += " " + t.name;
                throw FatalError("startTime " + std::to_string(control_.startTime)
                    + " in " + controlDict.string() + " has no time folder (available:"
                    + available + ")", {}, "set startTime to one of them, or startFrom latestTime");
            }
        }
    }
    if (!overwrite && start_.value < times.back().value)
    {
        throw FatalError("starting from " + start_.name + " would overwrite the later time "
            "folders up to " + times.back().name + " in " + run.dir().string(), {},
            "use startFrom latestTime to continue, delete the later folders, or "
            "give -overwrite to replace them");
    }
    if (control_.stopAt != StopAt::endTime)
    {
        log_ << "Warning: stopAt " << stopAtName(control_.stopAt) << " in "
             << controlDict.string() << " at start (left over from stopping an earlier run?)"
             << ": running to endTime " << control_.endTime << "; edit it to stop this run\n";
        control_.stopAt = StopAt::endTime;
    }
    if (start_.value >= control_.endTime && !hits(start_.value, control_.endTime))
    {
        throw FatalError("the start time " + start_.name + " is past endTime "
            + std::to_string(control_.endTime), {}, "raise endTime in system/controlDict");
    }
    if (hits(start_.value, control_.endTime))
    {
        running_ = false;
        stopReason_ = "end time " + start_.name + " already reached";
    }
    controlDictTime_ = std::filesystem::last_write_time(controlDict);
    previousT_ = start_.value;
}

double RunTime::nextWriteTime(double t) const
{
    const double interval = control_.writeInterval;
    const double k = std::floor(t/interval + 1e-9);
    double next = (k + 1)*interval;
    if (hits(t, next)) next += interval;
    return next;
}

double RunTime::maxDeltaT(double t) const
{
    double dt = control_.adjustTimeStep ? control_.maxDeltaT : control_.deltaT;
    dt = std::min(dt, control_.endTime - t);
    if (control_.writeControl == WriteControl::adjustableRunTime)
    {
        dt = std::min(dt, nextWriteTime(t) - t);
    }
    return dt;
}

void RunTime::stepDone(double& t, long index)
{
    write_ = false;
    const double interval = control_.writeInterval;
    switch (control_.writeControl)
    {
        case WriteControl::adjustableRunTime:
        case WriteControl::runTime:
        {
            const double k = std::round(t/interval);
            if (hits(t, k*interval)) t = k*interval;
            write_ = std::floor(t/interval + 1e-9) > std::floor(previousT_/interval + 1e-9);
            break;
        }
        case WriteControl::timeStep:
            write_ = index % std::max(1L, std::lround(interval)) == 0;
            break;
    }
    if (hits(t, control_.endTime) || t > control_.endTime)
    {
        t = hits(t, control_.endTime) ? control_.endTime : t;
        write_ = true;
        running_ = false;
        stopReason_ = "end time reached";
    }
    previousT_ = t;

    if (control_.runTimeModifiable) reread(t);
    if (const int signal = pendingSignal.exchange(0))
    {
        write_ = true;
        running_ = false;
        stopReason_ = signal == SIGINT ? "SIGINT received" : "SIGTERM received";
    }
    switch (control_.stopAt)
    {
        case StopAt::endTime: break;
        case StopAt::writeNow:
            write_ = true; running_ = false; stopReason_ = "stopAt writeNow"; break;
        case StopAt::noWriteNow:
            running_ = false; stopReason_ = "stopAt noWriteNow (not written)"; break;
        case StopAt::nextWrite:
            if (write_) { running_ = false; stopReason_ = "stopAt nextWrite"; }
            break;
    }
}

void RunTime::reread(double t)
{
    const std::filesystem::path file = case_.system("controlDict");
    std::error_code error;
    const auto stamp = std::filesystem::last_write_time(file, error);
    if (error || stamp == controlDictTime_) return;
    controlDictTime_ = stamp;
    try
    {
        ControlDict fresh = ControlDict::read(case_.dir());
        std::ostringstream changes;
        auto note = [&](const char* key, auto before, auto after)
        {
            if (before != after) changes << "    " << key << ": " << before << " -> " << after << "\n";
        };
        note("endTime", control_.endTime, fresh.endTime);
        note("writeInterval", control_.writeInterval, fresh.writeInterval);
        note("deltaT", control_.deltaT, fresh.deltaT);
        note("maxDeltaT", control_.maxDeltaT, fresh.maxDeltaT);
        note("adjustTimeStep", control_.adjustTimeStep, fresh.adjustTimeStep);
        note("writeControl", int(control_.writeControl), int(fresh.writeControl));
        note("purgeWrite", control_.purgeWrite, fresh.purgeWrite);
        note("stopAt", stopAtName(control_.stopAt), stopAtName(fresh.stopAt));
        // The start choice and formats of this run stay as they started.
        fresh.startFrom = control_.startFrom;
        fresh.startTime = control_.startTime;
        if (fresh.endTime <= t)
        {
            changes << "    endTime " << fresh.endTime << " is not after the current time "
                    << t << ": the run writes and stops now\n";
        }
        control_ = std::move(fresh);
        log_ << "Re-read " << file.string() << " at t = " << t << ":\n"
             << (changes.str().empty() ? std::string("    no value changed\n") : changes.str());
        if (control_.endTime <= t)
        {
            write_ = true;
            running_ = false;
            stopReason_ = "endTime lowered below the current time";
        }
    }
    catch (const FatalError& error)
    {
        log_ << "Warning: " << file.string() << " was modified but cannot be read; "
             << "keeping the previous settings:\n" << error.report() << "\n";
    }
}

void RunTime::purge(double latestWritten) const
{
    if (control_.purgeWrite <= 0) return;
    std::vector<TimeDirectory> times = case_.times();
    std::vector<TimeDirectory> written;
    for (const TimeDirectory& t : times)
    {
        if (t.value > start_.value && t.value <= latestWritten) written.push_back(t);
    }
    const std::size_t keep = static_cast<std::size_t>(control_.purgeWrite);
    for (std::size_t i = 0; i + keep < written.size(); ++i)
    {
        std::filesystem::remove_all(written[i].path);
    }
}

}  // namespace gearSPH
