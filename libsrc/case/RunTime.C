#include "case/RunTime.H"

#include "dictionary/Dictionary.H"
#include "dictionary/FatalError.H"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ostream>
#include <sstream>
#include <type_traits>

#include <cerrno>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gearSPH
{

namespace
{

std::atomic<int> pendingSignal{0};

// A second SIGINT/SIGTERM stops at once, by the signal, as a second
// Ctrl-C is meant to, saying so (the log's last line): a time folder
// appears whole or not at all, so nothing is left half written. write(),
// signal() and raise() are async-signal-safe.
extern "C" void stopAtOnce(int signal)
{
    static const char sigint[] = "\nEnd: SIGINT received again: stopped at once, without writing; the "
                                 "newest time folder is where to go on from\n";
    static const char sigterm[] = "\nEnd: SIGTERM received again: stopped at once, without writing; the "
                                  "newest time folder is where to go on from\n";
    const bool interrupt = signal == SIGINT;
    [[maybe_unused]] const ssize_t written = ::write(STDOUT_FILENO, interrupt ? sigint : sigterm,
                                                     (interrupt ? sizeof sigint : sizeof sigterm) - 1);
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

// The first SIGINT/SIGTERM asks for write-and-stop (stepDone); either
// signal second (a SIGTERM after Ctrl-C too) stops at once.
extern "C" void requestStop(int signal)
{
    pendingSignal = signal;
    std::signal(SIGINT, stopAtOnce);
    std::signal(SIGTERM, stopAtOnce);
}

// "SIGINT received" or "SIGTERM received": the stop's reason.
std::string signalReceived(int signal)
{
    return signal == SIGINT ? "SIGINT received" : "SIGTERM received";
}

// Times and steps as the log shows them: to 12 digits, as they accumulate.
std::string precise(double value) { return str(value, 12); }

std::string writeFormatName(WriteFormat f) { return f == WriteFormat::binary ? "binary" : "ascii"; }

std::string timeFormatName(TimeFormat f)
{
    return f == TimeFormat::fixed ? "fixed" : f == TimeFormat::scientific ? "scientific" : "general";
}

// "    key: before -> after" where an edit changed a value.
template<class T>
void noteChange(std::ostream& changes, const char* key, const T& before, const T& after)
{
    if (before == after) return;
    if constexpr (std::is_same_v<T, bool>)
    {
        changes << "    " << key << ": " << (before ? "yes" : "no") << " -> " << (after ? "yes" : "no") << "\n";
    }
    else changes << "    " << key << ": " << before << " -> " << after << "\n";
}

const char* writeControlName(WriteControl w)
{
    switch (w)
    {
        case WriteControl::timeStep: return "timeStep";
        case WriteControl::runTime: return "runTime";
        case WriteControl::adjustableRunTime: return "adjustableRunTime";
    }
    return "?";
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

// Whether file is (still) the file open as fd: not removed, nor made anew.
bool namesOpenFile(const std::filesystem::path& file, int fd)
{
    struct stat held, named;
    return ::fstat(fd, &held) == 0 && ::stat(file.c_str(), &named) == 0 && held.st_ino == named.st_ino
        && held.st_dev == named.st_dev;
}

}  // namespace

RunTime::RunTime(const Case& run, ControlDict control, bool overwrite, std::ostream& log, Clock now)
:
    case_(run), control_(std::move(control)), log_(log), now_(std::move(now))
{
    caseLock_.take(run.dir(), log_);
    controlDict_ = run.system("controlDict");
    filePrecision_ = control_.timePrecision;
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);
    // Ctrl-C on ./Allrun also stops the `tee` that copies the log: the next
    // line to it would kill the solver by SIGPIPE before it wrote its state.
    // Ignored, a write to a closed pipe just fails.
    std::signal(SIGPIPE, SIG_IGN);

    repairCutOffWrites();
    const std::vector<TimeDirectory> times = run.times();
    if (times.empty())
    {
        throw FatalError("no time folder to start from in " + displayPath(run.dir()), {},
            "run particleGen first: it writes the 0 folder");
    }
    chooseStart(times);
    // A stray folder with a time's name (mkdir 1) is named as no time
    // folder before its time is weighed against endTime or the others.
    requireFieldFiles(start_.path, true);
    checkLaterTimes(times, overwrite);
    checkStopAtAndEndTime();
    watchDictionaries();
    previousT_ = start_.value;
    lastName_ = start_.name;
    lastValue_ = start_.value;
}

void RunTime::repairCutOffWrites()
{
    for (const std::string& time : putBackSetAsideTimes(case_.dir()))
    {
        log_ << "Note: put back time folder " << time << ", set aside by a write that was cut off before"
                " its new folder took its place\n";
    }
    for (const std::string& name : removeUnfinishedWrites(case_.dir()))
    {
        log_ << "Note: removed " << name << ", left by a run cut off while it wrote or purged a time folder"
                " (the time folders are whole)\n";
    }
}

void RunTime::chooseStart(const std::vector<TimeDirectory>& times)
{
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
                Dictionary::read(controlDict_).fail("startTime", "startTime " + precise(control_.startTime)
                    + " has no time folder (available:" + available + ")",
                    "set startTime to one of them, or startFrom latestTime");
            }
        }
    }
}

