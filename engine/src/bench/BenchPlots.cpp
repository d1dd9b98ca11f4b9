// Benchmark plots (contract in citylod/engine/bench/BenchReport.h): data files and gnuplot scripts under
// <dir>/plots, rendered with gnuplot's pngcairo terminal (Debian gnuplot-nox). Frame time along the path
// with and without LoD is seed 002's Fig. 20; triangles per frame and FPS/SSIM against tau complete it.

#include "citylod/engine/bench/BenchReport.h"

#include "citylod/core/FileIo.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

extern char** environ;

namespace citylod::bench {

namespace {
namespace fs = std::filesystem;

// A gnuplot single-quoted string: only the quote itself needs escaping (doubled).
std::string quoted(const std::string& s) {
    std::string o = "'";
    for (char c : s) o += c == '\'' ? std::string("''") : std::string(1, c);
    return o + "'";
}

Result<void> runGnuplot(const fs::path& script, const fs::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string logPath = log.string();
    posix_spawn_file_actions_addopen(&actions, 1, logPath.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::string prog = "gnuplot", arg = script.string();
    char* argv[] = {prog.data(), arg.data(), nullptr};
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) return makeError(ErrorCode::NotFound, "gnuplot not found on PATH (cannot draw " + script.string() + ")");
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) return makeError(ErrorCode::Io, "gnuplot: waitpid failed");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return makeError(ErrorCode::Io, "gnuplot failed on " + script.string() + " (see " + logPath + ")");
    return {};
}

std::string num(double v) {
    if (!std::isfinite(v)) return "NaN";
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

const char* kColors[] = {"#000000", "#7f7f7f", "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

// One column per run along the path; `value` picks what to plot.
template <class F> std::string pathTable(const BenchReport& r, F value) {
    std::size_t n = 0;
    for (const RunResult& run : r.runs) n = std::max(n, run.frames.size());
    std::ostringstream o;
    o << "# path_time_s";
    for (const RunResult& run : r.runs) o << ' ' << run.config.name;
    o << '\n';
    for (std::size_t i = 0; i < n; ++i) {
        double t = NAN;
        for (const RunResult& run : r.runs)
            if (i < run.frames.size()) t = run.frames[i].pathTime;
        o << num(t);
        for (const RunResult& run : r.runs) o << ' ' << (i < run.frames.size() ? num(value(run.frames[i])) : "NaN");
        o << '\n';
    }
    return o.str();
}

std::string header(const fs::path& png, const std::string& title) {
    return "set terminal pngcairo size 1000,520 enhanced font 'sans,10'\nset output " + quoted(png.string()) +
           "\nset title " + quoted(title) + "\nset grid\nset key outside right top\nset datafile missing 'NaN'\n";
}

std::string linesPerRun(const BenchReport& r, const fs::path& dat) {
    std::string s = "plot ";
    for (std::size_t i = 0; i < r.runs.size(); ++i) {
        if (i) s += ", ";
        s += quoted(dat.string()) + " using 1:" + std::to_string(i + 2) + " with lines lw 1.5 lc rgb '" +
             kColors[i % std::size(kColors)] + "' title " + quoted(r.runs[i].config.name);
    }
    return s + "\n";
}
} // namespace

Result<std::vector<ReportImage>> writePlots(const BenchReport& r, const fs::path& dir) {
    const fs::path plots = fs::absolute(dir / "plots");
    std::error_code ec;
    fs::create_directories(plots, ec);
    if (ec) return makeError(ErrorCode::Io, plots.string() + ": cannot create folder: " + ec.message());
    const fs::path log = plots / "gnuplot.log";
    fs::remove(log, ec);

    struct Plot {
        std::string name, caption, script;
    };
    std::vector<Plot> todo;
    const fs::path ftDat = plots / "frametime.dat", triDat = plots / "triangles.dat", tauDat = plots / "tau.dat";
    if (auto w = writeFileAtomic(ftDat, pathTable(r, [](const FrameRecord& f) { return f.wallMs; })); !w) return w.error();
    if (auto w = writeFileAtomic(triDat, pathTable(r, [](const FrameRecord& f) { return double(f.triangles); })); !w)
        return w.error();
    {
        const fs::path png = plots / "frametime.png";
        todo.push_back({"frametime.png", "Frame time along the camera path, with and without LoD (log scale)",
                        header(fs::path(png.string() + ".tmp"), "Frame time along the path") +
                            "set logscale y\nset xlabel 'path time (s)'\nset ylabel 'frame time (ms, until glFinish)'\n" +
                            linesPerRun(r, ftDat)});
    }
    {
        const fs::path png = plots / "triangles.png";
        todo.push_back({"triangles.png", "Triangles drawn per frame along the camera path (log scale)",
                        header(fs::path(png.string() + ".tmp"), "Triangles per frame") +
                            "set logscale y\nset xlabel 'path time (s)'\nset ylabel 'triangles drawn'\n" + linesPerRun(r, triDat)});
    }
    // FPS and SSIM against tau (LoD runs only); baselines as horizontal lines.
    std::ostringstream tau;
    tau << "# tau median_fps mean_ssim\n";
    int lodRuns = 0;
    std::vector<std::pair<std::string, double>> baselines;
    for (std::size_t i = 0; i < r.runs.size(); ++i) {
        const RunSummary s = summarizeRun(r, i);
        if (r.runs[i].config.kind == RunKind::Lod) {
            tau << num(r.runs[i].config.tau) << ' ' << num(s.medianFps) << ' ' << (s.meanSsim ? num(*s.meanSsim) : "NaN") << '\n';
            ++lodRuns;
        } else {
            baselines.emplace_back(r.runs[i].config.name, s.medianFps);
        }
    }
    if (lodRuns > 0) {
        if (auto w = writeFileAtomic(tauDat, tau.str()); !w) return w.error();
        const fs::path png = plots / "tau.png";
        std::string s = header(fs::path(png.string() + ".tmp"), "Median FPS and SSIM against the pixel threshold tau") +
                        "set logscale x\nset xlabel 'tau (pixels)'\nset ylabel 'median FPS'\nset y2label 'mean SSIM vs full detail'\n"
                        "set y2range [0:1]\nset y2tics\nset ytics nomirror\nset yrange [0:*]\n";
        std::string plot = "plot " + quoted(tauDat.string()) + " using 1:2 with linespoints lw 2 pt 7 lc rgb '#d62728' title 'median FPS', " +
                           quoted(tauDat.string()) + " using 1:3 axes x1y2 with linespoints lw 2 pt 5 lc rgb '#1f77b4' title 'mean SSIM'";
        for (std::size_t b = 0; b < baselines.size(); ++b)
            plot += ", " + num(baselines[b].second) + " with lines dt 2 lc rgb '" + kColors[b % std::size(kColors)] +
                    "' title " + quoted(baselines[b].first + " FPS");
        todo.push_back({"tau.png", "Median FPS and mean SSIM against tau (dashed: baselines' FPS)", s + plot + "\n"});
    }

    std::vector<ReportImage> made;
    for (const Plot& p : todo) {
        const fs::path script = plots / (fs::path(p.name).stem().string() + ".gp");
        if (auto w = writeFileAtomic(script, p.script); !w) return w.error();
        if (auto g = runGnuplot(script, log); !g) return g.error();
        const fs::path png = plots / p.name;
        fs::rename(fs::path(png.string() + ".tmp"), png, ec);
        if (ec) return makeError(ErrorCode::Io, png.string() + ": cannot rename the plot into place: " + ec.message());
        made.push_back({"plots/" + p.name, p.caption});
    }
    return made;
}

} // namespace citylod::bench
