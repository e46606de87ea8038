#pragma once
// Comma-separated tables for curves (curve.csv, cycles.csv) that gnuplot,
// pandas and spreadsheets read: optional "# ..." comment lines (run
// settings, e.g. the mass scaling that MODEL.md 3 wants in every output
// header), one header row of column names, then rows of numbers. Reals
// are written with 10 significant digits, integers exactly; the text does
// not depend on the C locale.
//
// CsvWriter streams rows (append mode continues a file after a restart,
// checking that its header matches); read_csv reads a file back into
// numeric columns by name, with errors that name file, line and column.
#include <bdem/core/error.hpp>

#include <algorithm>
#include <charconv>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace bdem {

// One value of a row: a real (written %.10g) or an integer (exact).
class CsvCell {
public:
  template <std::floating_point F>
  CsvCell(F v) : kind_(Kind::real), real_(double(v)) {}
  template <std::signed_integral I>
  CsvCell(I v) : kind_(Kind::signed_integer), signed_(std::int64_t(v)) {}
  template <std::unsigned_integral U>
  CsvCell(U v) : kind_(Kind::unsigned_integer), unsigned_(std::uint64_t(v)) {}

  // Appends the text of the value to `out`.
  void append_to(std::string& out) const {
    char text[64];
    std::to_chars_result r{};
    switch (kind_) {
      case Kind::real:
        r = std::to_chars(text, text + sizeof text, real_, std::chars_format::general, 10);
        break;
      case Kind::signed_integer: r = std::to_chars(text, text + sizeof text, signed_); break;
      case Kind::unsigned_integer: r = std::to_chars(text, text + sizeof text, unsigned_); break;
    }
    out.append(text, std::size_t(r.ptr - text));
  }

private:
  enum class Kind : std::uint8_t { real, signed_integer, unsigned_integer };
  Kind kind_;
  union {
    double real_;
    std::int64_t signed_;
    std::uint64_t unsigned_;
  };
};

struct CsvOptions {
  bool append = false;          // continue an existing file (its header must match)
  bool flush_each_row = false;  // flush after every row (a crash loses nothing)
  // Written as "# <line>" above the header when the file is new.
  std::vector<std::string> comments = {};
};

namespace detail {

inline std::string csv_join(std::span<const std::string> columns) {
  std::string line;
  for (std::size_t c = 0; c < columns.size(); ++c) line += (c ? "," : "") + columns[c];
  return line;
}

inline std::string_view csv_trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

inline std::vector<std::string_view> csv_split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(csv_trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

inline bool csv_skipped(std::string_view line) {
  const std::string_view t = csv_trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace detail

class CsvWriter {
public:
  CsvWriter(std::filesystem::path path, std::vector<std::string> columns, CsvOptions options = {})
      : path_(std::move(path)), columns_(std::move(columns)), flush_(options.flush_each_row) {
    require(!columns_.empty(), path_.string() + ": column count", columns_.size(), "must be >= 1");
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const std::string& name = columns_[c];
      const bool plain = !name.empty() && name.find_first_of(",\"\r\n#") == std::string::npos &&
                         detail::csv_trim(name) == name;
      require(plain, detail::concat(path_.string(), ": column ", c + 1, " name"), "'" + name + "'",
              "must be non-empty, without comma, quote, '#', newline or edge spaces");
      for (std::size_t d = 0; d < c; ++d)
        require(columns_[d] != name, detail::concat(path_.string(), ": column ", c + 1, " name"),
                name, "is given twice");
    }
    const std::string header = detail::csv_join(columns_);
    std::error_code ec;
    const bool continuing = options.append && std::filesystem::exists(path_, ec) &&
                            std::filesystem::file_size(path_, ec) > 0 && !ec;
    if (continuing) check_existing(header);
    file_ = std::fopen(path_.c_str(), continuing ? "ab" : "wb");
    if (!file_)
      throw Error(detail::concat(path_.string(), ": cannot open for ",
                                 continuing ? "appending" : "writing",
                                 " (does the directory exist?)"));
    if (!continuing) {
      for (const auto& c : options.comments) comment(c);
      write_line(header);
    }
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&& other) noexcept
      : path_(std::move(other.path_)), columns_(std::move(other.columns_)),
        flush_(other.flush_), rows_(other.rows_), file_(std::exchange(other.file_, nullptr)) {}
  ~CsvWriter() {
    if (file_) std::fclose(file_);
  }

  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows_written() const { return rows_; }

  // One row, one value per column.
  void row(std::initializer_list<CsvCell> values) { row(std::span<const CsvCell>(values.begin(), values.size())); }
  void row(std::span<const CsvCell> values) {
    require(values.size() == columns_.size(),
            detail::concat(path_.string(), ": row ", rows_ + 1, " value count"), values.size(),
            detail::concat("must equal the column count ", columns_.size()));
    line_.clear();
    for (std::size_t c = 0; c < values.size(); ++c) {
      if (c) line_ += ',';
      values[c].append_to(line_);
    }
    write_line(line_);
    ++rows_;
  }
  void row(std::span<const double> values) {
    std::vector<CsvCell> cells(values.begin(), values.end());
    row(std::span<const CsvCell>(cells));
  }

  // A "# text" line (e.g. "# restart at step 120000"); readers skip it.
  void comment(std::string_view text) {
    require(text.find_first_of("\r\n") == std::string_view::npos,
            path_.string() + ": comment", std::string(text), "must be one line");
    write_line("# " + std::string(text));
  }

  void flush() {
    if (std::fflush(file_) != 0) throw Error(path_.string() + ": write failed (disk full?)");
  }

  // Closes the file, reporting a failed write (the destructor cannot).
  void close() {
    if (!file_) return;
    const bool ok = std::ferror(file_) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || !closed) throw Error(path_.string() + ": write failed (disk full?)");
  }

private:
  void write_line(std::string_view line) {
    require(file_ != nullptr, path_.string() + ": write after close", "", "the file is closed");
    if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
        std::fputc('\n', file_) == EOF)
      throw Error(path_.string() + ": write failed (disk full?)");
    if (flush_) flush();
  }

