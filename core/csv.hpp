#pragma once

#include <concepts>
#include <cstddef>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::core {

// Writes a tidy CSV: the header at construction, then rows of exactly as many fields.
class CsvWriter {
 public:
  // Writes the header line to out (which must outlive the writer) unless write_header is false
  // (appending to a file that already has it).
  CsvWriter(std::ostream& out, std::vector<std::string> header, bool write_header = true);
  // Writes one row of already formatted fields, quoting as needed; a size mismatch throws Error.
  void row(const std::vector<std::string>& fields);
  // Writes one row from values: numbers in shortest round-trip form, strings quoted if needed.
  template <class... T>
  void write(const T&... fields) {
    row({to_field(fields)...});
  }
  // The header.
  const std::vector<std::string>& header() const { return header_; }

  // The CSV text of one value (before quoting).
  static std::string to_field(double v) { return format_double(v); }
  // A float in its shortest round-trip form as a float (not widened to double).
  static std::string to_field(float v);
  // "true" or "false".
  static std::string to_field(bool v) { return v ? "true" : "false"; }
  // The text itself.
  static std::string to_field(std::string_view v) { return std::string(v); }
  // The text itself.
  static std::string to_field(const std::string& v) { return v; }
  // The text itself (a null-terminated string).
  static std::string to_field(const char* v) { return std::string(v); }
  // An integer in base 10 (bool has its own overload; char is excluded).
  template <class I>
  requires(std::integral<I> && !std::same_as<I, bool> && !std::same_as<I, char>) static std::string
      to_field(I v) {
    return std::to_string(v);
  }

 private:
  std::ostream& out_;
  std::vector<std::string> header_;
};

// A field as it must appear in a CSV line: quoted, with doubled quotes, if it holds , " or a
// line break.
std::string csv_quote(std::string_view field);

// A parsed CSV file.
struct CsvTable {
  // The column names, in file order.
  std::vector<std::string> header;
  // The data rows, each with exactly header.size() fields.
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;  // the 1-based file line where each row starts (header = 1)
  std::string source;              // the file, for error messages
  // The index of a column; an unknown name throws UsageError listing the columns.
  std::size_t column(const std::string& name) const;
};

// Reads a CSV (quoted fields, LF, CRLF or CR-only line ends, a leading UTF-8 byte order mark and
// trailing blank lines accepted; spaces and tabs around a header name are not part of it, so
// "x, y" names x and y); a row with the wrong field count throws UsageError
// "FILE:LINE: expected N fields, found M".
CsvTable read_csv(const std::filesystem::path& path);

// Parses one field as a finite double; errors name "FILE:LINE:COLUMN 'name'" and the text.
double parse_double_field(const CsvTable& table, std::size_t row, std::size_t col,
                          const std::string& file);

}  // namespace maxinfo::core