void RunTime::checkLaterTimes(const std::vector<TimeDirectory>& times, bool overwrite)
{
    if (!overwrite && start_.value < times.back().value)
    {
        throw FatalError("starting from " + start_.name + " would overwrite the later time "
            "folders up to " + times.back().name + " in " + displayPath(case_.dir()), {},
            "use startFrom latestTime to continue, delete the later folders, or "
            "give -overwrite to replace them");
    }
    if (overwrite && start_.value < times.back().value)
    {
        // Each is replaced as this run writes its time: one it does not
        // write (another writeInterval, an earlier stop) stays the old run's.
        std::string later;
        for (const TimeDirectory& t : times) if (t.value > start_.value) later += " " + t.name;
        log_ << "-overwrite: the later time folders" << later << " are the earlier run's until this run "
                "writes their times; any it does not write stay as they are (remove them for a series of "
                "this run alone)\n";
    }
}

void RunTime::checkStopAtAndEndTime()
{
    if (control_.stopAt != StopAt::endTime)
    {
        log_ << "Warning: stopAt " << stopAtName(control_.stopAt) << " in "
             << controlDict_.string() << " at start (left over from stopping an earlier run?)"
             << ": running to endTime " << control_.endTime << "; while it stays in the file it "
                "is ignored (set another stopAt, or Ctrl-C, to stop this run)\n";
        leftoverStopAt_ = control_.stopAt;
        control_.stopAt = StopAt::endTime;
    }
    if (start_.value >= control_.endTime && !hits(start_.value, control_.endTime))
    {
        Dictionary::read(controlDict_).fail("endTime", "the start time " + start_.name + " is past endTime "
            + precise(control_.endTime), "raise endTime");
    }
    if (hits(start_.value, control_.endTime))
    {
        running_ = false;
        stopReason_ = "end time " + start_.name + " already reached";
    }
}

void RunTime::watchDictionaries()
{
    controlDictStamp_ = stamp(controlDict_);
    includeStamps_ = includeStamps();
    fileStartFrom_ = control_.startFrom;
    fileStartTime_ = control_.startTime;
    if (control_.functions) fileFunctions_ = control_.functions->tree();
    folders_ = {case_.dir()/"system", case_.dir()/"constant"};
    watchOtherDictionaries();
    otherChecked_ = now_();
}

namespace
{

// The process a lock file names ("pid N on host"), "" if none.
std::string lockHolder(int fd)
{
    char holder[256] = {};
    if (::pread(fd, holder, sizeof holder - 1, 0) <= 0) return {};
    std::string who(holder);
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    return who;
}

}  // namespace

