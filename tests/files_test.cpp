// Tests of writeOutput (src/util/files.h): what every output of shadediff goes
// through. Everything happens in a fresh temporary folder; the system's /dev
// is never written. Links, FIFOs, a device node, descriptors, a directory in
// the way, a read-only directory and full disks (a file size limit, and a
// small tmpfs where the kernel lets a test mount one).
#include "src/util/files.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <thread>

#include "src/util/error.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using testing::readBytes;
using testing::writeBytes;

struct OutputDir : testing::TempDir {
    OutputDir() : TempDir("files-test") {}
};

// Bytes that are not all alike, so a partial or shuffled write shows.
std::string payload(std::size_t n) {
    std::string s(n, '\0');
    std::uint32_t x = 12345;
    for (char& c : s) {
        x = x * 1103515245u + 12345u;
        c = char(x >> 24);
    }
    return s;
}

// Runs `f`, expects an Error whose message starts with `prefix`, returns it.
std::string expectError(const std::function<void()>& f, const std::string& prefix,
                        ExitCode code = ExitCode::BadInput) {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), code) << e.what();
        EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error; expected one starting with: " << prefix;
    return {};
}

// Reads everything from `fd` on a thread until end of file.
class Drain {
public:
    explicit Drain(int fd)
        : thread_([this, fd] {
              char buf[65536];
              for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) bytes_.append(buf, n);
              ::close(fd);
          }) {}
    // Waits for end of file; every writer must have closed the pipe first.
    std::string take() {
        thread_.join();
        return bytes_;
    }

private:
    std::string bytes_;
    std::thread thread_;
};

// Runs `f` in a child process, which reports back a line of text (empty: all
// was well); the parent gets that text. For what a test cannot undo in its
// own process: dropping root, a mount namespace.
std::string inChild(const std::function<std::string()>& f) {
    int fds[2];
    if (::pipe(fds) != 0) return "pipe failed";
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(fds[0]);
        std::string report;
        try {
            report = f();
        } catch (const std::exception& e) {
            report = std::string("exception: ") + e.what();
        }
        (void)!::write(fds[1], report.data(), report.size());
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string report;
    char buf[4096];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) report.append(buf, n);
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status)) return "the child died";
    return report;
}

// The message of the Error that `f` throws, or "no error".
std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(Outputs, NewAndExistingRegularFilesAreReplacedWithNoTemporaryLeft) {
    OutputDir dir;
    const std::string path = dir.file("out.json");
    writeOutput(path, "first\n");
    EXPECT_EQ(readBytes(path), "first\n");
    fs::permissions(path, fs::perms(0640));
    const std::string big = payload(3 << 20);  // several write() calls
    writeOutput(path, big);
    EXPECT_EQ(readBytes(path), big);
    EXPECT_EQ(fs::status(path).permissions() & fs::perms::mask, fs::perms(0640))
        << "the replaced file keeps its permission bits";
    EXPECT_EQ(dir.entries(), std::set<std::string>{"out.json"});
    EXPECT_EQ(resolveOutput(path).kind, OutputTarget::Kind::RegularFile);
    EXPECT_EQ(resolveOutput(dir.file("new.json")).kind, OutputTarget::Kind::NewFile);
}

TEST(Outputs, SymlinkIsWrittenThroughAndKept) {
    OutputDir dir;
    fs::create_directory(dir.file("elsewhere"));
    const std::string target = dir.file("elsewhere/real.png");
    writeBytes(target, "old");
    // An absolute link, and a relative link to that link.
    fs::create_symlink(target, dir.file("abs.png"));
    fs::create_symlink("abs.png", dir.file("rel.png"));

    writeOutput(dir.file("abs.png"), "via absolute link", OutputKind::Binary);
    EXPECT_EQ(readBytes(target), "via absolute link");
    writeOutput(dir.file("rel.png"), "via two links", OutputKind::Binary);
    EXPECT_EQ(readBytes(target), "via two links");

    EXPECT_TRUE(fs::is_symlink(dir.file("abs.png")));
    EXPECT_TRUE(fs::is_symlink(dir.file("rel.png")));
    EXPECT_EQ(fs::read_symlink(dir.file("rel.png")), "abs.png");
    // The temporary went to the target's directory and is gone from both.
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"abs.png", "elsewhere", "rel.png"}));
    EXPECT_EQ(dir.entries("elsewhere"), std::set<std::string>{"real.png"});
    EXPECT_EQ(resolveOutput(dir.file("rel.png")).path, target);
}

