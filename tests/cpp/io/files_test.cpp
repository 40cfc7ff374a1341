// Paths checked before work, and files written all or nothing.
#include "esr/io/files.h"

#include "esr/core/errors.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace esr;
using namespace esr::test;
namespace fs = std::filesystem;

namespace {

std::string contents(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> names_in(const std::string& dir)
{
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

TEST(Files, AnInputMustBeAReadableFile)
{
    const std::string dir = scratch_dir("files_input");
    const std::string file = write_text(dir + "/a.off", "OFF\n");
    EXPECT_EQ(error_of([&] { check_readable_file(file, "INPUT"); }), "");
    EXPECT_EQ(error_of([&] { check_readable_file(dir + "/b.off", "INPUT"); }), "INPUT '" + dir + "/b.off' does not exist");
    fs::create_directory(dir + "/c.off");
    EXPECT_EQ(error_of([&] { check_readable_file(dir + "/c.off", "INPUT"); }), "INPUT '" + dir + "/c.off' is a folder, not a file");
    EXPECT_EQ(error_of([&] { check_readable_file("/dev/null", "--density-weights"); }),
              "--density-weights '/dev/null' is not a regular file");
    ASSERT_EQ(::mkfifo((dir + "/pipe.off").c_str(), 0600), 0);  // the readers take pipes
    EXPECT_EQ(error_of([&] { check_readable_file(dir + "/pipe.off", "INPUT"); }), "");
}

TEST(Files, AnOutputNeedsAnExistingWritableFolder)
{
    const std::string dir = scratch_dir("files_output");
    EXPECT_EQ(error_of([&] { check_writable_file(dir + "/new.off", "OUTPUT"); }), "");
    EXPECT_EQ(error_of([&] { check_writable_file(dir + "/missing/s.json", "--stats-json"); }),
              "--stats-json '" + dir + "/missing/s.json': the folder '" + dir + "/missing' does not exist");
    EXPECT_EQ(error_of([&] { check_writable_file(dir, "OUTPUT"); }), "OUTPUT '" + dir + "' is a folder; give a file name");
    const std::string file = write_text(dir + "/plain", "x");
    EXPECT_EQ(error_of([&] { check_writable_file(file + "/f.obj", "--features-out"); }),
              "--features-out '" + file + "/f.obj': '" + file + "' is not a folder");
    EXPECT_EQ(error_of([&] { check_writable_file("", "OUTPUT"); }), "OUTPUT: the file name is empty");
    EXPECT_EQ(error_of([&] { check_writable_file("/dev/null", "--stats-json"); }), "");  // written in place
    EXPECT_EQ(error_of([&] { check_writable_file("relative.off", "OUTPUT"); }), "");  // the current folder
}

TEST(Files, AllFilesAreWrittenWithNoTemporaryLeft)
{
    const std::string dir = scratch_dir("files_write");
    write_text(dir + "/b.txt", "old contents, longer than the new");
    write_files_atomically({{dir + "/a.off", "first"}, {dir + "/b.txt", "second"}});
    EXPECT_EQ(contents(dir + "/a.off"), "first");
    EXPECT_EQ(contents(dir + "/b.txt"), "second");
    EXPECT_EQ(names_in(dir), (std::vector<std::string>{"a.off", "b.txt"}));
}

TEST(Files, OneFailureLeavesNoFileAtAll)
{
    const std::string dir = scratch_dir("files_fail");
    try {
        write_files_atomically({{dir + "/a.off", "first"}, {dir + "/missing/b.json", "second"}});
        FAIL() << "written";
    } catch (const RemeshError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot write '" + dir + "/missing/b.json'"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(names_in(dir).empty());
}

TEST(Files, ALinkIsKeptAndItsTargetReplaced)
{
    const std::string dir = scratch_dir("files_link");
    write_text(dir + "/target.off", "old");
    fs::create_symlink(dir + "/target.off", dir + "/link.off");
    write_files_atomically({{dir + "/link.off", "new"}});
    EXPECT_TRUE(fs::is_symlink(dir + "/link.off"));
    EXPECT_EQ(contents(dir + "/target.off"), "new");
    EXPECT_EQ(names_in(dir), (std::vector<std::string>{"link.off", "target.off"}));
}

TEST(Files, ASpecialFileIsWrittenInPlace)
{
    EXPECT_NO_THROW(write_files_atomically({{"/dev/null", "discarded"}}));
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
}
