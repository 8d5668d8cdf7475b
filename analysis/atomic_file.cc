#include "analysis/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace forcesync::analysis {
namespace {

std::atomic<unsigned long> g_counter{0};

[[noreturn]] void Fail(std::string_view what, const std::filesystem::path& path,
                       const std::string& cause) {
  throw std::runtime_error(std::string(what) + ": cannot write '" + path.string() + "': " + cause);
}

// Opens a new temporary file beside `path`; returns its descriptor and name.
int OpenTemporary(const std::filesystem::path& path, std::string_view what,
                  std::filesystem::path* name) {
  if (path.empty()) Fail(what, path, "empty path");
  if (!path.has_filename()) Fail(what, path, "the path names a directory, not a file");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    Fail(what, path, "the path is an existing directory");
  for (int attempt = 0; attempt < 100; ++attempt) {
    *name = path;
    *name += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_counter++);
    const int fd = ::open(name->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) Fail(what, path, std::strerror(errno));
  }
  Fail(what, path, "could not create a unique temporary file beside it");
}

}  // namespace

void AtomicFile::Write(const std::filesystem::path& path, std::string_view content,
                       std::string_view what) {
  std::filesystem::path temporary;
  const int fd = OpenTemporary(path, what, &temporary);
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string cause = n < 0 ? std::strerror(errno) : "short write";
      ::close(fd);
      ::unlink(temporary.c_str());
      Fail(what, path, cause);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    const std::string cause = std::strerror(errno);
    ::unlink(temporary.c_str());
    Fail(what, path, cause);
  }
  Commit(temporary, path, what);
}

std::filesystem::path AtomicFile::CreateTemporaryBeside(const std::filesystem::path& path,
                                                        std::string_view what) {
  std::filesystem::path temporary;
  ::close(OpenTemporary(path, what, &temporary));
  return temporary;
}

void AtomicFile::Commit(const std::filesystem::path& temporary, const std::filesystem::path& path,
                        std::string_view what) {
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string cause = std::strerror(errno);
    ::unlink(temporary.c_str());
    Fail(what, path, cause);
  }
}

void AtomicFile::WriteAll(
    const std::vector<std::filesystem::path>& paths,
    const std::function<void(const std::vector<std::filesystem::path>& temporaries)>& write,
    std::string_view what) {
  std::vector<std::filesystem::path> temporaries;
  temporaries.reserve(paths.size());
  try {
    for (const std::filesystem::path& p : paths)
      temporaries.push_back(CreateTemporaryBeside(p, what));
    write(temporaries);
  } catch (...) {
    std::error_code ec;
    for (const std::filesystem::path& t : temporaries) std::filesystem::remove(t, ec);
    throw;
  }
  for (size_t i = 0; i < paths.size(); ++i) Commit(temporaries[i], paths[i], what);
}

}  // namespace forcesync::analysis
