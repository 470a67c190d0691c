#include "maxinfo/core/csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/files.hpp"

namespace maxinfo::core {

std::string CsvWriter::to_field(float v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec != std::errc()) return "nan";
  return std::string(buf.data(), end);
}

CsvWriter::CsvWriter(std::ostream& out, std::vector<std::string> header, bool write_header)
    : out_(out), header_(std::move(header)) {
  if (header_.empty()) fail("CsvWriter: the header is empty");
  std::string line;
  for (std::size_t i = 0; i < header_.size(); ++i) {
    line += (i ? "," : "") + csv_quote(header_[i]);
  }
  if (write_header) out_ << line << '\n';
}

void CsvWriter::row(const std::vector<std::string>& fields) {
  if (fields.size() != header_.size()) {
    fail("CSV row has " + std::to_string(fields.size()) + " fields but the header has " +
         std::to_string(header_.size()));
  }
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + csv_quote(fields[i]);
  out_ << line << '\n';
}

std::string csv_quote(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  std::string cols;
  for (const auto& h : header) cols += (cols.empty() ? "" : ", ") + h;
  throw UsageError((source.empty() ? std::string("CSV") : source) + ": no column '" + name +
                   "'; columns: " + cols);
}

CsvTable read_csv(const std::filesystem::path& path) {
  require_regular_file(path, "CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read CSV file '" + path.string() + "'");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  const std::string file = path.string();

  CsvTable table;
  table.source = file;
  std::vector<std::vector<std::string>> records;
  std::vector<std::size_t> starts;
  std::vector<std::string> record;
  std::string field;
  std::size_t line = 1;
  std::size_t record_line = 1;
  bool in_quotes = false;
  bool after_quote = false;  // just closed a quoted field
  bool line_empty = true;    // nothing seen on this record yet
  const auto end_record = [&] {
    if (line_empty) {
      // A blank line: kept as a zero-field record so a blank line mid-file is reported,
      // trailing ones are dropped below.
      records.emplace_back();
    } else {
      record.push_back(field);
      records.push_back(record);
    }
    starts.push_back(record_line);
    record.clear();
    field.clear();
    after_quote = false;
    line_empty = true;
  };
  // A UTF-8 byte order mark (as spreadsheet programs write) is not part of the first name.
  const std::size_t first = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  for (std::size_t i = first; i < text.size(); ++i) {
    const char c = text[i];
    // A CR alone ends a line as LF does (old Mac line endings); CR LF is one line end.
    const bool lone_cr = c == '\r' && (i + 1 == text.size() || text[i + 1] != '\n');
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          in_quotes = false;
          after_quote = true;
        }
      } else {
        if (c == '\n' || lone_cr) ++line;
        field += c;
      }
      continue;
    }
    if (c == '\r' && !lone_cr) continue;
    if (c == '\n' || lone_cr) {
      end_record();
      ++line;
      record_line = line;
      continue;
    }
    if (line_empty) record_line = line;
    line_empty = false;
    if (c == ',') {
      record.push_back(field);
      field.clear();
      after_quote = false;
    } else if (after_quote) {
      throw UsageError(file + ":" + std::to_string(line) +
                       ": unexpected character after a closing quote");
    } else if (c == '"' && field.empty()) {
      in_quotes = true;
    } else {
      field += c;
    }
  }
  if (in_quotes) {
    throw UsageError(file + ":" + std::to_string(record_line) + ": unterminated quoted field");
  }
  if (!line_empty) end_record();
  while (!records.empty() && records.back().empty()) {
    records.pop_back();
    starts.pop_back();
  }
  if (records.empty()) throw UsageError(file + ": empty CSV file (no header line)");
  table.header = records.front();
  // Names are compared without the spaces around them: "x, y" has the columns x and y.
  for (std::string& name : table.header) {
    const auto b = name.find_first_not_of(" \t");
    name = b == std::string::npos ? std::string()
                                  : name.substr(b, name.find_last_not_of(" \t") - b + 1);
  }
  const std::size_t n = table.header.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (table.header[i] == table.header[j]) {
        throw UsageError(file + ":" + std::to_string(starts[0]) + ": duplicate column name '" +
                         table.header[i] + "' (columns " + std::to_string(j + 1) + " and " +
                         std::to_string(i + 1) + "); every column needs its own name");
      }
    }
  }
  for (std::size_t r = 1; r < records.size(); ++r) {
    if (records[r].size() != n) {
      throw UsageError(file + ":" + std::to_string(starts[r]) + ": expected " + std::to_string(n) +
                       " fields, found " + std::to_string(records[r].size()));
    }
    table.rows.push_back(std::move(records[r]));
    table.lines.push_back(starts[r]);
  }
  return table;
}

double parse_double_field(const CsvTable& table, std::size_t row, std::size_t col,
                          const std::string& file) {
  if (row >= table.rows.size() || col >= table.header.size()) {
    fail(file + ": field (" + std::to_string(row) + ", " + std::to_string(col) +
         ") is outside the table");
  }
  const std::size_t line = row < table.lines.size() ? table.lines[row] : row + 2;
  const std::string& text = table.rows[row][col];
  const std::string where = file + ":" + std::to_string(line) + ":" + std::to_string(col + 1) +
                            " '" + table.header[col] + "': '" + text + "'";
  const auto v = parse_double(text);
  if (!v) throw UsageError(where + " is not a number");
  if (!std::isfinite(*v)) throw UsageError(where + " is not finite");
  return *v;
}

}  // namespace maxinfo::core