// Decided (files.h): a dangling link creates its target, as a shell's `>`
// does, and stays a link; a dangling link into a missing directory is an
// error that names both.
TEST(Outputs, DanglingSymlinkCreatesItsTarget) {
    OutputDir dir;
    fs::create_symlink("made.txt", dir.file("dangling.txt"));
    EXPECT_EQ(resolveOutput(dir.file("dangling.txt")).kind, OutputTarget::Kind::NewFile);
    writeOutput(dir.file("dangling.txt"), "created");
    EXPECT_TRUE(fs::is_symlink(dir.file("dangling.txt")));
    EXPECT_EQ(readBytes(dir.file("made.txt")), "created");

    fs::create_symlink(dir.file("missing/x.txt"), dir.file("nowhere.txt"));
    expectError([&] { writeOutput(dir.file("nowhere.txt"), "x"); },
                "cannot write " + dir.file("nowhere.txt") + " (link to " +
                    dir.file("missing/x.txt") + "): no such directory");
    EXPECT_TRUE(fs::is_symlink(dir.file("nowhere.txt")));
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"dangling.txt", "made.txt", "nowhere.txt"}));
}

TEST(Outputs, SymlinkLoopIsAnError) {
    OutputDir dir;
    fs::create_symlink("b", dir.file("a"));
    fs::create_symlink("a", dir.file("b"));
    expectError([&] { writeOutput(dir.file("a"), "x"); },
                "cannot write " + dir.file("a") + ": too many levels of symbolic links");
    EXPECT_TRUE(fs::is_symlink(dir.file("a")));
    EXPECT_TRUE(fs::is_symlink(dir.file("b")));
}

TEST(Outputs, FifoIsWrittenDirectly) {
    OutputDir dir;
    const std::string fifo = dir.file("stream.json");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
    EXPECT_EQ(resolveOutput(fifo).kind, OutputTarget::Kind::Special);
    const std::string bytes = payload(1 << 20);  // more than a pipe holds
    // A second open end held here (O_RDWR never blocks on a FIFO) means the
    // reader's open and writeOutput's open never wait for each other, and the
    // reader sees end of file once this end and writeOutput's are closed, even
    // if writeOutput wrongly replaced the FIFO instead of writing into it.
    const int holder = ::open(fifo.c_str(), O_RDWR);
    ASSERT_GE(holder, 0) << std::strerror(errno);
    const int readEnd = ::open(fifo.c_str(), O_RDONLY);
    ASSERT_GE(readEnd, 0) << std::strerror(errno);
    Drain drain(readEnd);
    writeOutput(fifo, bytes);
    ::close(holder);
    const std::string got = drain.take();
    EXPECT_EQ(got, bytes);
    EXPECT_TRUE(fs::is_fifo(fifo)) << "still a FIFO, not replaced by a file";
    EXPECT_EQ(dir.entries(), std::set<std::string>{"stream.json"});
}

// A device node made in the test's folder (the numbers of /dev/null, so its
// writes go nowhere): it is opened and written, never replaced.
TEST(Outputs, DeviceIsWrittenDirectly) {
    OutputDir dir;
    const std::string device = dir.file("null-device.png");
    if (::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
        GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
    const int probe = ::open(device.c_str(), O_WRONLY);
    if (probe < 0) GTEST_SKIP() << "device nodes cannot be opened here: " << std::strerror(errno);
    ::close(probe);
    writeOutput(device, payload(100000), OutputKind::Binary);
    EXPECT_TRUE(fs::is_character_file(device));
    EXPECT_EQ(dir.entries(), std::set<std::string>{"null-device.png"});
}

TEST(Outputs, DirectoryIsAnErrorAndUntouched) {
    OutputDir dir;
    fs::create_directory(dir.file("report.json"));
    writeBytes(dir.file("report.json/keep.txt"), "keep");
    fs::create_symlink("report.json", dir.file("link-to-dir.json"));
    for (const char* name : {"report.json", "link-to-dir.json"}) {
        const std::string message = expectError([&] { writeOutput(dir.file(name), "x"); },
                                                "cannot write " + dir.file(name));
        EXPECT_NE(message.find("is a directory"), std::string::npos) << message;
    }
    EXPECT_EQ(readBytes(dir.file("report.json/keep.txt")), "keep");
    EXPECT_EQ(dir.entries("report.json"), std::set<std::string>{"keep.txt"});
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"link-to-dir.json", "report.json"}));
}

