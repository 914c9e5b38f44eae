// Starting real processes from tests: spawn with stdout captured, wait with a
// deadline, and kill by pid on the way out (also when an assertion fails).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace drhc::testing {

class Process {
 public:
  explicit Process(std::vector<std::string> argv) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    close(fds[1]);
    out_fd_ = fds[0];
    fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    Kill();
    if (out_fd_ >= 0) close(out_fd_);
  }

  // Waits up to timeout for the exit; returns the exit code, or -1 after
  // killing it on timeout.
  int Wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      Drain();
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        Drain();
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    Kill();
    return -1;
  }
  // SIGTERM, then SIGKILL after a grace period.
  void Kill() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  const std::string& output() {
    Drain();
    return out_;
  }

 private:
  void Drain() {
    char buf[4096];
    ssize_t n;
    while (out_fd_ >= 0 && (n = read(out_fd_, buf, sizeof buf)) > 0) out_.append(buf, n);
  }
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string out_;
};

// A loopback port unlikely to collide between concurrent test runs.
// Below Linux's ephemeral range (32768+), where the kernel picks ports.
inline int TestPort(int slot) { return 20000 + (getpid() % 1200) * 10 + slot; }

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A committed scenario's text with its loopback ports moved to this test's:
// 9100-9103 (clock master, plant, vision, radio) to slots 0-3, the node
// ports 9110-9115 to slots 4-9.
inline std::string WithTestPorts(std::string text) {
  for (int p = 9100; p <= 9115; ++p) {
    if (p > 9103 && p < 9110) continue;
    const std::string from = "127.0.0.1:" + std::to_string(p);
    const int slot = p <= 9103 ? p - 9100 : p - 9110 + 4;
    const std::string to = "127.0.0.1:" + std::to_string(TestPort(slot));
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
      text.replace(at, from.size(), to);
    }
  }
  return text;
}

// A CSV file with a header row, as rows of column → cell.
inline std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> names;
  std::vector<std::map<std::string, std::string>> rows;
  if (!std::getline(in, line)) return rows;
  for (std::stringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream cells(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(cells, cell, ','); ++i) {
      row[names[i]] = cell;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace drhc::testing