void RunTime::CaseLock::take(const std::filesystem::path& caseDir, std::ostream& log)
{
    // An open-file-description lock, which NFS carries too: it goes with
    // the process, however it ends. The file names the process holding it.
    const std::filesystem::path lockFile = caseDir/".gearSPHFoam.lock";
    int error = 0;
    for (int attempt = 0; attempt < 10 && fd < 0; ++attempt)
    {
        const int opened = ::open(lockFile.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);  // the umask decides
        struct flock whole{};
        whole.l_type = F_WRLCK;
        whole.l_whence = SEEK_SET;
        if (opened < 0 || ::fcntl(opened, F_OFD_SETLK, &whole) != 0)
        {
            error = errno;
            if (opened >= 0 && (error == EAGAIN || error == EACCES))
            {
                const std::string who = lockHolder(opened);
                ::close(opened);
                throw FatalError("another gearSPHFoam is running in " + displayPath(caseDir)
                    + (who.empty() ? std::string() : " (" + who + ")") + ": it holds "
                    + lockFile.filename().string(), {},
                    "wait for it to end, or stop it (Ctrl-C or stopAt writeNow writes its state); "
                    "for a second run at once, copy the case (cloneCase)");
            }
            if (opened >= 0) ::close(opened);
            break;
        }
        // A run that ended removes its file: locked after that, this one is
        // no longer the file's, and the lock is taken anew.
        if (!namesOpenFile(lockFile, opened))
        {
            ::close(opened);
            error = EAGAIN;
            continue;
        }
        fd = opened;
        file = lockFile;
    }
    if (fd < 0)
    {
        log << "Note: no lock on the case (" << lockFile.string() << ": " << std::strerror(error)
             << "): a second gearSPHFoam started in it would not be refused\n";
    }
    else
    {
        // A run that ended removed its file: one that names a process was
        // left by a run that did not end.
        if (const std::string who = lockHolder(fd); !who.empty())
        {
            log << "Note: the last gearSPHFoam in this case (" << who << ") did not end: killed, stopped at "
                   "once by a second Ctrl-C, or its machine stopped; its lock (" << lockFile.filename().string()
                << ") is taken over\n";
        }
        char host[128] = "?";
        ::gethostname(host, sizeof host - 1);
        const std::string who = "pid " + std::to_string(::getpid()) + " on " + host + "\n";
        if (::ftruncate(fd, 0) == 0)
        {
            [[maybe_unused]] const ssize_t n = ::pwrite(fd, who.data(), who.size(), 0);
        }
    }
}

RunTime::CaseLock::~CaseLock()
{
    if (fd < 0) return;
    // Removed while still held (see RunTime()), so that none is left behind;
    // only if it is still this one (a file removed during the run may have
    // been made and locked anew by another run).
    if (namesOpenFile(file, fd)) ::unlink(file.c_str());
    ::close(fd);
}

RunTime::FileStamp RunTime::stamp(const std::filesystem::path& file)
{
    // Modification time, size and inode: an edit within the file system's
    // time resolution, or a file replaced by rename (foamSetEntry, editors),
    // is still noticed.
    struct stat s;
    if (::stat(file.c_str(), &s) != 0) return {};
    return {s.st_mtim.tv_sec, s.st_mtim.tv_nsec, s.st_size, static_cast<std::int64_t>(s.st_ino),
            static_cast<std::int64_t>(s.st_dev)};
}

bool hits(double t, double target)
{
    return std::abs(t - target) <= 1e-9*std::max(1.0, std::abs(target));
}

double nextMultiple(double t, double interval)
{
    const double k = std::floor(t/interval + 1e-9);
    double next = (k + 1)*interval;
    if (hits(t, next)) next += interval;
    return next;
}

bool reachesMultiple(double tBefore, double t, double interval)
{
    return std::floor(t/interval + 1e-9) > std::floor(tBefore/interval + 1e-9);
}

bool endsStepInterval(long index, double everySteps)
{
    // everySteps is a whole number (ControlDict) but may be more than a long
    // holds, which lround would make 1 (every step): fmod is exact on whole
    // numbers below 2^53, as every step index is.
    return std::fmod(static_cast<double>(index), everySteps) == 0;
}