// "-" is standard output for text; captured by putting a pipe on fd 1.
TEST(Outputs, DashIsStandardOutputForText) {
    const std::string bytes = payload(300000) + "\nend\n";
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    std::fflush(stdout);
    const int saved = ::dup(1);
    ASSERT_GE(saved, 0);
    ::dup2(fds[1], 1);
    ::close(fds[1]);
    Drain drain(fds[0]);
    std::printf("printed before|");  // stdio's buffer is flushed first
    std::string error;
    try {
        writeOutput("-", bytes);
    } catch (const Error& e) {
        error = e.what();
    }
    std::fflush(stdout);
    ::dup2(saved, 1);  // the pipe's last writer closes: the drain ends
    ::close(saved);
    EXPECT_EQ(error, "");
    EXPECT_EQ(drain.take(), "printed before|" + bytes);
    EXPECT_FALSE(fs::exists("-")) << "no file named \"-\"";

    expectError([] { writeOutput("-", "x", OutputKind::Binary); },
                "cannot write -: ", ExitCode::Usage);
    expectError([] { resolveOutput("-", OutputKind::Binary); },
                "cannot write -: ", ExitCode::Usage);
}

// A link to /proc/self/fd/N (what /dev/stdout is) writes into the open
// descriptor: the link stays, the bytes arrive in the pipe.
TEST(Outputs, LinkToOwnDescriptorWritesIntoIt) {
    OutputDir dir;
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    Drain drain(fds[0]);
    const std::string link = dir.file("stdout-like.json");
    fs::create_symlink("/proc/self/fd/" + std::to_string(fds[1]), link);
    const OutputTarget t = resolveOutput(link);
    EXPECT_EQ(t.kind, OutputTarget::Kind::Descriptor);
    EXPECT_EQ(t.descriptor, fds[1]);
    writeOutput(link, "one ");
    writeOutput("/dev/fd/" + std::to_string(fds[1]), "two");
    ::close(fds[1]);
    EXPECT_EQ(drain.take(), "one two");
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(dir.entries(), std::set<std::string>{"stdout-like.json"});
}

// A read-only directory: the temporary cannot be made; the old file stays.
// Root ignores permissions, so a root test drops to "nobody" in a child.
TEST(Outputs, ReadOnlyDirectoryFailsAndKeepsTheOldFile) {
    OutputDir dir;
    fs::create_directory(dir.file("ro"));
    const std::string path = dir.file("ro/out.json");
    writeBytes(path, "old contents");
    fs::permissions(path, fs::perms(0666));  // the file itself is writable
    fs::permissions(dir.file("ro"), fs::perms(0555));
    const std::string message = inChild([&] {
        if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0))
            return std::string("cannot drop root");
        return errorOf([&] { writeOutput(path, "new contents"); });
    });
    EXPECT_EQ(message.rfind("cannot write " + path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("ermission denied"), std::string::npos) << message;
    EXPECT_EQ(readBytes(path), "old contents");
    EXPECT_EQ(dir.entries("ro"), std::set<std::string>{"out.json"});
}

// A read-only file is not replaced either (as a shell's `>` would refuse),
// checked unprivileged for the same reason.
TEST(Outputs, ReadOnlyFileIsNotReplaced) {
    OutputDir dir;
    const std::string path = dir.file("locked.json");
    writeBytes(path, "locked");
    fs::permissions(path, fs::perms(0444));
    const std::string message = inChild([&] {
        if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0))
            return std::string("cannot drop root");
        return errorOf([&] { writeOutput(path, "new"); });
    });
    EXPECT_EQ(message, "cannot write " + path + ": the file is read-only");
    EXPECT_EQ(readBytes(path), "locked");
}

