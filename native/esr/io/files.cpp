#include "esr/io/files.h"

#include "esr/core/errors.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace esr {
namespace {

namespace fs = std::filesystem;

constexpr int kTemporaryNameAttempts = 100;  // names tried before giving up (each taken by another)

std::string named(const std::string& role, const std::string& path)
{
    return role.empty() ? "'" + path + "'" : role + " '" + path + "'";
}

std::string folder_of(const std::string& path)
{
    const fs::path folder = fs::path(path).parent_path();
    return folder.empty() ? "." : folder.string();
}

// A file that exists and is not a regular one (a terminal, /dev/null, a pipe): written in
// place, since there is nothing to rename over it.
bool is_special(const std::string& path)
{
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    return !ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st);
}

// The file a path names: a symbolic link to a regular file is replaced at its target.
std::string resolved(const std::string& path)
{
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(path, ec))) return path;
    const fs::path target = fs::canonical(path, ec);
    return ec ? path : target.string();
}

// Writes all of `bytes` to `fd`; false with errno set on failure.
bool write_all(int fd, const std::string& bytes)
{
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<std::size_t>(n);
    }
    return true;
}

[[noreturn]] void cannot_write(const std::string& path, int error)
{
    throw RemeshError("cannot write '" + path + "': " + std::strerror(error));
}

// Temporary files not yet renamed, and files already renamed into place: both are removed
// unless commit() is reached.
class Transaction {
public:
    ~Transaction()
    {
        if (committed_) return;
        for (const auto& p : temporaries_) ::unlink(p.c_str());
        for (const auto& p : placed_) ::unlink(p.c_str());
    }
    void add_temporary(const std::string& p) { temporaries_.push_back(p); }
    void placed(std::size_t i, const std::string& path)
    {
        temporaries_[i].clear();
        placed_.push_back(path);
    }
    const std::string& temporary(std::size_t i) const { return temporaries_[i]; }
    void commit() { committed_ = true; }

private:
    std::vector<std::string> temporaries_, placed_;
    bool committed_ = false;
};

// A new file beside `path`, ".NAME.tmp-PID-K", opened for writing, and its name in `temporary`
// (left empty when none could be made: a name another process holds is never ours to remove).
int create_beside(const std::string& path, std::string& temporary)
{
    static std::atomic<unsigned> counter{0};
    const fs::path p(path);
    temporary.clear();
    for (int attempt = 0; attempt < kTemporaryNameAttempts; ++attempt) {
        const std::string name = (p.parent_path() / ("." + p.filename().string() + ".tmp-" +
                                                     std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                                     .string();
        const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) temporary = name;
        if (fd >= 0 || errno != EEXIST) return fd;
    }
    errno = EEXIST;
    return -1;
}

}  // namespace

void check_readable_file(const std::string& path, const std::string& role)
{
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (st.type() == fs::file_type::not_found) throw InvalidInputError(named(role, path) + " does not exist");
    if (ec) throw InvalidInputError(named(role, path) + " cannot be examined: " + ec.message());
    if (fs::is_directory(st)) throw InvalidInputError(named(role, path) + " is a folder, not a file");
    if (!fs::is_regular_file(st) && st.type() != fs::file_type::fifo)
        throw InvalidInputError(named(role, path) + " is not a regular file");
    if (::access(path.c_str(), R_OK) != 0)
        throw InvalidInputError(named(role, path) + " cannot be read: " + std::strerror(errno));
}

void check_writable_file(const std::string& path, const std::string& role)
{
    if (path.empty()) throw InvalidInputError(role + ": the file name is empty");
    std::error_code ec;
    if (fs::is_directory(fs::status(path, ec)))
        throw InvalidInputError(named(role, path) + " is a folder; give a file name");
    if (is_special(path)) return;  // written in place (write_files_atomically)
    const std::string folder = folder_of(resolved(path));
    const fs::file_status st = fs::status(folder, ec);
    if (st.type() == fs::file_type::not_found)
        throw InvalidInputError(named(role, path) + ": the folder '" + folder + "' does not exist");
    if (!fs::is_directory(st)) throw InvalidInputError(named(role, path) + ": '" + folder + "' is not a folder");
    if (::access(folder.c_str(), W_OK | X_OK) != 0)
        throw InvalidInputError(named(role, path) + ": the folder '" + folder + "' is not writable (" +
                                std::strerror(errno) + ")");
}

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files)
{
    Transaction transaction;
    std::vector<std::string> targets;
    // every file complete in a temporary beside it, or written in place when it is special
    for (const auto& [path, bytes] : files) {
        targets.push_back(resolved(path));
        std::string temporary;
        int fd = -1;
        if (is_special(path)) {
            fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
        } else {
            fd = create_beside(targets.back(), temporary);
        }
        transaction.add_temporary(temporary);
        if (fd < 0) cannot_write(path, errno);
        const bool ok = write_all(fd, bytes) && (!temporary.empty() ? ::fsync(fd) == 0 : true);
        const int error = errno;
        if (::close(fd) != 0 && ok) cannot_write(path, errno);
        if (!ok) cannot_write(path, error);
    }
    // then all renamed into place
    for (std::size_t i = 0; i < files.size(); ++i) {
        if (transaction.temporary(i).empty()) continue;
        if (std::rename(transaction.temporary(i).c_str(), targets[i].c_str()) != 0) cannot_write(files[i].first, errno);
        transaction.placed(i, targets[i]);
    }
    transaction.commit();
}

}  // namespace esr
