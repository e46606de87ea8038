#pragma once
// Command-line options of the benchmark drivers: flags and `--name value`
// pairs, with an error that names the option for a missing or malformed
// value, and --help printing the driver's usage.
#include <bdem/core/error.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <utility>
#include <vector>

namespace bench {

class Options {
public:
  Options(int argc, char** argv, std::string usage)
      : argc_(argc), argv_(argv), usage_(std::move(usage)) {}

  // Steps to the next option; false past the last. --help (or -h) prints
  // the usage and ends the program.
  bool next() {
    if (++at_ >= argc_) return false;
    name_ = argv_[at_];
    if (name_ == "--help" || name_ == "-h") {
      std::printf("usage: %s\n", usage_.c_str());
      std::exit(0);
    }
    return true;
  }
  bool is(const char* option) const { return name_ == option; }

  // The option's value, read as text, a number or a list of numbers.
  std::string text() {
    if (at_ + 1 >= argc_) fail("expected a value");
    return argv_[++at_];
  }
  double number() { return to_number(text()); }
  long integer() {
    const double v = number();
    if (!(v >= 0) || v != double(long(v))) fail("expected a whole number >= 0");
    return long(v);
  }
  std::vector<double> numbers() {  // comma-separated
    const std::string list = text();
    std::vector<double> out;
    for (std::size_t at = 0; at <= list.size();) {
      const std::size_t comma = std::min(list.find(',', at), list.size());
      out.push_back(to_number(list.substr(at, comma - at)));
      at = comma + 1;
    }
    return out;
  }

  [[noreturn]] void unknown() const { fail("unknown option; usage: " + usage_); }
  [[noreturn]] void fail(const std::string& why) const {
    throw bdem::Error("option " + name_ + ": " + why);
  }

private:
  double to_number(const std::string& s) const {
    std::size_t end = 0;
    double v = 0;
    try {
      v = std::stod(s, &end);
    } catch (const std::exception&) {
      end = 0;
    }
    if (s.empty() || end != s.size()) fail("'" + s + "' is not a number");
    return v;
  }

  int argc_;
  char** argv_;
  std::string usage_, name_;
  int at_ = 0;
};

}  // namespace bench
