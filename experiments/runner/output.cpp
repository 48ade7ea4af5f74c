#include "output.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "interrupt.hpp"

namespace cmglab {

namespace {
int RunArgv(const std::vector<std::string>& argv) {
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    // Quiet child: plots report through the exit status.
    UnblockInterruptSignals();
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  RegisterChild(pid);  // stopped if cmglab is interrupted
  int status = 0;
  const int waited = ::waitpid(pid, &status, 0);
  UnregisterChild(pid);
  if (waited < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

std::string RunPlotScript(const std::filesystem::path& script,
                          const std::vector<std::string>& args) {
  const std::string py = "/usr/bin/python3";
  if (!std::filesystem::exists(py)) return "no /usr/bin/python3: figures not drawn (CSVs written)";
  if (RunArgv({py, "-c", "import matplotlib"}) != 0)
    return "matplotlib is missing (apt-get install python3-matplotlib): figures not drawn (CSVs "
           "written)";
  std::vector<std::string> argv = {py, script.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const int rc = RunArgv(argv);
  if (rc != 0)
    return "plot script " + script.filename().string() + " failed (exit " + std::to_string(rc) +
           ")";
  return "";
}

std::filesystem::path DataDir() {
  namespace fs = std::filesystem;
  auto holds = [](const fs::path& d) {
    std::error_code ec;
    return fs::is_directory(d / "experiments", ec);
  };
  if (const char* env = std::getenv("CMGLAB_DATA_DIR"); env && *env) {
    if (!holds(env))
      throw std::runtime_error(std::string("CMGLAB_DATA_DIR=") + env +
                               ": no experiments/ folder there (it names the folder that holds "
                               "experiments/, e.g. <prefix>/share/cmglab)");
    return env;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path installed = ec ? fs::path() : exe.parent_path().parent_path() / "share" / "cmglab";
  if (!installed.empty() && holds(installed)) return installed;
  if (holds(CMGLAB_SOURCE_DIR)) return CMGLAB_SOURCE_DIR;
  throw std::runtime_error(
      "no cmglab data folder (experiments/, plots, index sources): not in " +
      (installed.empty() ? std::string("<program>/../share/cmglab") : installed.string()) +
      " nor in the source tree " + std::string(CMGLAB_SOURCE_DIR) +
      "; set CMGLAB_DATA_DIR to the folder that holds experiments/");
}

}  // namespace cmglab
