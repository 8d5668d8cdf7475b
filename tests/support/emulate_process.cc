#include "tests/support/emulate_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

extern char** environ;

namespace forcesync::test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string ReadWholeFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json ReadJsonFile(const fs::path& path) {
  try {
    return nlohmann::json::parse(ReadWholeFile(path));
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << path << ": " << e.what();
    return nlohmann::json::object();
  }
}

ArgumentVector::ArgumentVector(const std::string& binary, const std::vector<std::string>& args)
    : strings_{binary} {
  strings_.insert(strings_.end(), args.begin(), args.end());
  for (std::string& a : strings_) pointers_.push_back(a.data());
  pointers_.push_back(nullptr);
}

ProcessOutcome RunToEnd(const std::string& binary, const std::vector<std::string>& args,
                        const fs::path& dir) {
  ArgumentVector argv(binary, args);
  const std::string out_file = (dir / "stdout").string(), err_file = (dir / "stderr").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ProcessOutcome o;
  if (posix_spawn(&pid, argv.data()[0], &actions, nullptr, argv.data(), environ) == 0) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    o.status = WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
  }
  posix_spawn_file_actions_destroy(&actions);
  o.out = ReadWholeFile(out_file);
  o.err = ReadWholeFile(err_file);
  return o;
}

ForcesyncProcess::ForcesyncProcess(const std::string& binary, const std::string& subcommand,
                                   std::vector<std::string> args, const fs::path& stderr_file)
    : err_(stderr_file) {
  args.insert(args.begin(), subcommand);
  ArgumentVector argv(binary, args);
  int out[2];
  EXPECT_EQ(::pipe2(out, O_CLOEXEC), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  const std::string err = err_.string();
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  EXPECT_EQ(posix_spawn(&pid_, argv.data()[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  stdout_ = out[0];
}

ForcesyncProcess::~ForcesyncProcess() {
  if (pid_ > 0 && status_ < 0) {
    ::kill(pid_, SIGKILL);
    int s = 0;
    ::waitpid(pid_, &s, 0);
  }
  if (stdout_ >= 0) ::close(stdout_);
}

void ForcesyncProcess::Signal(int signal) const {
  if (status_ < 0) ::kill(pid_, signal);
}

int ForcesyncProcess::Stop(int signal) {
  Signal(signal);
  return Wait(std::chrono::seconds(15));
}

int ForcesyncProcess::Wait(std::chrono::seconds timeout) {
  if (status_ >= 0) return status_;
  const Clock::time_point until = Clock::now() + timeout;
  int s = 0;
  while (::waitpid(pid_, &s, WNOHANG) == 0) {
    if (Clock::now() > until) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &s, 0);
      ADD_FAILURE() << "the forcesync process did not end in time";
      status_ = 1000;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  status_ = WIFEXITED(s) ? WEXITSTATUS(s) : 1000 + WTERMSIG(s);
  return status_;
}

std::string ForcesyncProcess::Stderr() const { return ReadWholeFile(err_); }

EmulateProcess::EmulateProcess(const std::string& binary, const fs::path& dir,
                               std::vector<std::string> args)
    : ForcesyncProcess(binary, "emulate", std::move(args), dir / "stderr"),
      log_(dir / "emulate.jsonl") {}

bool EmulateProcess::WaitReady() {
  const Clock::time_point until = Clock::now() + std::chrono::seconds(20);
  std::string text;
  while (Clock::now() < until) {
    pollfd p{stdout_fd(), POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    char buffer[512];
    const ssize_t n = ::read(stdout_fd(), buffer, sizeof buffer);
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.find("ready\n") != std::string::npos) break;
  }
  stdout_text_ = text;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    auto value = [&](const char* key) -> std::optional<std::string> {
      const std::string k = std::string(key) + ": ";
      if (line.rfind(k, 0) == 0) return line.substr(k.size());
      return std::nullopt;
    };
    if (auto v = value("slcan")) slcan_ = *v;
    if (auto v = value("cannelloni")) cannelloni_ = *v;
    if (auto v = value("netft")) netft_ = *v;
    if (line == "ready") return true;
  }
  return false;
}

std::vector<nlohmann::json> EmulateProcess::Log() const {
  std::vector<nlohmann::json> lines;
  std::istringstream in(ReadWholeFile(log_));
  for (std::string line; std::getline(in, line);) {
    try {
      lines.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception&) {
      ADD_FAILURE() << "not a JSON line: " << line;
    }
  }
  return lines;
}

std::vector<nlohmann::json> EmulateProcess::Log(const std::string& src,
                                                const std::string& kind) const {
  std::vector<nlohmann::json> out;
  for (const nlohmann::json& l : Log())
    if (l.value("src", "") == src && l.value("kind", "") == kind) out.push_back(l);
  return out;
}

std::uint16_t EmulateProcess::netft_port() const {
  return static_cast<std::uint16_t>(std::stoi(netft_.substr(netft_.rfind(':') + 1)));
}

}  // namespace forcesync::test
