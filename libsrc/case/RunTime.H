#pragma once
// The time loop's control, as OpenFOAM's Time: where the run starts, how far
// the next step may go (write and end times), when to write, and when to
// stop — with what OpenFOAM gets wrong fixed (design.md §4): the end time is
// always written, SIGINT/SIGTERM and `stopAt writeNow` write and stop
// cleanly, every run-time change of controlDict is logged, and later time
// folders are never overwritten silently.

#include "case/Case.H"
#include "case/ControlDict.H"

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gearSPH
{

// The rules of writing every so many seconds or steps, for the time
// folders and the run-time outputs alike: t equals target within the
// round-off of the accumulated steps; the first multiple of interval after
// t (t itself left out); a step from tBefore to t reaches a multiple it had
// not; the step that ends at index is one of every everySteps.
bool hits(double t, double target);
double nextMultiple(double t, double interval);
bool reachesMultiple(double tBefore, double t, double interval);
bool endsStepInterval(long index, double everySteps);

class RunTime
{
public:
    // Installs the SIGINT/SIGTERM handlers (the first signal writes and
    // stops, see stepDone; a second stops at once); chooses the
    // start folder from startFrom. Refuses (FatalError) to start where
    // later time folders exist, unless overwrite.
    // Refuses too a case another RunTime (another solver) runs in: it holds
    // a lock on the case's .gearSPHFoam.lock while it exists.
    // now: the wall clock that the wait for an exact stop (exactStopWait)
    // and the once-a-second check of the other dictionaries go by; a test
    // gives one it sets forward instead of sleeping.
    using Clock = std::function<std::chrono::steady_clock::time_point()>;
    RunTime(const Case& run, ControlDict control, bool overwrite, std::ostream& log,
            Clock now = std::chrono::steady_clock::now);

    const ControlDict& control() const { return control_; }
    const TimeDirectory& startDirectory() const { return start_; }

    // The writes must hold positions as large as `largest` [m] within a
    // tenth of dx (positionsRoundedBy): a FatalError at controlDict's
    // writePrecision where they do not; a run-time edit to such a
    // writeFormat or writePrecision is not taken (the log says why).
    void holdPositions(double largest, double dx);

    // The largest step allowed from t: maxDeltaT, the end time and (with
    // adjustableRunTime) the next write time.
    double maxDeltaT(double t) const;

    // After a step: snaps t onto a write or end time it hit within
    // round-off, re-reads a modified controlDict, notices signals, and
    // decides whether to write and whether to go on. A signal or `stopAt
    // writeNow` stops at the first step after it whose state a restart
    // repeats exactly (restartRepeats, which the caller works out while
    // stopPending(); a write time's is anyway), or after exactStopWait
    // seconds of waiting for one. Where the fields are written rounded
    // (!writesExactly()), no restart repeats the run: it stops at once.
    void stepDone(double& t, long index, bool restartRepeats);
    bool stopPending() const { return !pendingStop_.empty(); }
    static constexpr double exactStopWait = 10;  // [s]
    // Binary, or ascii at 17 digits: a restart reads back the state's bits.
    bool writesExactly() const
    { return control_.writeFormat == WriteFormat::binary || control_.writePrecision >= 17; }

    // Before the time loop (while the fluid settles): whether a signal asks
    // to stop. The run then ends with nothing written: the start folder
    // still holds the state to begin from.
    bool stopSignalledBeforeTheLoop();

    bool writeTime() const { return write_; }
    // Whether that write is one the schedule makes (writeControl, or
    // endTime as it stands, lowered to a time ahead too), which a run
    // straight through makes as well; else a stop's (a signal, stopAt
    // writeNow, endTime lowered below the time reached).
    bool scheduledWrite() const { return decided_.writesEvery(1); }
    // Whether the step to index, ending at t, ends at one in
    // every `every` of the schedule's write times, or at endTime; not at a
    // stop's write, which no step knows ahead. Before stepDone it is worked
    // out ahead; after, it is the step's own decision, made before the
    // re-read: the run-time outputs of writeControl writeTime ask before
    // the step (for its loads) and after it, and the two agree.
    bool writesAt(long index, double t, double every) const;
    bool running() const { return running_; }
    // Why the run stopped ("end time reached", "SIGINT received",
    // "stopAt writeNow").
    const std::string& stopReason() const { return stopReason_; }
    // The signal (SIGINT, SIGTERM) the run stopped on; 0 for any other stop.
    int stopSignal() const { return stopSignal_; }
    // A SIGINT/SIGTERM that came after the last step (while the final write
    // or the summary ran), taken once; 0 if none.
    static int signalSinceTheLastStep();

    std::string timeName(double t) const { return control_.timeName(t); }
    // After this run wrote the time folder `written`: where purgeWrite > 0,
    // queues it and removes the oldest queued beyond purgeWrite, as
    // OpenFOAM does. Only folders this run wrote while purgeWrite > 0 are
    // queued: the start folder, an earlier run's, and those written while
    // it was 0 (before an edit raised it) are kept.
    void purge(const std::string& written);

private:
    // The schedule's decision for the step to index from previous to t
    // (t snapped onto the write or end time it hit within round-off), with
    // the rule it was made by.
    struct StepSchedule
    {
        long index;
        double previous, t;
        WriteControl control;
        double interval;
        bool ends;
        // At one in every `every` of the rule's write times, or the end.
        bool writesEvery(double every) const;
    };
    StepSchedule scheduleAt(long index, double previous, double t) const;
    // stepDone's parts, in its order (the re-read between the first two).
    // Whether t writes or ends the run, t snapped as scheduleAt does.
    void scheduleWrite(double& t, long index);
    // A signal, an endTime lowered past t or a stopAt, as a stop asked for
    // (askStop: logged, made by stopIfDue) or made at once.
    void noteStopRequests(double t, long index);
    void askStop(const std::string& reason, const std::string& also, double t, long index);
    // The stop asked for, made where this step's state is one a restart
    // repeats, or where none can be or the wait for one is over.
    void stopIfDue(double t, long index, bool restartRepeats);
    // Why a restart from this run's writes is not exact (!writesExactly()).
    std::string roundedWrite() const;
    // The constructor's parts, in its order (with the refusal of a case
    // with no time folder, and of a start folder with no fields, between
    // them). The writer (this run) repairs what a killed write left, and
    // says so; the tools that only read the times leave it be.
    void repairCutOffWrites();
    // The start time folder startFrom names (startTime's must exist).
    void chooseStart(const std::vector<TimeDirectory>& times);
    // Later time folders than the start: refused, or with -overwrite said
    // to be replaced as this run writes their times.
    void checkLaterTimes(const std::vector<TimeDirectory>& times, bool overwrite);
    // A stopAt left over from stopping a run is ignored (and said to be);
    // a start past endTime refused, one at endTime a run already done.
    void checkStopAtAndEndTime();
    // controlDict, its includes and the other dictionaries as they are at
    // the start, for the edits reread and noteOtherEdits notice; the
    // startFrom, startTime and functions an edit is weighed against.
    void watchDictionaries();
    // controlDict as edited, where it changed: what is taken, logged.
    void reread(double t);
    // reread's parts, each logging to changes what it takes (or keeps).
    // endTime, writeInterval, the step, writeControl, purgeWrite, stopAt.
    void noteStepEdits(ControlDict& fresh, std::ostream& changes);
    // writeFormat and writePrecision (kept where they would round the
    // positions held), timeFormat, timePrecision (raised, never lowered).
    void noteWriteEdits(ControlDict& fresh, std::ostream& changes);
    // startFrom, startTime and functions: for the next start, not this run.
    void keepForTheNextStart(ControlDict& fresh, std::ostream& changes);
    double nextWriteTime(double t) const;
    // Raises timePrecision where the folder name of t would not tell it
    // from the time last written (or started from).
    void distinctName(double t);
    // What identifies a file's present version: modification time, size,
    // inode and device (all 0: it cannot be read). Plain numbers, so that
    // the check every step allocates nothing.
    using FileStamp = std::array<std::int64_t, 5>;
    static FileStamp stamp(const std::filesystem::path& file);

    const Case& case_;
    // The case's .gearSPHFoam.lock, open and locked while the run lasts (fd
    // -1: no lock); removed and closed however the constructor or the run
    // ends (a kill -9 leaves the file, unlocked).
    struct CaseLock
    {
        int fd = -1;
        std::filesystem::path file;
        CaseLock() = default;
        // Two solvers in one case would write the same time folders through
        // the same temporary names: a FatalError, naming the holder, where
        // another run holds caseDir's lock; a note in log where none can be
        // taken.
        void take(const std::filesystem::path& caseDir, std::ostream& log);
        CaseLock(const CaseLock&) = delete;
        CaseLock& operator=(const CaseLock&) = delete;
        ~CaseLock();
    };
    CaseLock caseLock_;
    ControlDict control_;
    struct PositionsHeld { double largest, dx; };
    std::optional<PositionsHeld> positionsHeld_;
    std::ostream& log_;
    TimeDirectory start_;
    std::filesystem::path controlDict_;  // the file reread checks each step
    FileStamp controlDictStamp_{};
    // And the files it #includes (ControlDict::includes), in their order.
    std::vector<FileStamp> includeStamps() const;
    bool includesChanged() const;  // allocates nothing (checked each step)
    std::vector<FileStamp> includeStamps_;
    // The case's other dictionaries (system/, constant/), read at the start
    // only: an edit during the run is logged once as for the next start
    // (checked once a second).
    void noteOtherEdits(double t);
    using DictionaryStamps = std::map<std::filesystem::path, FileStamp>;
    DictionaryStamps otherDictionaries() const;
    void watchOtherDictionaries();  // their stamps and the folders' as they are now
    DictionaryStamps otherDictionaries_;
    void noteOtherEdit(const std::filesystem::path& file, const char* what, double t);
    std::array<std::filesystem::path, 2> folders_;  // system/, constant/
    std::array<FileStamp, 2> folderStamps_{};
    Clock now_;
    std::chrono::steady_clock::time_point otherChecked_;
    double previousT_ = 0;
    std::string lastName_;   // of the time last written, or the start
    double lastValue_ = 0;
    bool write_ = false;
    // The last stepDone's (before the first, a step from 0 to 0 that writes nothing).
    StepSchedule decided_{-1, 0, 0, WriteControl::runTime, 1, false};
    bool running_ = true;
    std::string stopReason_;
    int stopSignal_ = 0;
    int pendingSignal_ = 0;  // the signal of pendingStop_, if one asked for it
    // A stopAt other than endTime found at the start, ignored while the file
    // keeps it.
    std::optional<StopAt> leftoverStopAt_;
    int filePrecision_ = 0;  // controlDict's timePrecision as last read
    // controlDict's entries this run does not take as last read, so that
    // an edit of them is said once.
    StartFrom fileStartFrom_ = StartFrom::latestTime;
    double fileStartTime_ = 0;
    boost::property_tree::ptree fileFunctions_;
    std::deque<std::string> purgeQueue_;  // see purge
    bool endTimePassed_ = false;  // endTime edited to before the current time
    // A stop asked for (its reason) and not made yet, since when, at which step.
    std::string pendingStop_;
    std::chrono::steady_clock::time_point pendingSince_;
    long pendingIndex_ = 0;
};

}  // namespace gearSPH
