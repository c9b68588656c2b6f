#include "dictionary/Tokenizer.H"

#include <cctype>

namespace gearSPH
{

bool isPunctuation(char c)
{
    switch (c)
    {
        case '{': case '}': case '(': case ')': case '[': case ']':
        case ';': case '"':
            return true;
        default:
            return false;
    }
}

namespace
{

bool isSpace(char c)
{
    return std::isspace(static_cast<unsigned char>(c)) != 0;
}

}  // namespace

void Tokenizer::fail(const Token& at, const std::string& message,
                     const std::string& hint) const
{
    throw FatalError(message, source_.locate(at.begin, at.width()), hint);
}

const Token& Tokenizer::peek()
{
    if (!peeked_) peeked_ = next();
    return *peeked_;
}

Token Tokenizer::next()
{
    if (peeked_)
    {
        Token t = std::move(*peeked_);
        peeked_.reset();
        return t;
    }
    skipSpaceAndComments();
    const std::string& s = source_.text();
    Token t;
    t.begin = t.end = pos_;
    if (pos_ >= s.size()) return t;
    const char c = s[pos_];
    if (c == '"') return readString();
    if (isPunctuation(c))
    {
        t.kind = TokenKind::punctuation;
        t.text = std::string(1, c);
        t.end = ++pos_;
        return t;
    }
    return readWord();
}

void Tokenizer::skipSpaceAndComments()
{
    const std::string& s = source_.text();
    while (pos_ < s.size())
    {
        if (isSpace(s[pos_]))
        {
            ++pos_;
        }
        else if (s.compare(pos_, 2, "//") == 0)
        {
            pos_ = s.find('\n', pos_);
            if (pos_ == std::string::npos) pos_ = s.size();
        }
        else if (s.compare(pos_, 2, "/*") == 0)
        {
            const std::size_t close = s.find("*/", pos_ + 2);
            if (close == std::string::npos)
            {
                Token open;
                open.begin = pos_;
                open.end = pos_ + 2;
                fail(open, "comment '/*' is never closed",
                     "close it with '*/'");
            }
            pos_ = close + 2;
        }
        else
        {
            break;
        }
    }
}

Token Tokenizer::readWord()
{
    const std::string& s = source_.text();
    Token t;
    t.kind = TokenKind::word;
    t.begin = pos_;
    const auto endsWord = [&](std::size_t i)
    {
        return isSpace(s[i]) || isPunctuation(s[i])
            || s.compare(i, 2, "//") == 0 || s.compare(i, 2, "/*") == 0;
    };

    // ${a/b}: the braces belong to the macro, not to a dictionary.
    if (s.compare(pos_, 2, "${") == 0)
    {
        const std::size_t close = s.find_first_of("}\n", pos_ + 2);
        if (close == std::string::npos || s[close] != '}')
        {
            t.end = pos_ + 2;
            fail(t, "'${' is never closed", "write ${name} on one line");
        }
        pos_ = close + 1;
        t.end = pos_;
        t.text = s.substr(t.begin, t.end - t.begin);
        return t;
    }

    std::size_t i = pos_;
    while (i < s.size() && !endsWord(i)) ++i;

    // OpenFOAM words may hold balanced brackets, as in div(phi,U); a '('
    // that is not closed within the word starts a list instead.
    if (i < s.size() && s[i] == '(' && std::isalpha(static_cast<unsigned char>(s[pos_])))
    {
        std::size_t j = i;
        int depth = 0;
        while (j < s.size())
        {
            const char c = s[j];
            if (c == '(') ++depth;
            else if (c == ')') { if (depth == 0) break; --depth; }
            else if (endsWord(j)) break;
            ++j;
        }
        if (depth == 0) i = j;
    }
    pos_ = i;
    t.end = i;
    t.text = s.substr(t.begin, t.end - t.begin);
    return t;
}

Token Tokenizer::readString()
{
    const std::string& s = source_.text();
    Token t;
    t.kind = TokenKind::string;
    t.begin = pos_;
    std::size_t i = pos_ + 1;
    while (true)
    {
        if (i >= s.size() || s[i] == '\n')
        {
            t.end = t.begin + 1;
            fail(t, "string is never closed",
                 "a string ends with '\"' on the line it starts");
        }
        const char c = s[i];
        if (c == '"') break;
        if (c == '\\' && i + 1 < s.size())
        {
            const char e = s[i + 1];
            // Only \" and \\ are escapes (as in OpenFOAM); a backslash before
            // a newline continues the string on the next line.
            if (e == '"' || e == '\\') { t.text += e; i += 2; continue; }
            if (e == '\n') { i += 2; continue; }
        }
        t.text += c;
        ++i;
    }
    pos_ = i + 1;
    t.end = pos_;
    return t;
}

}  // namespace gearSPH
