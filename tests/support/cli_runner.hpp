// Runs the continuum-plan binary for CLI tests: exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace continuum_test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Runs `continuum-plan ARGS` through the shell (ARGS is shell text).
inline CliResult runCli(const std::string& args) {
  char out_name[] = "/tmp/continuum_cli_out_XXXXXX";
  char err_name[] = "/tmp/continuum_cli_err_XXXXXX";
  close(mkstemp(out_name));
  close(mkstemp(err_name));
  const std::string command = std::string(CONTINUUM_CLI_PATH) + " " + args + " >" + out_name +
                              " 2>" + err_name + " </dev/null";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readAll(out_name);
  r.err = readAll(err_name);
  std::remove(out_name);
  std::remove(err_name);
  return r;
}

}  // namespace continuum_test
