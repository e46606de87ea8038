#pragma once
// Reading JSON parameter files, key by key. Needs nlohmann-json (link
// nlohmann_json::nlohmann_json): only the headers named *json* do; the
// rest of the library does not depend on it. Every key is checked:
// an unknown key, a key given twice, a wrong type or a value out of range is
// a bdem::Error that names the file and the key path and says what was
// expected; a syntax error names the file, line and column.
#include <bdem/core/error.hpp>
#include <bdem/core/range.hpp>

#include <nlohmann/json.hpp>

#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace bdem::config {

using Json = nlohmann::json;

// Intervals of accepted values (core/range.hpp), also as config::Range.
using bdem::closed;
using bdem::half_open;
using bdem::non_negative;
using bdem::positive;
using bdem::Range;

class Section {
public:
  Section(const Json& value, std::string file, std::string path)
      : value_(value), file_(std::move(file)), path_(std::move(path)) {
    if (!value_.is_object()) fail("", "an object { ... }, found " + type_name(value_));
  }
  ~Section() noexcept(false) {
    if (std::uncaught_exceptions() == 0) check_unknown();
  }

  bool has(const std::string& key) const { return value_.contains(key); }

  double number(const std::string& key, double fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    const Json& v = value_.at(key);
    if (!v.is_number()) fail(key, "a number, found " + type_name(v));
    return v.get<double>();
  }
  // A number that must lie in `range` (when given; the fallback is trusted).
  double number(const std::string& key, double fallback, const Range& range) {
    const double v = number(key, fallback);
    if (value_.contains(key) && !range.contains(v)) fail_value(key, v, "a number in " + range.text());
    return v;
  }
  long integer(const std::string& key, long fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    const Json& v = value_.at(key);
    if (!v.is_number_integer()) fail(key, "an integer, found " + type_name(v));
    if (v.is_number_unsigned() && v.get<unsigned long long>() > (unsigned long long)LONG_MAX)
      fail(key, "an integer <= " + std::to_string(LONG_MAX));
    return v.get<long>();
  }
  // An integer in [lo, hi] (when given).
  long integer(const std::string& key, long fallback, long lo, long hi) {
    const long v = integer(key, fallback);
    if (value_.contains(key) && (v < lo || v > hi))
      fail_value(key, double(v),
                 "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool boolean(const std::string& key, bool fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    if (!value_.at(key).is_boolean()) fail(key, "true or false, found " + type_name(value_.at(key)));
    return value_.at(key).get<bool>();
  }
  std::string text(const std::string& key, const std::string& fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    if (!value_.at(key).is_string()) fail(key, "a string, found " + type_name(value_.at(key)));
    return value_.at(key).get<std::string>();
  }
  // One of `choices` (when given).
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices) {
    const std::string v = text(key, fallback);
    for (const auto& c : choices)
      if (v == c) return v;
    std::string list;
    for (std::size_t k = 0; k < choices.size(); ++k)
      list += (k ? (k + 1 == choices.size() ? " or \"" : ", \"") : "\"") + choices[k] + "\"";
    fail(key, list + ", found \"" + v + "\"");
  }
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback) {
    used_.insert(key);
    if (!value_.contains(key)) return fallback;
    const Json& v = value_.at(key);
    if (!v.is_array()) fail(key, "an array of numbers, found " + type_name(v));
    std::vector<double> out;
    for (const auto& x : v) {
      if (!x.is_number())
        fail(key + "[" + std::to_string(out.size()) + "]", "a number, found " + type_name(x));
      out.push_back(x.get<double>());
    }
    return out;
  }
  Section section(const std::string& key) {
    used_.insert(key);
    static const Json empty = Json::object();
    return Section(value_.contains(key) ? value_.at(key) : empty, file_, where(key));
  }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    const std::string w = where(key);
    throw bdem::Error(file_ + ": " + (w.empty() ? std::string("the top level") : "key '" + w + "'") +
                      ": expected " + expected);
  }
  [[noreturn]] void fail_value(const std::string& key, double value, const std::string& expected) const {
    std::ostringstream s;
    s.precision(17);
    s << value;
    throw bdem::Error(file_ + ": key '" + where(key) + "' = " + s.str() + ": expected " + expected);
  }

  static std::string type_name(const Json& v) {
    if (v.is_number_integer()) return "an integer";
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_boolean()) return "a boolean";
    if (v.is_null()) return "null";
    if (v.is_array()) return "an array";
    return "an object";
  }