  // Appending continues the same table: the header must match, and a row
  // cut off by a crash must not be glued to the next one.
  void check_existing(const std::string& header) const {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw Error(path_.string() + ": cannot open for reading to append");
    std::string line, existing;
    std::size_t number = 0;
    bool found = false;
    while (std::getline(in, line)) {
      ++number;
      if (detail::csv_skipped(line)) continue;
      existing = std::string(detail::csv_trim(line));
      found = true;
      break;
    }
    if (!found) throw Error(path_.string() + ": cannot append: the file has no header row");
    if (existing != header)
      throw Error(detail::concat(path_.string(), ":", number, ": cannot append: header '", existing,
                                 "' differs from '", header, "'"));
    in.clear();
    in.seekg(-1, std::ios::end);
    char last = 0;
    if (in.get(last) && last != '\n')
      throw Error(path_.string() + ": cannot append: the last row is incomplete (no newline)");
  }

  std::filesystem::path path_;
  std::vector<std::string> columns_;
  bool flush_ = false;
  std::size_t rows_ = 0;
  std::FILE* file_ = nullptr;
  std::string line_;
};

// A CSV file read back as numeric columns.
class CsvTable {
public:
  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& columns() const { return names_; }
  const std::vector<std::string>& comments() const { return comments_; }
  std::size_t rows() const { return values_.empty() ? 0 : values_.front().size(); }

  bool has(std::string_view name) const {
    return std::find(names_.begin(), names_.end(), name) != names_.end();
  }

  const std::vector<double>& column(std::string_view name) const {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end())
      throw Error(detail::concat(path_.string(), ": no column '", name, "' (columns: ",
                                 detail::csv_join(names_), ")"));
    return values_[std::size_t(it - names_.begin())];
  }

  friend CsvTable read_csv(const std::filesystem::path& path);

private:
  std::filesystem::path path_;
  std::vector<std::string> names_;
  std::vector<std::string> comments_;
  std::vector<std::vector<double>> values_;
};

// Reads a header row and numeric rows; blank and "# ..." lines are
// skipped (comments are kept in CsvTable::comments()).
inline CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open for reading");
  CsvTable t;
  t.path_ = path;
  std::string line;
  std::size_t number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (detail::csv_skipped(line)) {
      const std::string_view s = detail::csv_trim(line);
      if (!s.empty()) {
        std::string_view text = s.substr(1);
        if (!text.empty() && text.front() == ' ') text.remove_prefix(1);
        t.comments_.emplace_back(text);
      }
      continue;
    }
    const auto fields = detail::csv_split(line);
    if (!header) {
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const std::string name(fields[c]);
        if (name.empty())
          throw Error(detail::concat(path.string(), ":", number, ": column ", c + 1,
                                     " of the header has no name"));
        if (std::find(t.names_.begin(), t.names_.end(), name) != t.names_.end())
          throw Error(detail::concat(path.string(), ":", number, ": column ", c + 1, " '", name,
                                     "' is given twice"));
        t.names_.push_back(name);
      }
      t.values_.resize(t.names_.size());
      header = true;
      continue;
    }
    if (fields.size() != t.names_.size())
      throw Error(detail::concat(path.string(), ":", number, ": ", fields.size(),
                                 " values, the header has ", t.names_.size(), " columns"));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      std::string_view f = fields[c];
      if (f.size() > 1 && f.front() == '+') f.remove_prefix(1);  // from_chars takes no '+'
      double v = 0;
      auto r = std::from_chars(f.data(), f.data() + f.size(), v);
      if (r.ec == std::errc::result_out_of_range) {
        // from_chars refuses underflow to subnormals or zero; strtod keeps them.
        const std::string copy(f);
        char* end = nullptr;
        v = std::strtod(copy.c_str(), &end);
        r = {f.data() + (end - copy.c_str()), std::errc()};
      }
      if (f.empty() || r.ec != std::errc() || r.ptr != f.data() + f.size())
        throw Error(detail::concat(path.string(), ":", number, ": column ", c + 1, " '",
                                   t.names_[c], "' = '", fields[c], "': not a number"));
      t.values_[c].push_back(v);
    }
  }
  if (in.bad()) throw Error(path.string() + ": read failed");
  if (!header) throw Error(path.string() + ": no header row");
  return t;
}

}  // namespace bdem
