#include "RunProcess.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace citylod::test {

std::string citylodExe() { return CITYLOD_EXE; }

ProcessOptions glContextOptions(int timeoutSeconds) {
    ProcessOptions o;
    o.timeoutSeconds = timeoutSeconds;
    const char* asan = std::getenv("ASAN_OPTIONS");
    o.env["ASAN_OPTIONS"] = std::string(asan ? asan : "") + ":detect_leaks=0";
    return o;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);)
        if (!l.empty()) out.push_back(l);
    return out;
}

ProcessResult runProcess(const std::vector<std::string>& argv, const ProcessOptions& options) {
    ProcessResult r;
    int outPipe[2], errPipe[2];
    if (pipe(outPipe) != 0 || pipe(errPipe) != 0) {
        r.err = "pipe failed";
        return r;
    }
    // Build the child's environment before fork (no allocation after fork).
    std::vector<std::string> envStrings;
    for (char** e = environ; *e; ++e) {
        const std::string kv = *e;
        const std::string key = kv.substr(0, kv.find('='));
        if (!options.env.count(key)) envStrings.push_back(kv);
    }
    for (const auto& [k, v] : options.env)
        if (v) envStrings.push_back(k + "=" + *v);
    std::vector<char*> envp, args;
    for (auto& s : envStrings) envp.push_back(s.data());
    envp.push_back(nullptr);
    std::vector<std::string> argvCopy = argv;
    for (auto& s : argvCopy) args.push_back(s.data());
    args.push_back(nullptr);

    const pid_t pid = fork();
    if (pid == 0) {
        dup2(outPipe[1], 1);
        dup2(errPipe[1], 2);
        close(outPipe[0]);
        close(errPipe[0]);
        const int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, 0);
        execve(args[0], args.data(), envp.data());
        _exit(127);
    }
    close(outPipe[1]);
    close(errPipe[1]);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(options.timeoutSeconds);
    pollfd fds[2] = {{outPipe[0], POLLIN, 0}, {errPipe[0], POLLIN, 0}};
    int open = 2;
    char buf[4096];
    while (open > 0) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            kill(pid, SIGKILL);
            r.timedOut = true;
            break;
        }
        if (options.killWhen && options.killWhen()) {
            kill(pid, SIGKILL);
            r.killedByCondition = true;
            break;
        }
        const long long wait = options.killWhen ? 50 : 1000;
        if (poll(fds, 2, int(std::min<long long>(left.count(), wait))) < 0 && errno != EINTR) break;
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            const ssize_t n = read(fds[i].fd, buf, sizeof buf);
            if (n <= 0) {
                close(fds[i].fd);
                fds[i].fd = -1;
                --open;
            } else {
                (i == 0 ? r.out : r.err).append(buf, std::size_t(n));
            }
        }
    }
    for (auto& f : fds)
        if (f.fd >= 0) close(f.fd);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    return r;
}

std::string findOnPath(const std::string& name) {
    namespace fs = std::filesystem;
    const char* path = std::getenv("PATH");
    const std::string dirs = path ? path : "/usr/bin:/bin";
    for (std::size_t start = 0; start <= dirs.size();) {
        const std::size_t end = std::min(dirs.find(':', start), dirs.size());
        const std::string dir = dirs.substr(start, end - start);
        std::error_code ec;
        if (!dir.empty() && fs::exists(fs::path(dir) / name, ec)) return (fs::path(dir) / name).string();
        start = end + 1;
    }
    return {};
}

GlbValidation validateGlbFolder(const std::string& folder) {
    namespace fs = std::filesystem;
    GlbValidation v;
    // The CLI is <build>/tools/citylod/citylod; tools/run installs npm packages into <build>/npm.
    const fs::path validator = fs::path(citylodExe()).parent_path().parent_path().parent_path() / "npm" /
                               "node_modules" / "gltf-validator";
    const std::string node = findOnPath("node");
    if (node.empty()) {
        v.skipReason = "node is not on PATH: the GLB validator test needs Node.js";
        return v;
    }
    if (!fs::exists(validator)) {
        v.skipReason = "gltf-validator not installed at " + validator.string() + " (tools/run installs it)";
        return v;
    }
    const std::string script =
        "const v=require(process.argv[1]);const fs=require('fs');(async()=>{let bad=0,n=0;"
        "for(const f of fs.readdirSync(process.argv[2])){if(!f.endsWith('.glb'))continue;++n;"
        "const r=await v.validateBytes(new Uint8Array(fs.readFileSync(process.argv[2]+'/'+f)));"
        "if(r.issues.numErrors>0){++bad;console.log(f,JSON.stringify(r.issues.messages.slice(0,3)));}}"
        "console.log('validated',n,'invalid',bad);process.exit(bad?1:0);})();";
    v.result = runProcess({node, "-e", script, validator.string(), folder});
    return v;
}

} // namespace citylod::test
