#include "axo/ident/io/numeric_csv.hpp"

// fast-cpp-csv-parser: synchronous reading (no helper thread); its fixed-size file-name buffer
// trips GCC's truncation warning when inlined here (our messages use our own copy of the path).
#define CSV_IO_NO_THREAD
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"
#include <libfccp/csv.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <utility>

#include "axo/ident/io/input_error.hpp"

namespace axo::ident {

std::vector<double> NumericTable::column(std::size_t col) const {
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = at(r, col);
  return out;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "read failed");
  std::string text = ss.str();
  const auto nul = text.find('\0');
  if (nul != std::string::npos) {
    const long line = 1 + static_cast<long>(std::count(text.begin(), text.begin() + nul, '\n'));
    throw InputError(path, line, "binary content (NUL byte): not a text log");
  }
  return text;
}

double parse_finite_number(const std::string& path, long line, const std::string& column,
                           const char* field) {
  const char* begin = field;
  const char* end = field + std::strlen(field);
  if (begin == end) throw InputError(path, line, "column '" + column + "': empty field");
  const char* p = begin;
  if (*p == '+') ++p;  // from_chars does not take a leading '+'
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(p, end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range)
    throw InputError(path, line, "column '" + column + "': '" + field + "' is out of range");
  if (ec != std::errc() || ptr != end || p == end)
    throw InputError(path, line, "column '" + column + "': '" + field + "' is not a number");
  if (!std::isfinite(value))
    throw InputError(path, line, "column '" + column + "': '" + field + "' is not finite");
  return value;
}

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

using Trim = io::trim_chars<' ', '\t'>;
using Quote = io::no_quote_escape<','>;

template <unsigned N>
using Reader = io::CSVReader<N, Trim, Quote, io::throw_on_overflow, io::empty_line_comment>;

/// The header and every row of `in`, each row's values given to `sink` in the caller's column
/// order; returns the number of rows.
template <unsigned N>
std::size_t read_rows(Reader<N>& in, const std::string& path,
                      const std::vector<std::string>& columns, const NumericCsvOptions& opt,
                      const NumericRowSink& sink) {
  const bool tagged = !opt.row_tag.empty();
  std::array<std::string, N> names;
  {
    std::size_t k = 0;
    if (tagged) names[k++] = "tag";
    for (const auto& c : columns) names[k++] = c;
  }
  const std::string header_text = join(columns);
  try {
    if (opt.header) {
      std::apply([&](const auto&... n) { in.read_header(io::ignore_no_column, n...); }, names);
    } else {
      std::apply([&](const auto&... n) { in.set_header(n...); }, names);
    }
  } catch (const io::error::header_missing&) {
    throw InputError(path, 1, "empty file: expected a header line '" + header_text + "'");
  } catch (const io::error::missing_column_in_header& e) {
    throw InputError(path, static_cast<long>(in.get_file_line()),
                     std::string("header lacks column '") + e.column_name + "' (expected '" +
                         header_text + "')");
  } catch (const io::error::extra_column_in_header& e) {
    char* end = nullptr;
    std::strtod(e.column_name, &end);
    if (end != e.column_name)
      throw InputError(path, static_cast<long>(in.get_file_line()),
                       "no header line: expected '" + header_text + "'");
    throw InputError(path, static_cast<long>(in.get_file_line()),
                     std::string("unexpected column '") + e.column_name +
                         "' in header (expected '" + header_text + "')");
  } catch (const io::error::duplicated_column_in_header& e) {
    throw InputError(path, static_cast<long>(in.get_file_line()),
                     std::string("column '") + e.column_name + "' appears twice in the header");
  } catch (const io::error::base& e) {
    throw InputError(path, static_cast<long>(in.get_file_line()), e.what());
  }

  std::array<char*, N> field{};
  std::array<double, N> values{};
  const std::size_t first = tagged ? 1 : 0;
  std::size_t rows = 0;
  for (;;) {
    bool got = false;
    try {
      got = std::apply([&](auto&... f) { return in.read_row(f...); }, field);
    } catch (const io::error::too_few_columns&) {
      throw InputError(path, static_cast<long>(in.get_file_line()),
                       "row has fewer than the " + std::to_string(N) + " fields of '" +
                           (tagged ? opt.row_tag + "," : "") + header_text + "'");
    } catch (const io::error::too_many_columns&) {
      throw InputError(path, static_cast<long>(in.get_file_line()),
                       "row has more than the " + std::to_string(N) + " fields of '" +
                           (tagged ? opt.row_tag + "," : "") + header_text + "'");
    } catch (const io::error::base& e) {
      throw InputError(path, static_cast<long>(in.get_file_line()), e.what());
    }
    if (!got) break;
    const long line = static_cast<long>(in.get_file_line());
    if (tagged && opt.row_tag != field[0])
      throw InputError(path, line,
                       "expected the row to start with '" + opt.row_tag + "', found '" +
                           std::string(field[0]) + "'");
    if (opt.header && std::string(field[first]) == columns[0]) {
      bool all = true;
      for (std::size_t c = 0; c < columns.size(); ++c) all = all && columns[c] == field[first + c];
      if (all) throw InputError(path, line, "the header is repeated (two logs concatenated?)");
    }
    for (std::size_t c = 0; c < columns.size(); ++c)
      values[c] = parse_finite_number(path, line, columns[c], field[first + c]);
    sink(line, values.data());
    ++rows;
  }
  if (rows == 0)
    throw InputError(path, opt.header ? 2 : 1,
                     opt.header ? "no data rows after the header" : "empty file: no data rows");
  return rows;
}

