#include "pipeline/validate_class.h"

#include <fcntl.h>
#include <glob.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "pipeline/suite.h"
#include "raster/bound_program.h"
#include "src/util/files.h"
#include "src/util/json_schema.h"

extern char** environ;

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string firstLineOf(const std::string& s) {
    const std::size_t end = s.find('\n');
    return end == std::string::npos ? s : s.substr(0, end);
}

// The last non-empty line of a file (a child's log), at most 300 characters.
std::string lastLine(const std::string& path) {
    std::string text;
    try {
        text = readTextFile(path);
    } catch (const Error&) {
        return "";
    }
    std::istringstream in(text);
    std::string last;
    for (std::string line; std::getline(in, line);)
        if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
    // A progress bar's carriage returns: the text after the last one.
    const std::size_t cr = last.rfind('\r');
    if (cr != std::string::npos) last = last.substr(cr + 1);
    return last.substr(0, 300);
}

struct Child {
    pid_t pid = -1;
    bool timedOut = false;
    int status = 0;
    double seconds = 0;
};

// Runs `argv` in its own process group, its stdout and stderr into `log`,
// for at most `timeout` seconds; then kills the group.
Child runChild(const std::vector<std::string>& argv, const std::string& log, double timeout) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    Child c;
    const Clock::time_point start = Clock::now();
    const int rc = posix_spawn(&c.pid, args[0], &actions, &attributes, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (rc != 0)
        throw Error(ExitCode::RenderFailure,
                    "validate: cannot start " + argv[0] + ": " + std::strerror(rc));
    for (;;) {
        const pid_t done = waitpid(c.pid, &c.status, WNOHANG);
        if (done == c.pid) break;
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        if (elapsed > timeout) {
            c.timedOut = true;
            kill(-c.pid, SIGKILL);
            waitpid(c.pid, &c.status, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(elapsed < 1 ? 5 : 20));
    }
    c.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return c;
}

std::string formatSeconds(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", s);
    return b;
}

ClassRow runSubmission(const Submission& s, const ClassOptions& o) {
    const fs::path dir = fs::path(o.dir) / "submissions" / s.name;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec)
        throw Error(ExitCode::BadInput,
                    "validate: cannot create " + dir.string() + ": " + ec.message());
    const std::string rowFile = (dir / "row.json").string();
    const std::string log = (dir / "log.txt").string();
    fs::remove(rowFile, ec);
    const Child c = runChild(o.command(s, rowFile, dir.string()), log, o.timeoutSeconds);
    ClassRow row;
    row.submission = s.name;
    if (c.timedOut) {
        row.verdict = SubmissionVerdict::Timeout;
        row.error = "did not finish in " + formatSeconds(o.timeoutSeconds) +
                    " s (an endless loop in the shader?); stopped";
    } else if (fileExists(rowFile)) {
        row = parseClassRow(rowFile, readTextFile(rowFile));
        row.submission = s.name;
    } else {
        row.verdict = SubmissionVerdict::Error;
        const std::string last = lastLine(log);
        if (WIFSIGNALED(c.status))
            row.error = std::string("the validation process was killed by signal ") +
                        std::to_string(WTERMSIG(c.status)) + " (" + strsignal(WTERMSIG(c.status)) +
                        ")" + (last.empty() ? "" : ": " + last);
        else
            row.error = "the validation process exited with " +
                        std::to_string(WIFEXITED(c.status) ? WEXITSTATUS(c.status) : -1) +
                        " and no result" + (last.empty() ? "" : ": " + last);
    }
    row.seconds = c.seconds;
    if (fileExists((dir / "report.html").string()))
        row.report = (fs::path("submissions") / s.name / "report.html").string();
    return row;
}

}  // namespace

const char* toString(SubmissionVerdict v) {
    switch (v) {
        case SubmissionVerdict::Pass:
            return "pass";
        case SubmissionVerdict::Fail:
            return "fail";
        case SubmissionVerdict::CompileError:
            return "compile-error";
        case SubmissionVerdict::LinkError:
            return "link-error";
        case SubmissionVerdict::Timeout:
            return "timeout";
        case SubmissionVerdict::Error:
            return "error";
    }
    return "error";
}

ClassRow classRowOf(const std::string& submission, const ValidateResult& r) {
    ClassRow row;
    row.submission = submission;
    row.verdict = r.pass ? SubmissionVerdict::Pass : SubmissionVerdict::Fail;
    for (const FindingEvidence& f : r.findings) row.findings.push_back(toString(f.finding));
    for (const ProbeResult& p : r.probes)
        if (!p.pass) row.failingProbes.push_back(p.name);
    return row;
}

ClassRow classRowOfError(const std::string& submission, const std::exception& e) {
    ClassRow row;
    row.submission = submission;
    row.verdict = SubmissionVerdict::Error;
    if (const auto* p = dynamic_cast<const raster::ProgramError*>(&e)) {
        if (p->fault() == raster::ProgramFault::Compile)
            row.verdict = SubmissionVerdict::CompileError;
        if (p->fault() == raster::ProgramFault::Link) row.verdict = SubmissionVerdict::LinkError;
    }
    row.error = firstLineOf(e.what());
    return row;
}

std::string classRowJson(const ClassRow& row) {
    const json j = {{"submission", row.submission}, {"verdict", toString(row.verdict)},
                    {"findings", row.findings},     {"failing_probes", row.failingProbes},
                    {"error", row.error},           {"report", row.report},
                    {"seconds", row.seconds}};
    return j.dump(2) + "\n";
}

