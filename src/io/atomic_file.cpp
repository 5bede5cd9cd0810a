#include "rea/io/atomic_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>

namespace rea::io {

AtomicFile::AtomicFile(const std::string& path) : path_(path), temp_(path + ".tmp") {
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) {
    throw InputError(path_ + ": cannot open " + temp_ + " for writing: " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::discard() noexcept {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  if (committed_ || !file_) throw InputError(path_ + ": AtomicFile committed twice");
  const bool written = std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!written || !closed) {
    discard();
    throw InputError(path_ + ": write error (nothing written)");
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    discard();
    throw InputError(path_ + ": cannot rename " + temp_ + " into place: " + reason);
  }
  committed_ = true;
}

void writeCsv(const std::string& path, const std::vector<std::string>& header, const Eigen::MatrixXd& matrix,
              int digits) {
  const std::string what = "writeCsv(" + path + "): ";
  if (digits < 1 || digits > 17) throw InputError(what + "digits must be in 1..17");
  if (static_cast<Eigen::Index>(header.size()) != matrix.cols()) {
    throw InputError(what + std::to_string(header.size()) + " labels for " + std::to_string(matrix.cols()) +
                     " columns");
  }
  for (const auto& label : header) {
    if (label.find_first_of(",\r\n") != std::string::npos)
      throw InputError(what + "label '" + label + "' contains a comma or a line break");
  }
  if (matrix.array().isInf().any()) throw InputError(what + "matrix holds infinite values");
  AtomicFile file(path);
  std::FILE* out = file.stream();
  for (std::size_t c = 0; c < header.size(); ++c) std::fprintf(out, "%s%s", c ? "," : "", header[c].c_str());
  std::fprintf(out, "\n");
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    for (Eigen::Index c = 0; c < matrix.cols(); ++c) {
      const double v = matrix(r, c);
      if (std::isnan(v))
        std::fprintf(out, "%snan", c ? "," : "");
      else
        std::fprintf(out, "%s%.*g", c ? "," : "", digits, v);
    }
    std::fprintf(out, "\n");
  }
  file.commit();
}

}  // namespace rea::io