/// From text in memory (the caller already read and interpreted its first lines).
template <unsigned N>
void rows_of_text(const std::string& path, const std::string& text,
                  const std::vector<std::string>& columns, const NumericCsvOptions& opt,
                  const NumericRowSink& sink) {
  std::size_t offset = 0;
  for (long l = 0; l < opt.skip_lines && offset < text.size(); ++l) {
    const auto nl = text.find('\n', offset);
    offset = nl == std::string::npos ? text.size() : nl + 1;
  }
  Reader<N> in(path, text.data() + offset, text.data() + text.size());
  in.set_file_line(static_cast<unsigned>(opt.skip_lines));
  read_rows<N>(in, path, columns, opt, sink);
}

/// The file for the CSV reader, a block at a time, each block checked for a NUL byte (binary
/// content; the reader would cut a field at it silently) as it is read: one pass checks and parses.
class TextFileSource final : public io::ByteSourceBase {
 public:
  TextFileSource(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}
  ~TextFileSource() override { std::fclose(file_); }
  TextFileSource(const TextFileSource&) = delete;
  TextFileSource& operator=(const TextFileSource&) = delete;

  int read(char* buffer, int size) override {
    const std::size_t n = std::fread(buffer, 1, static_cast<std::size_t>(size), file_);
    if (std::ferror(file_)) throw InputError(path_, 0, "read failed");
    const char* end = buffer + n;
    if (const char* nul = static_cast<const char*>(std::memchr(buffer, '\0', n)))
      throw InputError(path_, line_ + std::count(static_cast<const char*>(buffer), nul, '\n'),
                       "binary content (NUL byte): not a text log");
    line_ += std::count(static_cast<const char*>(buffer), end, '\n');
    return static_cast<int>(n);
  }

 private:
  std::string path_;
  std::FILE* file_;
  long line_{1};  ///< the line the next block starts on
};

/// From the file, a block at a time: memory stays what the sink keeps, whatever the file's size.
template <unsigned N>
void rows_of_file(const std::string& path, const std::vector<std::string>& columns,
                  const NumericCsvOptions& opt, const NumericRowSink& sink) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  Reader<N> in(path, std::unique_ptr<io::ByteSourceBase>(new TextFileSource(path, f)));
  for (long l = 0; l < opt.skip_lines; ++l)
    if (!in.next_line()) break;
  read_rows<N>(in, path, columns, opt, sink);
}

template <unsigned... Ns>
void dispatch(std::integer_sequence<unsigned, Ns...>, unsigned n, const std::string& path,
              const std::string* text, const std::vector<std::string>& columns,
              const NumericCsvOptions& opt, const NumericRowSink& sink) {
  bool done = false;
  ((n == Ns ? (text ? rows_of_text<Ns>(path, *text, columns, opt, sink)
                    : rows_of_file<Ns>(path, columns, opt, sink),
               done = true)
            : false),
   ...);
  if (!done) throw std::logic_error("read_numeric_csv: unsupported column count");
}

void rows(const std::string& path, const std::string* text, const std::vector<std::string>& columns,
          const NumericCsvOptions& options, const NumericRowSink& sink) {
  const unsigned n = static_cast<unsigned>(columns.size() + (options.row_tag.empty() ? 0 : 1));
  dispatch(
      std::integer_sequence<unsigned, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 20>{},
      n, path, text, columns, options, sink);
}

NumericTable table_of(const std::string& path, const std::string* text,
                      const std::vector<std::string>& columns, const NumericCsvOptions& options) {
  NumericTable table;
  table.path = path;
  table.columns = columns;
  const std::size_t width = columns.size();
  rows(path, text, columns, options, [&](long line, const double* v) {
    table.values.insert(table.values.end(), v, v + width);
    table.line.push_back(line);
  });
  return table;
}

}  // namespace

std::size_t estimated_line_count(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) return 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return 0;
  std::vector<char> head(1 << 16);
  const std::size_t n = std::fread(head.data(), 1, head.size(), f);
  std::fclose(f);
  const auto lines = static_cast<std::size_t>(std::count(head.begin(), head.begin() + n, '\n'));
  if (lines == 0) return 1;
  // 2 % more than the estimate: a later line a little longer than the first costs no regrowth.
  return static_cast<std::size_t>(static_cast<double>(size) / static_cast<double>(n) *
                                  static_cast<double>(lines) * 1.02) +
         1;
}

void for_each_numeric_row(const std::string& path, const std::vector<std::string>& columns,
                          const NumericCsvOptions& options, const NumericRowSink& sink) {
  rows(path, nullptr, columns, options, sink);
}

NumericTable parse_numeric_csv(const std::string& path, const std::string& text,
                               const std::vector<std::string>& columns,
                               const NumericCsvOptions& options) {
  return table_of(path, &text, columns, options);
}

NumericTable read_numeric_csv(const std::string& path, const std::vector<std::string>& columns,
                              const NumericCsvOptions& options) {
  return table_of(path, nullptr, columns, options);
}

}  // namespace axo::ident
