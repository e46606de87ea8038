#pragma once
// Reading the drivers' JSON parameter files (nlohmann_json, a Debian
// package; the library itself does not depend on it). Every key is checked:
// an unknown key, a wrong type or a value out of range is a bdem::Error
// that names the file and the key path and says what was expected.
#include <bdem/core/error.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace driver {

using Json = nlohmann::json;

class ConfigSection {
public:
  ConfigSection(const Json& value, std::string file, std::string path)
      : value_(value), file_(std::move(file)), path_(std::move(path)) {
    if (!value_.is_object()) fail("", "an object { ... }");
  }
  ~ConfigSection() noexcept(false) {
    if (std::uncaught_exceptions() == 0) check_unknown();
  }

  bool has(const std::string& key) const { return value_.contains(key); }

  double number(const std::string& key, double fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    const Json& v = value_.at(key);
    if (!v.is_number()) fail(key, "a number");
    return v.get<double>();
  }
  long integer(const std::string& key, long fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    const Json& v = value_.at(key);
    if (!v.is_number_integer()) fail(key, "an integer");
    return v.get<long>();
  }
  bool boolean(const std::string& key, bool fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    if (!value_.at(key).is_boolean()) fail(key, "true or false");
    return value_.at(key).get<bool>();
  }
  std::string text(const std::string& key, const std::string& fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    if (!value_.at(key).is_string()) fail(key, "a string");
    return value_.at(key).get<std::string>();
  }
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    const Json& v = value_.at(key);
    if (!v.is_array()) fail(key, "an array of numbers");
    std::vector<double> out;
    for (const auto& x : v) {
      if (!x.is_number()) fail(key, "an array of numbers");
      out.push_back(x.get<double>());
    }
    return out;
  }
  ConfigSection section(const std::string& key) {
    used_.insert(key);
    static const Json empty = Json::object();
    return ConfigSection(value_.contains(key) ? value_.at(key) : empty, file_, where(key));
  }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw bdem::Error(file_ + ": key '" + where(key) + "': expected " + expected);
  }

private:
  std::string where(const std::string& key) const {
    return path_.empty() ? key : (key.empty() ? path_ : path_ + "." + key);
  }
  void check_unknown() const {
    for (auto it = value_.begin(); it != value_.end(); ++it)
      if (!used_.count(it.key()))
        throw bdem::Error(file_ + ": unknown key '" + where(it.key()) + "'");
  }

  const Json& value_;
  std::string file_, path_;
  std::set<std::string> used_;
};

inline Json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw bdem::Error(path + ": cannot be opened (no such file?)");
  try {
    return Json::parse(in, nullptr, true, true);
  } catch (const nlohmann::json::parse_error& e) {
    throw bdem::Error(path + ": not valid JSON: " + e.what());
  }
}

}  // namespace driver