// A full disk, as RLIMIT_FSIZE makes it: write() fails part way (EFBIG).
TEST(Outputs, FailedWriteKeepsTheOldFileByteIdentical) {
    OutputDir dir;
    const std::string path = dir.file("sweep.json");
    const std::string old = payload(1000);
    writeBytes(path, old);
    const std::string message = inChild([&] {
        std::signal(SIGXFSZ, SIG_IGN);  // an error, not a killed process
        rlimit limit{};
        ::getrlimit(RLIMIT_FSIZE, &limit);
        limit.rlim_cur = 64 * 1024;
        if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) return std::string("setrlimit failed");
        return errorOf([&] { writeOutput(path, payload(1 << 20)); });
    });
    EXPECT_EQ(message.rfind("cannot write " + path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("too large"), std::string::npos) << message;  // EFBIG's text
    EXPECT_EQ(readBytes(path), old);
    EXPECT_EQ(dir.entries(), std::set<std::string>{"sweep.json"});
}

// A real full disk: a 64 KiB tmpfs over a folder, in a private mount
// namespace of a child process (nothing is mounted for anyone else). Skipped
// where the kernel does not let the test make one.
TEST(Outputs, FullDiskKeepsTheOldFileByteIdentical) {
    OutputDir dir;
    fs::create_directory(dir.file("small"));
    const std::string mountPoint = dir.file("small");
    const std::string report = inChild([&]() -> std::string {
        // Root may have a mount namespace of its own; anyone else (and a root
        // without CAP_SYS_ADMIN) asks for a user namespace with it.
        const uid_t uid = ::geteuid();
        const gid_t gid = ::getegid();
        if (uid != 0 || ::unshare(CLONE_NEWNS) != 0) {
            if (::unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0)
                return std::string("skip: unshare: ") + std::strerror(errno);
            writeBytes("/proc/self/setgroups", "deny");
            writeBytes("/proc/self/uid_map",
                       std::to_string(uid) + " " + std::to_string(uid) + " 1");
            writeBytes("/proc/self/gid_map",
                       std::to_string(gid) + " " + std::to_string(gid) + " 1");
        }
        if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
            return std::string("skip: private mounts: ") + std::strerror(errno);
        if (::mount("shadediff-test", mountPoint.c_str(), "tmpfs", 0, "size=64k") != 0)
            return std::string("skip: mount tmpfs: ") + std::strerror(errno);
        const std::string path = mountPoint + "/run.json";
        const std::string old = payload(5000);
        writeBytes(path, old);
        const std::string error = errorOf([&] { writeOutput(path, payload(1 << 20)); });
        std::string problems;
        if (error.rfind("cannot write " + path + ": No space left on device", 0) != 0)
            problems += "unexpected error: " + error + "; ";
        if (readBytes(path) != old) problems += "the old file changed; ";
        std::size_t entries = 0;
        for ([[maybe_unused]] const auto& e : fs::directory_iterator(mountPoint)) ++entries;
        if (entries != 1) problems += std::to_string(entries) + " entries left; ";
        // And a write that fits still works there.
        writeOutput(path, "fits");
        if (readBytes(path) != "fits") problems += "a small write failed; ";
        return problems;
    });
    if (report.rfind("skip: ", 0) == 0) GTEST_SKIP() << report;
    EXPECT_EQ(report, "");
    EXPECT_TRUE(dir.entries("small").empty()) << "the tmpfs was private to the child";
}

TEST(Outputs, MissingDirectoryAndEmptyPathAreErrors) {
    OutputDir dir;
    expectError(
        [&] { writeOutput(dir.file("none/x.json"), "x"); },
        "cannot write " + dir.file("none/x.json") + ": no such directory " + dir.file("none"));
    expectError([&] { writeOutput("", "x"); }, "cannot write : empty path");
    EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
}  // namespace shadediff
