#pragma once
// The stripes binary as a user runs it: exit status and everything it printed (stdout and stderr).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace stripes::test {

struct Out {
  int rc;
  std::string text;
};

// The whole text of a file (a log a command wrote); empty when there is none.
inline std::string slurp(const std::filesystem::path& p) {
  std::string s;
  std::FILE* f = std::fopen(p.c_str(), "r");
  if (!f) return s;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

// Runs `stripes args...` as a child with stdout and stderr into `log`; returns its pid (not waited for).
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(log.c_str(), "w", stdout);
    (void)f;
    ::dup2(::fileno(stdout), 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(STRIPES_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(STRIPES_BINARY, argv.data());
    std::_Exit(127);
  }
  return pid;
}

// Its exit status, or 128 + the signal that ended it (as a shell reports it).
inline int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline Out run(const std::string& args) {
  const std::string cmd = std::string(STRIPES_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) text += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// A scratch folder per test process.
inline std::string tmpdir() {
  auto d = std::filesystem::temp_directory_path() / ("stripes_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

inline int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// A refusal as the user sees it: exit status rc, one line holding every string of must_contain (no
// PETSc traceback), and no output file left behind.
inline void expect_refusal(const std::string& args, int rc, const std::vector<std::string>& must_contain) {
  const std::string out = tmpdir() + "/should_not_exist.h5";
  std::filesystem::remove(out);
  const Out o = run(args + " -output " + out);
  EXPECT_EQ(o.rc, rc) << o.text;
  EXPECT_EQ(count_lines(o.text), 1) << o.text;
  EXPECT_EQ(o.text.find("PETSC"), std::string::npos) << o.text;
  for (const auto& s : must_contain) EXPECT_NE(o.text.find(s), std::string::npos) << "missing '" << s << "' in: " << o.text;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(tmpdir()))  // temporary or lock files
    EXPECT_EQ(e.path().filename().string().find("should_not_exist.h5"), std::string::npos) << e.path();
}

}  // namespace stripes::test
