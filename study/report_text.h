#pragma once

#include <string>
#include <vector>

namespace forcesync::study {

/// A figure of a report or a progress line: `format` (printf) for a finite value, "NaN", "inf" or
/// "-inf" otherwise.
std::string ReportNumber(double v, const char* format = "%.4g");
/// The values as ReportNumber gives them, comma-separated; "—" for none.
std::string ReportList(const std::vector<double>& values, const char* format = "%.3f");

}  // namespace forcesync::study