private:
  std::string where(const std::string& key) const {
    return path_.empty() ? key : (key.empty() ? path_ : path_ + "." + key);
  }
  void check_unknown() const {
    for (auto it = value_.begin(); it != value_.end(); ++it)
      if (!used_.count(it.key())) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        throw bdem::Error(file_ + ": unknown key '" + where(it.key()) + "'" +
                          (known.empty() ? std::string() : "; expected one of: " + known));
      }
  }

  const Json& value_;
  std::string file_, path_;
  std::set<std::string> used_;
};

// Parses JSON text (comments allowed); `name` names it in errors. A syntax
// error names the line and column, a key given twice in one object its key
// path (nlohmann would silently keep the last).
inline Json parse_json_text(const std::string& text, const std::string& name) {
  struct Level {
    bool object;
    std::set<std::string> keys;
    std::string key;  // the key being read (objects)
  };
  std::vector<Level> levels;
  auto path_of = [&]() {
    std::string p;
    for (const auto& l : levels) {
      if (l.object) p += (p.empty() ? "" : ".") + l.key;
      else p += "[]";
    }
    return p;
  };
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event,
                                                      Json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start: levels.push_back({true, {}, {}}); break;
      case E::array_start: levels.push_back({false, {}, {}}); break;
      case E::object_end:
      case E::array_end:
        if (!levels.empty()) levels.pop_back();
        break;
      case E::key:
        if (!levels.empty() && levels.back().object && parsed.is_string()) {
          auto& l = levels.back();
          l.key = parsed.get<std::string>();
          if (!l.keys.insert(l.key).second)
            throw bdem::Error(name + ": key '" + path_of() + "' is given twice; expected each key once");
        }
        break;
      case E::value: break;
    }
    return true;
  };
  // Line and column (1-based) of byte `at` of the text.
  auto position = [&](std::size_t at) {
    std::size_t line = 1, column = 1;
    for (std::size_t k = 0; k < at && k < text.size(); ++k) {
      if (text[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return name + ":" + std::to_string(line) + ":" + std::to_string(column);
  };
  auto message = [](const nlohmann::json::exception& e) {
    std::string what = e.what();
    const auto msg = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && msg != std::string::npos) what = what.substr(msg + 2);
    return what;
  };
  try {
    return Json::parse(text, check, true, true);
  } catch (const nlohmann::json::parse_error& e) {
    throw bdem::Error(position(e.byte == 0 ? 0 : e.byte - 1) + ": not valid JSON: " + message(e));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond double (1e400) or integer range: nlohmann says which
    // ('...'), not where; the first occurrence of that text is.
    std::string what = message(e), where = name;
    const auto open = what.find('\''), close = what.rfind('\'');
    if (open != std::string::npos && close > open + 1) {
      const auto at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string::npos) where = position(at);
    }
    throw bdem::Error(where + ": not valid JSON: " + what + " (expected a number within double range)");
  } catch (const nlohmann::json::exception& e) {
    throw bdem::Error(name + ": not valid JSON: " + message(e));
  }
}

inline Json read_json(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw bdem::Error(path + ": is a directory; expected a JSON parameter file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw bdem::Error(path + ": cannot be opened (no such file?)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw bdem::Error(path + ": read failed");
  return parse_json_text(text, path);
}

}  // namespace bdem::config
