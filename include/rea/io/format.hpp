// Numbers in messages, warnings and logs (data files fix their own precision in their writers).
#pragma once

#include <cstdio>
#include <string>

namespace rea::io {

/// `v` as printf's `format` writes it; "%.4g" (four significant digits) unless told.
inline std::string formatNumber(double v, const char* format = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace rea::io
