// The plain-C++ example of docs/hardware_canopen.md, compiled as its own program
// (example/epos2_joint_example.cc) and run as an integrator would run it: against an EPOS2 — here
// the node emulator, behind an slcan adapter on a pseudo-terminal that the program opens by its
// URI. Also checks that the documentation shows exactly that program.

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "hardware/can/slcan_adapter_transport.h"

namespace forcesync::hardware::epos2 {
namespace {

using emulation::devices::Epos2NodeEmulator;
using emulation::devices::IdealJointPhysics;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `argv` with its stdout and stderr in `*output`; returns the exit status, or −1 if it did
/// not end within `timeout` (it is then killed).
int RunProgram(std::vector<std::string> args, std::string* output, std::chrono::seconds timeout) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], 1);
    ::dup2(pipe_fds[1], 2);
    ::close(pipe_fds[0]);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char buffer[512];
  int status = 0;
  for (;;) {
    pollfd p{pipe_fds[0], POLLIN, 0};
    if (::poll(&p, 1, 100) == 1) {
      const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
      if (n > 0) output->append(buffer, static_cast<std::size_t>(n));
    }
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ::close(pipe_fds[0]);
      return -1;
    }
  }
  ssize_t n;
  while ((n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0)
    output->append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_fds[0]);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Epos2JointExample, RunsAgainstTheEmulatedDriveOverSlcan) {
  auto adapter = can::SlcanAdapterTransport::OnNewPseudoTerminal();
  const Epos2UnitConfig units{.encoder_lines_per_revolution = 500,
                              .gear_ratio = 100,
                              .invert_direction = false,
                              .torque_constant_nm_per_a = 0.0302,
                              .gear_efficiency = 0.75};
  IdealJointPhysics physics({.time_constant_s = 0.005,
                             .inertia_kg_m2 = 0.01,
                             .torque_per_amp_nm = 0.0302 * 100 * 0.75,
                             .initial_position_rad = 0.25});
  Epos2NodeEmulator emulator(*adapter, {.node_id = 1, .units = units}, physics);
  std::jthread thread([&](std::stop_token st) { emulator.Run(st); });
  std::string output;
  const int status = RunProgram({EPOS2_JOINT_EXAMPLE_EXE, "slcan:" + adapter->slave_path()},
                                &output, std::chrono::seconds(60));
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("held at 0.2500 rad for 2 s"), std::string::npos) << output;
  EXPECT_EQ(emulator.Snapshot().state, Cia402State::kSwitchOnDisabled);
  // The program's last frame (NMT enter pre-operational) may still be on its way through the pty
  // when the program has exited: the emulator's thread takes it up within a few ms; wait for it,
  // bounded.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (emulator.Snapshot().nmt_state != canopen::NmtState::kPreOperational &&
         std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(emulator.Snapshot().nmt_state, canopen::NmtState::kPreOperational);
}

TEST(Epos2JointExample, ProgramWithoutAUriPrintsItsUsage) {
  std::string output;
  EXPECT_EQ(RunProgram({EPOS2_JOINT_EXAMPLE_EXE}, &output, std::chrono::seconds(10)), 2);
  EXPECT_NE(output.find("usage:"), std::string::npos);
}

TEST(Epos2JointExample, TheDocumentationShowsThisVeryProgram) {
  const std::string doc = ReadFile(FORCESYNC_SOURCE_DIR "/docs/hardware_canopen.md");
  const std::string program =
      ReadFile(FORCESYNC_SOURCE_DIR "/tests/hardware/epos2/example/epos2_joint_example.cc");
  ASSERT_FALSE(program.empty());
  EXPECT_NE(doc.find("```cpp\n" + program + "```\n"), std::string::npos)
      << "docs/hardware_canopen.md must quote tests/hardware/epos2/example/epos2_joint_example.cc "
         "verbatim in a ```cpp block";
}

}  // namespace
}  // namespace forcesync::hardware::epos2