double RunTime::nextWriteTime(double t) const
{
    return nextMultiple(t, control_.writeInterval);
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

void RunTime::stepDone(double& t, long index, bool restartRepeats)
{
    scheduleWrite(t, index);
    if (control_.runTimeModifiable)
    {
        reread(t);
        noteOtherEdits(t);
    }
    noteStopRequests(t, index);
    if (stopPending() && running_) stopIfDue(t, index, restartRepeats);
    // A signal at the step that ends the run anyway (endTime, nextWrite):
    // the run ends by it all the same.
    if (!running_ && stopSignal_ == 0) stopSignal_ = pendingSignal_;
    if (write_) distinctName(t);
}

RunTime::StepSchedule RunTime::scheduleAt(long index, double previous, double t) const
{
    StepSchedule s{index, previous, t, control_.writeControl, control_.writeInterval, false};
    if (s.control != WriteControl::timeStep)
    {
        const double k = std::round(t/s.interval);
        if (hits(t, k*s.interval)) s.t = k*s.interval;
    }
    if (hits(s.t, control_.endTime) || s.t > control_.endTime)
    {
        if (hits(s.t, control_.endTime)) s.t = control_.endTime;
        s.ends = true;
    }
    return s;
}

bool RunTime::StepSchedule::writesEvery(double every) const
{
    return ends || (control == WriteControl::timeStep ? endsStepInterval(index, every*interval)
                                                      : reachesMultiple(previous, t, every*interval));
}

bool RunTime::writesAt(long index, double t, double every) const
{
    // Ahead, from the time the last step ended at, as scheduleWrite will.
    const StepSchedule s = index == decided_.index ? decided_ : scheduleAt(index, previousT_, t);
    return s.writesEvery(every);
}

void RunTime::scheduleWrite(double& t, long index)
{
    decided_ = scheduleAt(index, previousT_, t);
    t = decided_.t;
    write_ = decided_.writesEvery(1);
    if (decided_.ends)
    {
        running_ = false;
        stopReason_ = "end time reached";
    }
    previousT_ = t;
}

// A stop made at once would not be repeated by a restart: the restart
// sorts the particles anew where the run kept its neighbour lists, and
// the sums then add in another order. (Heat that lags, heatInterval, is
// written as it stands at a stop between write times.)
void RunTime::askStop(const std::string& reason, const std::string& also, double t, long index)
{
    if (stopPending()) return;
    pendingStop_ = reason;
    pendingSince_ = now_();
    pendingIndex_ = index;
    log_ << "\n" << reason << " at t = " << precise(t) << " (step " << index << "): writing and "
         << (writesExactly() ? "stopping at the next step a restart repeats exactly (within "
                               + precise(exactStopWait) + " s" + also + ")"
                             : "stopping now")
         << std::endl;
}

void RunTime::noteStopRequests(double t, long index)
{
    if (const int signal = pendingSignal.exchange(0))
    {
        // Into a stop already asked for (stopAt writeNow, endTime): that stop
        // ends by the signal, so that a calling loop stops too.
        if (stopPending() && pendingSignal_ == 0)
        {
            log_ << "\n" << signalReceived(signal) << " at t = " << precise(t) << " (step " << index
                 << "): already stopping (" << pendingStop_ << "); the run ends by the signal" << std::endl;
            pendingStop_ = signalReceived(signal);
        }
        if (pendingSignal_ == 0) pendingSignal_ = signal;
        askStop(signalReceived(signal), "; a second signal stops at once, without writing", t, index);
    }
    if (endTimePassed_) askStop("endTime lowered below the current time", "", t, index);
    switch (control_.stopAt)
    {
        case StopAt::endTime: break;
        case StopAt::writeNow: askStop("stopAt writeNow", "", t, index); break;
        case StopAt::noWriteNow:
            running_ = false; stopReason_ = "stopAt noWriteNow (not written)"; break;
        case StopAt::nextWrite:
            if (write_) { running_ = false; stopReason_ = "stopAt nextWrite"; }
            break;
    }
}

void RunTime::stopIfDue(double t, long index, bool restartRepeats)
{
    // A write time's write is one the run makes anyway.
    const bool exact = writesExactly() && (write_ || restartRepeats);
    const double waited = std::chrono::duration<double>(now_() - pendingSince_).count();
    if (!exact && writesExactly() && waited < exactStopWait) return;
    write_ = true;
    running_ = false;
    stopReason_ = pendingStop_;
    stopSignal_ = pendingSignal_;
    log_ << "Stopping at t = " << precise(t) << " (step " << index << ", " << index - pendingIndex_
         << " after the " << (pendingSignal_ ? "signal" : "request") << "): "
         << (exact ? "a restart from it repeats the uninterrupted run exactly"
             : !writesExactly() ? roundedWrite()
             : "no step a restart repeats exactly came within " + precise(exactStopWait)
               + " s; a restart from it goes on within round-off of the uninterrupted run")
         << std::endl;
}

int RunTime::signalSinceTheLastStep()
{
    return pendingSignal.exchange(0);
}

std::string RunTime::roundedWrite() const
{
    return "writeFormat ascii at writePrecision " + std::to_string(control_.writePrecision)
        + " rounds the state, so a restart goes on from rounded values, not as the uninterrupted run; "
          "writeFormat binary (or writePrecision 17) restarts exactly";
}

bool RunTime::stopSignalledBeforeTheLoop()
{
    const int signal = pendingSignal.exchange(0);
    if (signal == 0) return false;
    running_ = false;
    stopReason_ = signalReceived(signal) + " before the time loop";
    stopSignal_ = signal;
    return true;
}

void RunTime::distinctName(double t)
{
    // A folder name must tell its time from the time last written (or
    // started from): else a later time would replace an earlier one without
    // a word, as 0.016 and 0.02 both make "0.02" at timePrecision 1. So the
    // name must not be the last one, and must be off its time by less than
    // a tenth of the time since the last (OpenFOAM raises timePrecision in
    // such cases too).
    if (t == lastValue_) return;
    const double spacing = std::abs(t - lastValue_);
    auto unclear = [&]
    {
        const std::string name = timeName(t);
        return name == lastName_ || !(std::abs(std::strtod(name.c_str(), nullptr) - t) < 0.1*spacing);
    };
    const int before = control_.timePrecision;
    const std::string wouldBe = timeName(t);
    while (control_.timePrecision < 17 && unclear()) ++control_.timePrecision;
    if (control_.timePrecision != before)
    {
        log_ << "Warning: at timePrecision " << before << " time " << precise(t) << " would be written '" << wouldBe
             << "', which does not tell it from time " << precise(lastValue_) << " ('" << lastName_
             << "') to a tenth of the " << precise(spacing) << " s between them; raised timePrecision to "
             << control_.timePrecision << " for this run (raise it in system/controlDict)\n";
    }
    lastName_ = timeName(t);
    lastValue_ = t;
}

void RunTime::noteOtherEdits(double t)
{
    const auto now = now_();
    if (now - otherChecked_ < std::chrono::seconds(1)) return;
    otherChecked_ = now;
    // Without an edit nothing is allocated: the files known are stat'ed,
    // and the folders are listed anew only where an entry came, went or was
    // replaced (their own stamps changed).
    bool listed = true;
    for (std::size_t k = 0; k < folders_.size(); ++k)
    {
        const FileStamp folder = stamp(folders_[k]);
        if (folder != folderStamps_[k]) listed = false;
        folderStamps_[k] = folder;
    }
    if (listed)
    {
        for (auto& [file, last] : otherDictionaries_)
        {
            const FileStamp current = stamp(file);
            if (current == last) continue;
            last = current;
            noteOtherEdit(file, "changed", t);
        }
        return;
    }
    const DictionaryStamps current = otherDictionaries();
    for (const auto& [file, stamp] : current)
    {
        const auto before = otherDictionaries_.find(file);
        if (before == otherDictionaries_.end()) noteOtherEdit(file, "added", t);
        else if (before->second != stamp) noteOtherEdit(file, "changed", t);
    }
    for (const auto& [file, stamp] : otherDictionaries_)
    {
        if (current.count(file) == 0) noteOtherEdit(file, "removed", t);
    }
    otherDictionaries_ = current;
}

void RunTime::noteOtherEdit(const std::filesystem::path& file, const char* what, double t)
{
    log_ << "Note: " << file.parent_path().filename().string() << "/" << file.filename().string() << " "
         << what << " at t = " << t << ": dictionaries other than controlDict are read at the start of a "
            "run only, so this run goes on without the edit (Ctrl-C or stopAt writeNow writes the state to "
            "start again from)\n";
}

void RunTime::watchOtherDictionaries()
{
    for (std::size_t k = 0; k < folders_.size(); ++k) folderStamps_[k] = stamp(folders_[k]);
    otherDictionaries_ = otherDictionaries();
}

RunTime::DictionaryStamps RunTime::otherDictionaries() const
{
    DictionaryStamps found;
    // controlDict's own #includes are watched with it (reread).
    std::vector<std::filesystem::path> includes;
    for (const std::filesystem::path& file : control_.includes)
    {
        std::error_code ec;
        includes.push_back(std::filesystem::weakly_canonical(file, ec));
    }
    for (const std::filesystem::path& folder : folders_)
    {
        std::error_code ec;
        for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
        {
            // Not an editor's or a tool's own files beside them.
            const std::string name = entry.path().filename().string();
            auto endsWith = [&](const std::string& tail)
            {
                return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
            };
            if (name.empty() || name[0] == '.' || name[0] == '#' || endsWith("~") || endsWith(".swp")
                || endsWith(".bak") || endsWith(".orig") || endsWith(".tmp") || entry.path() == controlDict_
                || !entry.is_regular_file(ec)
                || (!includes.empty() && std::find(includes.begin(), includes.end(),
                                                   std::filesystem::weakly_canonical(entry.path(), ec))
                                         != includes.end()))
            {
                continue;
            }
            found.emplace(entry.path(), stamp(entry.path()));
        }
    }
    return found;
}

std::vector<RunTime::FileStamp> RunTime::includeStamps() const
{
    std::vector<FileStamp> stamps;
    for (const std::filesystem::path& file : control_.includes) stamps.push_back(stamp(file));
    return stamps;
}

bool RunTime::includesChanged() const
{
    for (std::size_t i = 0; i < control_.includes.size(); ++i)
    {
        if (stamp(control_.includes[i]) != includeStamps_[i]) return true;
    }
    return false;
}

void RunTime::reread(double t)
{
    const FileStamp now = stamp(controlDict_);
    if (now == FileStamp{} || (now == controlDictStamp_ && !includesChanged())) return;
    controlDictStamp_ = now;
    try
    {
        ControlDict fresh = ControlDict::read(case_.dir());
        std::ostringstream changes;
        noteStepEdits(fresh, changes);
        noteWriteEdits(fresh, changes);
        noteChange(changes, "runTimeModifiable", control_.runTimeModifiable, fresh.runTimeModifiable);
        keepForTheNextStart(fresh, changes);
        if (fresh.endTime <= t)
        {
            // Stopped as stopAt writeNow stops, so that a restart from the
            // write repeats the run; till then the old endTime bounds the steps.
            changes << "    endTime " << fresh.endTime << " is not after the current time " << t
                    << ": the run writes and stops as for stopAt writeNow\n";
            fresh.endTime = control_.endTime;
            endTimePassed_ = true;
        }
        const bool includesMoved = fresh.includes != control_.includes;
        control_ = std::move(fresh);
        if (includesMoved)
        {
            // What controlDict now includes is watched with it, not as another dictionary.
            watchOtherDictionaries();
        }
        log_ << "Re-read " << controlDict_.string() << " at t = " << t << ":\n"
             << (changes.str().empty() ? std::string("    no value changed\n") : changes.str());
    }
    catch (const FatalError& error)
    {
        log_ << "Warning: " << controlDict_.string() << " was modified but cannot be read; "
             << "keeping the previous settings:\n" << error.reportAs("--> the edit is not taken") << "\n";
    }
    // The files it included as last read (the edit may include others).
    includeStamps_ = includeStamps();
}

void RunTime::noteStepEdits(ControlDict& fresh, std::ostream& changes)
{
    noteChange(changes, "endTime", control_.endTime, fresh.endTime);
    noteChange(changes, "writeInterval", control_.writeInterval, fresh.writeInterval);
    noteChange(changes, "deltaT", control_.deltaT, fresh.deltaT);
    noteChange(changes, "maxDeltaT", control_.maxDeltaT, fresh.maxDeltaT);
    noteChange(changes, "adjustTimeStep", control_.adjustTimeStep, fresh.adjustTimeStep);
    noteChange(changes, "writeControl", writeControlName(control_.writeControl),
               writeControlName(fresh.writeControl));
    noteChange(changes, "purgeWrite", control_.purgeWrite, fresh.purgeWrite);
    // The start's leftover stays ignored until stopAt is edited (an
    // edit of endTime alone read it as a new request and stopped).
    if (leftoverStopAt_ && fresh.stopAt == *leftoverStopAt_) fresh.stopAt = control_.stopAt;
    else leftoverStopAt_.reset();
    noteChange(changes, "stopAt", stopAtName(control_.stopAt), stopAtName(fresh.stopAt));
}

void RunTime::noteWriteEdits(ControlDict& fresh, std::ostream& changes)
{
    const std::string rounds = positionsHeld_
        ? positionsRoundedBy(fresh, positionsHeld_->largest, positionsHeld_->dx) : std::string();
    if (!rounds.empty())
    {
        changes << "    writeFormat " << writeFormatName(fresh.writeFormat) << ", writePrecision "
                << fresh.writePrecision << ": not taken, kept at writeFormat " << writeFormatName(control_.writeFormat)
                << ", writePrecision " << control_.writePrecision << ": " << rounds << "\n";
        fresh.writeFormat = control_.writeFormat;
        fresh.writePrecision = control_.writePrecision;
    }
    noteChange(changes, "writeFormat", writeFormatName(control_.writeFormat), writeFormatName(fresh.writeFormat));
    noteChange(changes, "writePrecision", control_.writePrecision, fresh.writePrecision);
    noteChange(changes, "timeFormat", timeFormatName(control_.timeFormat), timeFormatName(fresh.timeFormat));
    // Against the file's last value: a precision this run raised is no edit.
    if (fresh.timePrecision != filePrecision_)
    {
        changes << "    timePrecision: " << filePrecision_ << " -> " << fresh.timePrecision;
        if (fresh.timePrecision < control_.timePrecision)
        {
            changes << ": kept at " << control_.timePrecision << " (a run raises it, never "
                       "lowers it, so that the times it writes keep apart)";
        }
        changes << "\n";
        filePrecision_ = fresh.timePrecision;
    }
    // A precision raised to keep time names apart stays raised.
    fresh.timePrecision = std::max(fresh.timePrecision, control_.timePrecision);
}

void RunTime::keepForTheNextStart(ControlDict& fresh, std::ostream& changes)
{
    // Where this run started is history: a new startFrom or startTime
    // applies to the next start.
    // Said once for each edit: against the file as last read.
    if (fresh.startFrom != fileStartFrom_ || fresh.startTime != fileStartTime_)
    {
        changes << "    startFrom/startTime: changed; used at the next start, not by this run\n";
    }
    fileStartFrom_ = fresh.startFrom;
    fileStartTime_ = fresh.startTime;
    fresh.startFrom = control_.startFrom;
    fresh.startTime = control_.startTime;
    // The run-time outputs are made once, at the start, from functions.
    const auto functionsTree = [](const ControlDict& c)
    {
        return c.functions ? c.functions->tree() : boost::property_tree::ptree();
    };
    if (functionsTree(fresh) != fileFunctions_)
    {
        changes << "    functions: changed; used at the next start, not by this run (its "
                   "run-time outputs keep the settings they started with)\n";
    }
    fileFunctions_ = functionsTree(fresh);
    fresh.functions = control_.functions;
}

void RunTime::holdPositions(double largest, double dx)
{
    refuseWritesRoundingPositions(case_.dir(), control_, largest, dx);
    positionsHeld_ = PositionsHeld{largest, dx};
}

void RunTime::purge(const std::string& written)
{
    if (control_.purgeWrite <= 0) return;
    purgeQueue_.push_back(written);
    while (purgeQueue_.size() > static_cast<std::size_t>(control_.purgeWrite))
    {
        // Renamed out of sight first: a kill during remove_all must not
        // leave a half-deleted time folder that a restart would start from.
        // The hidden name is one that removeUnfinishedWrites clears.
        const std::filesystem::path folder = case_.dir()/purgeQueue_.front();
        const std::filesystem::path aside = case_.dir()/("." + purgeQueue_.front() + ".purged.writing");
        purgeQueue_.pop_front();
        std::error_code ec;
        if (!std::filesystem::exists(folder, ec)) continue;
        std::filesystem::remove_all(aside, ec);
        std::filesystem::rename(folder, aside);
        std::filesystem::remove_all(aside);
    }
}

}  // namespace gearSPH
