// SPDX-License-Identifier: MIT
#include "ltsg/run/report_writer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"
#include "ltsg/run/report.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawnp

namespace ltsg::run {
namespace {

namespace fs = std::filesystem;

// A script of the report: the options' directory, $LTSG_SCRIPTS_DIR, share/ltsg/scripts of the
// installed tree beside this program (bin/../share), else the source tree it was built from.
std::string ReportScript(const ReportOptions& o, const char* name) {
  if (!o.scripts_dir.empty()) return (fs::path(o.scripts_dir) / name).string();
  const char* env = std::getenv("LTSG_SCRIPTS_DIR");
  if (env != nullptr && *env != '\0') return (fs::path(env) / name).string();
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = self.parent_path() / ".." / "share" / "ltsg" / "scripts" / name;
    if (fs::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
  return (fs::path(LTSG_SCRIPTS_DIR) / name).string();
}

// The interpreter of the plots: the options', $LTSG_PYTHON, else the one found at configure time.
std::string PythonInterpreter(const ReportOptions& o) {
  if (!o.python.empty()) return o.python;
  const char* env = std::getenv("LTSG_PYTHON");
  return env != nullptr && *env != '\0' ? env : LTSG_DEFAULT_PYTHON;
}

}  // namespace

int RunSubprocess(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> vars = env;
  for (char** e = environ; *e != nullptr; ++e) vars.emplace_back(*e);  // later entries lose
  std::vector<char*> envp;
  envp.reserve(vars.size() + 1);
  for (std::string& v : vars) envp.push_back(v.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), envp.data());
  if (err != 0)
    throw std::runtime_error(fmt::format("cannot run {}: {}", argv[0], std::strerror(err)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(fmt::format("waiting for {} failed", argv[0]));
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

ReportFiles WriteReport(const std::string& given, const ReportOptions& options) {
  std::error_code ec;
  if (!fs::exists(given, ec)) throw InputError(given, "", "no such directory");
  if (!fs::is_directory(given, ec))
    throw InputError(given, "",
                     "is not a directory: a report is made of a campaign or simulate output "
                     "directory (a results.h5 is read with ltsg inspect)");
  // The report is written into the directory: it belongs to this job meanwhile (a campaign
  // still running there holds it).
  const fs::path dir = ResolveOutput(given, "DIR", OutputShape::kDirectory);
  const OutputLock lock(dir.string(), options.command);
  const ReportData report = BuildReport(dir, given, options.max_runs);
  const fs::path figures = dir / "figures";
  const fs::path data = figures / "data";
  WriteReportData(report.inputs, data.string(), options.max_rows);
  std::vector<std::string> plotted;  // the governors with trajectories to plot
  for (const auto& in : report.inputs) plotted.push_back(in.governor);
  const std::string python = PythonInterpreter(options);
  std::vector<std::string> figures_cmd = {python,
                                          ReportScript(options, "report_figures.py"),
                                          data.string(),
                                          figures.string(),
                                          report.scenario.name,
                                          fmt::format("{}", ConeHalfAngleDeg(report.scenario)),
                                          ApproachName(report.scenario)};
  if (!plotted.empty()) {
    figures_cmd.insert(figures_cmd.end(), plotted.begin(), plotted.end());
    if (RunSubprocess(figures_cmd, {"MPLBACKEND=Agg"}) != 0)
      throw std::runtime_error(fmt::format(
          "plotting failed: {} (needs {} with numpy and matplotlib, Debian python3-matplotlib; "
          "another interpreter: LTSG_PYTHON=/path/to/python3)",
          fmt::join(figures_cmd, " "), python));
  }
  io::WriteFileAtomic((dir / "report.md").string(), ReportMarkdown(report));
  // report.html: the same data and tables, interactive (scripts/report_html.py, plotly).
  io::WriteFileAtomic((data / "report.json").string(), ReportJson(report));
  const std::vector<std::string> html_cmd = {python, ReportScript(options, "report_html.py"),
                                             data.string(), (dir / "report.html").string(),
                                             fmt::format("{}", fmt::join(plotted, ","))};
  if (RunSubprocess(html_cmd) != 0)
    throw std::runtime_error(fmt::format(
        "report.html failed: {} (needs {} with plotly, Debian python3-plotly; report.md and "
        "the PNGs are written)",
        fmt::join(html_cmd, " "), python));
  return {(dir / "report.md").string(), (dir / "report.html").string(),
          report.inputs.empty() ? std::string() : figures.string()};
}

}  // namespace ltsg::run
