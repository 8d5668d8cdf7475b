#include "study/report_text.h"

#include <cmath>

#include "study/run_output.h"

namespace forcesync::study {

std::string ReportNumber(double v, const char* format) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Printf(format, v);
}

std::string ReportList(const std::vector<double>& values, const char* format) {
  std::string s;
  for (double x : values) s += (s.empty() ? "" : ", ") + ReportNumber(x, format);
  return s.empty() ? "—" : s;
}

}  // namespace forcesync::study
