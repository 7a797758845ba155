// A strict reader for the comma-separated numeric tables every lab log is made of.
//
// Layout is handled leniently by Ben Strasser's fast-cpp-csv-parser (Debian: libfccp-dev): LF or
// CRLF, blank lines, blanks around fields, columns in any order when a header names them. Content
// is handled strictly here: every field must be a finite decimal number (std::from_chars, correctly
// rounded), every row must have exactly the header's fields, and anything else is an InputError
// naming the file, the line and the column. Nothing is dropped or guessed.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace axo::ident {

/// A table of finite numbers with the file line each row came from.
struct NumericTable {
  std::string path;
  std::vector<std::string> columns;  ///< in the order the caller asked for them
  std::vector<long> line;            ///< 1-based file line of each row
  std::vector<double> values;        ///< row-major, rows() x columns.size()

  std::size_t rows() const { return line.size(); }
  double at(std::size_t row, std::size_t col) const { return values[row * columns.size() + col]; }
  /// One column as a vector.
  std::vector<double> column(std::size_t col) const;
};

struct NumericCsvOptions {
  /// The file's text starts with a header naming the columns (any order); otherwise the columns
  /// are positional.
  bool header{true};
  /// Lines before the table (already interpreted by the caller, e.g. a Kin-Com metadata block).
  long skip_lines{0};
  /// A literal every row's first field must equal (the controller log's "S"); it is not returned.
  std::string row_tag{};
};

/// Gets each row: its 1-based file line and its values in the caller's column order.
using NumericRowSink = std::function<void(long line, const double* values)>;

/// Streams the file at `path` a block at a time (memory does not grow with the file), checking
/// as read_numeric_csv does (a NUL byte anywhere refuses the file as binary) and giving each row
/// to `sink`.
void for_each_numeric_row(const std::string& path, const std::vector<std::string>& columns,
                          const NumericCsvOptions& options, const NumericRowSink& sink);

/// About how many lines the file holds, from its size and the length of its first lines (for
/// reserving what a streamed reader keeps; 0 when the file cannot be read).
std::size_t estimated_line_count(const std::string& path);

/// Reads the file at `path`. The columns asked for must be exactly the file's columns.
NumericTable read_numeric_csv(const std::string& path, const std::vector<std::string>& columns,
                              const NumericCsvOptions& options = {});

/// Same, from text already in memory; `path` is only used in messages.
NumericTable parse_numeric_csv(const std::string& path, const std::string& text,
                               const std::vector<std::string>& columns,
                               const NumericCsvOptions& options = {});

/// Reads a whole file into memory, refusing unreadable files and binary content (NUL bytes).
std::string read_text_file(const std::string& path);

/// Parses one trimmed field as a finite double, or throws InputError naming column and line.
double parse_finite_number(const std::string& path, long line, const std::string& column,
                           const char* field);

}  // namespace axo::ident
