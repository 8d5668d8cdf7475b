#include "tests/support/no_sockets.h"

#include <fcntl.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstddef>

namespace forcesync::test {

namespace {

#if defined(__x86_64__)
constexpr unsigned kArch = AUDIT_ARCH_X86_64;
#elif defined(__aarch64__)
constexpr unsigned kArch = AUDIT_ARCH_AARCH64;
#else
#error "tests/support/no_sockets.cc: add this architecture's AUDIT_ARCH"
#endif

// In the child: socket(2) kills the process (SIGSYS); every other system call is allowed. A
// system call of another architecture (which this filter cannot read) kills it too.
void ForbidSockets() {
  sock_filter filter[] = {
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, kArch, 1, 0),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_socket, 0, 1),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
  };
  sock_fprog program{static_cast<unsigned short>(sizeof filter / sizeof filter[0]), filter};
  if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 ||
      ::prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &program) != 0)
    ::_exit(126);  // the filter could not be installed: the test cannot assert anything
}

int StatusOf(pid_t pid) {
  if (pid < 0) return -1;
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

}  // namespace

int RunWithoutSockets(const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ForbidSockets();
    ::_exit(body());
  }
  return StatusOf(pid);
}

ProcessOutcome RunToEndWithoutSockets(const std::string& binary,
                                      const std::vector<std::string>& args,
                                      const std::filesystem::path& dir) {
  ArgumentVector argv(binary, args);
  const std::string out_file = (dir / "stdout").string(), err_file = (dir / "stderr").string();
  ProcessOutcome o;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || ::dup2(out, STDOUT_FILENO) < 0 || ::dup2(err, STDERR_FILENO) < 0)
      ::_exit(127);
    ForbidSockets();
    ::execv(argv.data()[0], argv.data());
    ::_exit(127);
  }
  o.status = StatusOf(pid);
  o.out = ReadWholeFile(out_file);
  o.err = ReadWholeFile(err_file);
  return o;
}

}  // namespace forcesync::test