ClassRow parseClassRow(const std::string& path, const std::string& text) {
    const json j = parseJsonText(path, text, "a class row");
    ClassRow row;
    try {
        row.submission = j.at("submission").get<std::string>();
        const std::string verdict = j.at("verdict").get<std::string>();
        bool known = false;
        for (SubmissionVerdict v :
             {SubmissionVerdict::Pass, SubmissionVerdict::Fail, SubmissionVerdict::CompileError,
              SubmissionVerdict::LinkError, SubmissionVerdict::Timeout, SubmissionVerdict::Error})
            if (verdict == toString(v)) row.verdict = v, known = true;
        if (!known) throw Error(ExitCode::BadInput, {path, 0, 0}, "unknown verdict " + verdict);
        row.findings = j.at("findings").get<std::vector<std::string>>();
        row.failingProbes = j.at("failing_probes").get<std::vector<std::string>>();
        row.error = j.at("error").get<std::string>();
        row.report = j.value("report", std::string());
        row.seconds = j.value("seconds", 0.0);
    } catch (const json::exception& e) {
        throw Error(ExitCode::BadInput, {path, 0, 0}, std::string("not a class row: ") + e.what());
    }
    return row;
}

std::vector<Submission> findSubmissions(const std::string& pattern) {
    glob_t g{};
    const int rc = glob(pattern.c_str(), GLOB_MARK, nullptr, &g);
    std::vector<Submission> out;
    if (rc == 0)
        for (std::size_t i = 0; i < g.gl_pathc; ++i) {
            std::string path = g.gl_pathv[i];
            if (path.empty() || path.back() != '/') continue;  // GLOB_MARK: folders end in '/'
            path.pop_back();
            out.push_back({fs::path(path).filename().string(), path});
        }
    globfree(&g);
    if (out.empty())
        throw Error(ExitCode::Usage, "validate: --submissions '" + pattern +
                                         "' names no folder (quote the pattern "
                                         "so that shadediff expands it)");
    std::sort(out.begin(), out.end(),
              [](const Submission& a, const Submission& b) { return a.name < b.name; });
    for (std::size_t i = 1; i < out.size(); ++i)
        if (out[i].name == out[i - 1].name)
            throw Error(ExitCode::BadInput, "validate: two submissions are named " + out[i].name +
                                                ": " + out[i - 1].dir + " and " + out[i].dir);
    return out;
}

bool ClassResult::pass() const {
    return std::all_of(rows.begin(), rows.end(),
                       [](const ClassRow& r) { return r.verdict == SubmissionVerdict::Pass; });
}

ClassResult validateClass(const std::vector<Submission>& submissions, const ClassOptions& o) {
    const Clock::time_point start = Clock::now();
    ClassResult result;
    result.shardIndex = o.shardIndex;
    result.shardCount = o.shardCount;
    std::vector<Submission> mine;
    for (const Submission& s : submissions) {
        result.submissions.push_back(s.name);
        if (shardOf(s.name, o.shardCount) == o.shardIndex) mine.push_back(s);
    }
    std::error_code ec;
    fs::create_directories(o.dir, ec);
    if (ec || !fs::is_directory(o.dir))
        throw Error(ExitCode::BadInput,
                    "validate: cannot create the output folder " + o.dir + ": " + ec.message());
    result.rows.resize(mine.size());
    std::atomic<std::size_t> next{0};
    std::size_t done = 0;
    std::mutex progressMutex;
    auto worker = [&] {
        for (std::size_t i = next++; i < mine.size(); i = next++) {
            ClassRow row;
            try {
                row = runSubmission(mine[i], o);
            } catch (const std::exception& e) {
                row = classRowOfError(mine[i].name, e);
            }
            result.rows[i] = std::move(row);
            std::lock_guard<std::mutex> lock(progressMutex);
            ++done;
            if (o.progress) o.progress(done, mine.size());
        }
    };
    const int jobs = std::max(1, std::min(o.jobs, int(std::max<std::size_t>(1, mine.size()))));
    std::vector<std::thread> workers;
    for (int j = 1; j < jobs; ++j) workers.emplace_back(worker);
    worker();
    for (std::thread& w : workers) w.join();
    result.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
}

ClassResult mergeClasses(const std::vector<ClassResult>& shards) {
    ClassResult out;
    if (shards.empty()) throw Error(ExitCode::Usage, "validate merge: no shards");
    out.submissions = shards.front().submissions;
    out.shardCount = 1;
    std::map<std::string, int> shardOfRow;
    for (std::size_t i = 0; i < shards.size(); ++i) {
        if (shards[i].submissions != out.submissions)
            throw Error(ExitCode::BadInput,
                        "validate merge: shard " + std::to_string(i + 1) +
                            " is of another class (its submissions differ from the first's)");
        out.wallSeconds = std::max(out.wallSeconds, shards[i].wallSeconds);
        for (const ClassRow& r : shards[i].rows) {
            const auto [at, fresh] = shardOfRow.emplace(r.submission, int(i));
            if (!fresh)
                throw Error(ExitCode::BadInput, "validate merge: submission " + r.submission +
                                                    " is in two shards (" +
                                                    std::to_string(at->second + 1) + " and " +
                                                    std::to_string(i + 1) + " of the folders)");
            out.rows.push_back(r);
        }
    }
    std::vector<std::string> missing;
    for (const std::string& s : out.submissions)
        if (!shardOfRow.count(s)) missing.push_back(s);
    if (!missing.empty()) {
        std::string names;
        for (const std::string& m : missing) names += (names.empty() ? "" : ", ") + m;
        throw Error(ExitCode::BadInput, "validate merge: " + std::to_string(missing.size()) +
                                            " submissions are in no shard: " + names +
                                            " (a shard missing?)");
    }
    std::sort(out.rows.begin(), out.rows.end(),
              [](const ClassRow& a, const ClassRow& b) { return a.submission < b.submission; });
    return out;
}

}  // namespace shadediff::pipeline
