#pragma once
// Reads the reference CSV files of tests/validation/reference/ (copied
// from shared/reference): '#' comment lines, a header row, then numbers.

#include "dictionary/FatalError.H"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gearSPH
{

struct ReferenceTable
{
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;  // as text ("inf" stays)

    static ReferenceTable read(const std::string& name)
    {
        const std::filesystem::path file =
            std::filesystem::path(GEARSPH_PROJECT_DIR)/"tests/validation/reference"/name;
        std::ifstream in(file);
        if (!in) throw FatalError("cannot read reference data " + file.string());
        ReferenceTable table;
        std::string line;
        while (std::getline(in, line))
        {
            if (line.empty() || line[0] == '#') continue;
            std::vector<std::string> cells;
            std::stringstream cells_(line);
            std::string cell;
            while (std::getline(cells_, cell, ',')) cells.push_back(cell);
            if (table.columns.empty()) table.columns = cells;
            else table.rows.push_back(cells);
        }
        return table;
    }

    std::size_t column(const std::string& name) const
    {
        for (std::size_t i = 0; i < columns.size(); ++i) if (columns[i] == name) return i;
        throw FatalError("reference table has no column '" + name + "'");
    }
};

}  // namespace gearSPH
