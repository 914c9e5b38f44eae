// Small helpers for the executables' command lines: every error names the
// flag and the bad value.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace drhc::cli {

inline double Number(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw std::invalid_argument(flag + " needs a number, got '" + text + "'");
  }
  return v;
}

inline double Positive(const std::string& flag, const std::string& text) {
  const double v = Number(flag, text);
  if (!(v > 0)) throw std::invalid_argument(flag + " must be > 0, got '" + text + "'");
  return v;
}

// Walks argv; Value() takes the next argument or throws naming the flag.
class Args {
 public:
  Args(int argc, char** argv) : argc_(argc), argv_(argv) {}
  bool Next() { return ++i_ < argc_; }
  std::string flag() const { return argv_[i_]; }
  std::string Value() {
    if (i_ + 1 >= argc_) throw std::invalid_argument(flag() + " needs a value");
    return argv_[++i_];
  }

 private:
  int argc_;
  char** argv_;
  int i_ = 0;
};

}  // namespace drhc::cli
