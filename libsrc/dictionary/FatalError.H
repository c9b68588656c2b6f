#pragma once
// The one error type of gearSPH: what went wrong, where (file, line, column,
// the line as written) and what to do about it. Readers throw it; each
// application's main prints report() and exits non-zero.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gearSPH
{

// A place in an input file. line and column are 1-based; 0 means unknown.
struct SourceLocation
{
    std::string file;
    int line = 0;
    int column = 0;
    std::string lineText;  // the whole line as written, for quoting
    int width = 1;         // characters to underline under the caret
};

// A whole file as the place (no line): a missing or unreadable one.
inline SourceLocation inFile(const std::filesystem::path& file)
{
    SourceLocation where;
    where.file = file.string();
    return where;
}

class FatalError : public std::runtime_error
{
public:
    explicit FatalError(const std::string& message,
                        SourceLocation where = {},
                        std::string hint = {});

    const std::string& message() const { return message_; }
    const SourceLocation& where() const { return where_; }
    const std::string& hint() const { return hint_; }

    // The full multi-line report:
    //   --> gearSPH FATAL ERROR in system/gearDict, line 14, column 9:
    //           modlue      4e-3;
    //           ^^^^^^
    //       unknown keyword 'modlue' in gears/pinion; did you mean 'module'?
    std::string report() const;
    // The same under another first line's heading, for an error that does
    // not stop the application (a run-time edit not taken).
    std::string reportAs(const std::string& heading) const;

private:
    std::string message_;
    SourceLocation where_;
    std::string hint_;
};

// Runs an application's body; prints a FatalError's report (or any other
// exception's text) to stderr and returns 1, else returns what body returns.
int runGuarded(const std::function<int()>& body);

// "a, b, c": words as a message lists them ("" for none).
std::string joined(const std::vector<std::string>& words);
// The first `shown` of them joined, then "and N more" for the rest: a list
// that may be long, kept to a line.
std::string joinedAtMost(std::vector<std::string> words, std::size_t shown);

// A number as a message shows it, to precision significant digits: "0.5",
// not std::to_string's "0.500000".
std::string str(double value, int precision = 6);

}  // namespace gearSPH
