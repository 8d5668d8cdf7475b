#include "systems/simulation/logger.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "systems/framework/context.h"
#include "systems/framework/flat_system.h"
#include "systems/framework/framework_error.h"
#include "systems/framework/system.h"

namespace forcesync::systems {

Logger::Logger(double period) : period_(period) { CheckPositive("Logger: period [s]", period); }

void Logger::AddPortBase(const OutputPortBase& port, std::string name,
                         std::vector<std::string> columns) {
  if (bound_)
    throw DiagramError("Logger: cannot add " + port.FullName() +
                       " after the logger was added to a simulator; add every port first");
  const int size = port.size();
  if (!columns.empty() && static_cast<int>(columns.size()) != size)
    throw DiagramError("Logger: " + std::to_string(columns.size()) + " column names given for " +
                       port.FullName() + ", which has " + std::to_string(size) + " components");
  if (name.empty()) name = port.FullName();
  entries_.push_back({&port, -1, num_columns()});
  for (int i = 0; i < size; ++i) {
    std::string column;
    if (!columns.empty()) {
      column = columns[i];
    } else {
      const std::string component = port.model_value().ComponentName(i);
      if (size == 1 && component.empty())
        column = name;
      else if (!component.empty() && std::isdigit(static_cast<unsigned char>(component[0])))
        column = name + "[" + component + "]";
      else
        column = name + "." + (component.empty() ? std::to_string(i) : component);
    }
    for (const auto& existing : names_)
      if (existing == column)
        throw DiagramError("Logger: duplicate column name '" + column + "' (for " +
                           port.FullName() + ")");
    names_.push_back(std::move(column));
  }
}

void Logger::Bind(const Context& context) {
  bound_ = true;
  for (Entry& e : entries_) {
    e.flat_index = context.flat().FlatOutputIndex(*e.port);
    if (e.flat_index < 0)
      throw DiagramError("Logger: port " + e.port->FullName() +
                         " is not part of the simulated diagram '" + context.flat().root().name() +
                         "'");
  }
}

void Logger::Reserve(int more_rows) {
  const size_t needed = data_.size() + static_cast<size_t>(more_rows) * num_columns();
  // Geometric growth, so that many short AdvanceTo calls do not copy the log each time.
  if (needed > data_.capacity()) data_.reserve(std::max(needed, 2 * data_.capacity()));
}

int Logger::Record(const Context& context, double t) {
  const size_t begin = data_.size();
  data_.resize(begin + num_columns());
  double* row = data_.data() + begin;
  row[0] = t;
  for (const Entry& e : entries_) context.output_value(e.flat_index).Flatten(row + e.first_column);
  for (int c = 1; c < num_columns(); ++c)
    if (!std::isfinite(row[c])) return c;
  if (row_hook_) row_hook_(std::span<const double>(row, static_cast<size_t>(num_columns())));
  return -1;
}

void Logger::DropLastRow() {
  if (num_rows() > 0) data_.resize(data_.size() - num_columns());
}

const OutputPortBase& Logger::PortOfColumn(int c) const {
  const Entry* found = &entries_.front();
  for (const Entry& e : entries_)
    if (e.first_column <= c) found = &e;
  return *found->port;
}

int Logger::ColumnIndex(const std::string& name) const {
  for (int c = 0; c < num_columns(); ++c)
    if (names_[c] == name) return c;
  std::string known;
  for (const auto& n : names_) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("Logger: no column '" + name + "'; columns are: " + known);
}

std::vector<double> Logger::Column(const std::string& name) const {
  const int c = ColumnIndex(name);
  std::vector<double> out(num_rows());
  for (int r = 0; r < num_rows(); ++r) out[r] = at(r, c);
  return out;
}

void Logger::WriteCsv(std::ostream& out) const {
  for (int c = 0; c < num_columns(); ++c) out << (c ? "," : "") << names_[c];
  out << '\n';
  // Shortest representation that reads back to the same double (std::to_chars), one row at a time.
  std::string line;
  line.reserve(static_cast<size_t>(num_columns()) * 25);
  char buffer[32];
  for (int r = 0; r < num_rows(); ++r) {
    line.clear();
    for (int c = 0; c < num_columns(); ++c) {
      if (c) line += ',';
      const auto result = std::to_chars(buffer, buffer + sizeof buffer, at(r, c));
      line.append(buffer, result.ptr);
    }
    line += '\n';
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
}

void Logger::WriteCsv(const std::string& path) const {
  // A temporary of its own beside `path` ("<path>.tmp.<pid>.<n>", created exclusively), renamed
  // over it: a reader never sees half a file, and two writers never share a temporary.
  static std::atomic<unsigned long> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0)
    throw std::runtime_error("cannot write '" + path + "': the file cannot be created (" +
                             std::strerror(errno) + ")");
  ::close(fd);
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    if (file) WriteCsv(file);
    file.flush();
    if (!file) {
      file.close();
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write '" + path + "': write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string cause = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': rename failed (" + cause + ")");
  }
}

}  // namespace forcesync::systems
