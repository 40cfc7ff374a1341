// replay_main.cpp: runs a fuzz target over files, for compilers without libFuzzer (GCC): each
// argument is a file, or a folder whose files are run in name order. Options starting with '-'
// (libFuzzer's) are ignored. Exit status 0 when every input ran.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv)
{
    std::vector<std::filesystem::path> files;
    for (int i = 1; i < argc; ++i) {
        const std::filesystem::path p(argv[i]);
        if (argv[i][0] == '-') continue;
        if (std::filesystem::is_directory(p)) {
            std::vector<std::filesystem::path> in;
            for (const auto& entry : std::filesystem::directory_iterator(p))
                if (entry.is_regular_file()) in.push_back(entry.path());
            std::sort(in.begin(), in.end());
            files.insert(files.end(), in.begin(), in.end());
        } else {
            files.push_back(p);
        }
    }
    for (const auto& path : files) {
        std::ifstream in(path, std::ios::binary);
        const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    }
    std::printf("replayed %zu inputs\n", files.size());
    return 0;
}
