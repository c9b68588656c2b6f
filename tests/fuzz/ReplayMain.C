// Runs a fuzz target on stored inputs, without libFuzzer: the regression
// test of each input the fuzzer once found (tests/fuzz/regressions/) and of
// the seeds. Usage: <target>Replay FILE|DIR...  (a directory: every file in
// it). Exit 0 when every input was handled; a crash is the test failing.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));

namespace fs = std::filesystem;

int main(int argc, char* argv[])
{
    if (LLVMFuzzerInitialize)
    {
        LLVMFuzzerInitialize(&argc, &argv);
    }
    std::vector<fs::path> inputs;
    for (int i = 1; i < argc; ++i)
    {
        const fs::path arg(argv[i]);
        if (fs::is_directory(arg))
        {
            for (const fs::directory_entry& entry : fs::directory_iterator(arg))
            {
                if (entry.is_regular_file()) inputs.push_back(entry.path());
            }
        }
        else if (fs::is_regular_file(arg))
        {
            inputs.push_back(arg);
        }
        else
        {
            std::cerr << argv[0] << ": no input file or folder " << arg << '\n';
            return 1;
        }
    }
    if (inputs.empty())
    {
        std::cerr << argv[0] << ": no inputs given\n";
        return 1;
    }
    std::sort(inputs.begin(), inputs.end());
    for (const fs::path& input : inputs)
    {
        std::ifstream in(input, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
        std::cout << "replaying " << input.filename().string() << " (" << bytes.size()
                  << " bytes)" << std::endl;
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                               bytes.size());
    }
    std::cout << inputs.size() << " inputs handled\n";
    return 0;
}
