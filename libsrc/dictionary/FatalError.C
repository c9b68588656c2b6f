#include "dictionary/FatalError.H"

#include <algorithm>
#include <iostream>
#include <sstream>

namespace gearSPH
{

namespace
{

// Control characters shown as '?' (one for one, so the carets still line
// up): a NUL in a damaged file would end the report where what() stops.
std::string printable(std::string text)
{
    for (char& c : text)
    {
        const unsigned char u = static_cast<unsigned char>(c);
        if ((u < 0x20 && c != '\t' && c != '\n') || u == 0x7f) c = '?';
    }
    return text;
}

// The format of style.md: where, the line as written, carets under the
// offending text, then what went wrong and what to do.
std::string formatReport(const std::string& message, const SourceLocation& where,
                         const std::string& hint, const std::string& heading = "--> gearSPH FATAL ERROR")
{
    std::ostringstream os;
    os << heading;
    if (!where.file.empty() || where.line > 0)
    {
        os << " in " << (where.file.empty() ? "<input>" : where.file);
    }
    if (where.line > 0)
    {
        os << ", line " << where.line;
        if (where.column > 0) os << ", column " << where.column;
    }
    os << ":\n";
    if (where.line > 0 && !where.lineText.empty())
    {
        os << "    " << printable(where.lineText) << '\n';
        if (where.column > 0)
        {
            // Copy tabs so that the carets stay under the text however the
            // terminal expands them.
            std::string pad;
            for (int i = 0; i + 1 < where.column && i < int(where.lineText.size()); ++i)
            {
                pad += where.lineText[i] == '\t' ? '\t' : ' ';
            }
            os << "    " << pad << std::string(std::max(1, where.width), '^') << '\n';
        }
    }
    os << "    " << printable(message);
    std::istringstream lines(printable(hint));
    for (std::string line; std::getline(lines, line);)
    {
        os << "\n    " << line;
    }
    return os.str();
}

}  // namespace

FatalError::FatalError(const std::string& message, SourceLocation where,
                       std::string hint)
:
    std::runtime_error(formatReport(message, where, hint)),
    message_(message),
    where_(std::move(where)),
    hint_(std::move(hint))
{}

std::string FatalError::report() const
{
    return what();
}

std::string FatalError::reportAs(const std::string& heading) const
{
    return formatReport(message_, where_, hint_, heading);
}

int runGuarded(const std::function<int()>& body)
{
    try
    {
        return body();
    }
    catch (const FatalError& e)
    {
        std::cerr << '\n' << e.report() << '\n' << std::endl;
    }
    catch (const std::exception& e)
    {
        std::cerr << "\n--> gearSPH FATAL ERROR:\n    " << e.what() << '\n' << std::endl;
    }
    catch (...)
    {
        std::cerr << "\n--> gearSPH FATAL ERROR:\n    unknown exception\n" << std::endl;
    }
    return 1;
}

std::string joined(const std::vector<std::string>& words)
{
    std::string list;
    for (const std::string& word : words) list += (list.empty() ? "" : ", ") + word;
    return list;
}

std::string joinedAtMost(std::vector<std::string> words, std::size_t shown)
{
    if (words.size() > shown)
    {
        const std::size_t more = words.size() - shown;
        words.resize(shown);
        words.push_back("and " + std::to_string(more) + " more");
    }
    return joined(words);
}

std::string str(double value, int precision)
{
    std::ostringstream s;
    s.precision(precision);
    s << value;
    return s.str();
}

}  // namespace gearSPH
