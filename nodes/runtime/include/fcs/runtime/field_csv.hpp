#pragma once
// Message fields as text, for every tool that prints, records or reads samples (fcs_echo,
// fcs_record, fcs_replay): the fields and their names come from the generated table
// (fcs/msg/fields.hpp, idl/gen_fields.py), so a field added to an IDL appears in each of them
// with no change here. Values are lossless: doubles as the shortest text that reads back to
// the same bits (std::to_chars), integers in decimal, booleans 0/1, enums as their number
// (CSV; fcs_echo's text and JSON print the enumerator's name), strings as they are.
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "fcs/msg/fields.hpp"

namespace fcs::runtime {

namespace field_csv_detail {
template <class T>
struct IsFixedString : std::false_type {};
template <std::size_t N>
struct IsFixedString<eprosima::fastrtps::fixed_string<N>> : std::true_type {};
}  // namespace field_csv_detail

/// Appends the text of one field value (see the top of this file).
template <class T>
void appendValue(std::string& out, const T& v) {
  std::array<char, 40> buf{};
  if constexpr (std::is_same_v<T, bool>) {
    out += v ? '1' : '0';
  } else if constexpr (std::is_enum_v<T>) {
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), static_cast<long long>(v));
    out.append(buf.data(), r.ptr);
  } else if constexpr (std::is_floating_point_v<T>) {
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);  // shortest round trip
    out.append(buf.data(), r.ptr);
  } else if constexpr (std::is_same_v<T, char>) {
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), static_cast<int>(v));
    out.append(buf.data(), r.ptr);
  } else if constexpr (std::is_integral_v<T>) {
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    out.append(buf.data(), r.ptr);
  } else if constexpr (field_csv_detail::IsFixedString<T>::value) {
    out += v.c_str();
  } else {
    static_assert(std::is_same_v<T, std::string>, "a field type field_csv.hpp does not know");
    out += v;
  }
}

/// The text of one field value.
template <class T>
std::string valueText(const T& v) {
  std::string s;
  appendValue(s, v);
  return s;
}

/// A CSV cell: quoted (RFC 4180) when it holds a comma, a quote or a line break.
inline std::string csvCell(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

/// The cells of one CSV line (RFC 4180 quotes; no line break inside a cell).
inline std::vector<std::string> splitCsvLine(std::string_view line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"' && cells.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

/// Parses one cell into v, the whole cell; returns "" or why not ("not a number: 'x'").
/// Doubles: what std::from_chars reads (nan and inf too); bool: 0/1 (or false/true);
/// enums: the number or the enumerator's name; integers: in the range of their type.
template <class T>
std::string parseValue(std::string_view cell, T& v) {
  const auto quoted = [&] { return "'" + std::string(cell) + "'"; };
  const char* const first = cell.data();
  const char* const last = cell.data() + cell.size();
  if constexpr (std::is_same_v<T, bool>) {
    if (cell == "1" || cell == "true") return v = true, "";
    if (cell == "0" || cell == "false") return v = false, "";
    return "not a boolean (0 or 1): " + quoted();
  } else if constexpr (std::is_enum_v<T>) {
    if (msg::enumeratorFromName(cell, v)) return "";
    unsigned long long n = 0;
    const auto r = std::from_chars(first, last, n);
    if (cell.empty() || r.ec != std::errc() || r.ptr != last || n >= msg::enumeratorCount<T>())
      return "not an enumerator (0.." + std::to_string(msg::enumeratorCount<T>() - 1) + " or its name): " + quoted();
    return v = static_cast<T>(n), "";
  } else if constexpr (std::is_floating_point_v<T>) {
    // from_chars takes no '+' and no leading blank; a recorded file has neither.
    const auto r = std::from_chars(first, last, v);
    if (cell.empty() || r.ec == std::errc::invalid_argument || r.ptr != last) return "not a number: " + quoted();
    if (r.ec == std::errc::result_out_of_range) return "out of range: " + quoted();
    return "";
  } else if constexpr (std::is_integral_v<T>) {
    using Parsed = std::conditional_t<std::is_same_v<T, char>, int, T>;
    Parsed n{};
    const auto r = std::from_chars(first, last, n);
    if (cell.empty() || r.ec == std::errc::invalid_argument || r.ptr != last) return "not an integer: " + quoted();
    if (r.ec == std::errc::result_out_of_range) return "out of range: " + quoted();
    if constexpr (std::is_same_v<T, char>)
      if (n < std::numeric_limits<char>::min() || n > std::numeric_limits<char>::max()) return "out of range: " + quoted();
    return v = static_cast<T>(n), "";
  } else if constexpr (field_csv_detail::IsFixedString<T>::value) {
    if (cell.size() > T::max_size) return "longer than " + std::to_string(T::max_size) + " characters: " + quoted();
    return v = std::string(cell), "";
  } else {
    static_assert(std::is_same_v<T, std::string>, "a field type field_csv.hpp does not know");
    return v = std::string(cell), "";
  }
}

/// The CSV header of Msg: its field names, in IDL order, joined by ','.
template <class Msg>
std::string csvHeader() {
  std::string h;
  for (const msg::fields::Field& f : msg::fieldTable<Msg>()) {
    if (!h.empty()) h += ',';
    h += f.name;
  }
  return h;
}

/// Appends the CSV row of m (no line break): one cell per field, in the header's order.
template <class Msg>
void appendCsvRow(std::string& out, const Msg& m) {
  bool first = true;
  msg::visitFields(m, [&](const msg::fields::Field& f, const auto& value) {
    if (!first) out += ',';
    first = false;
    if (f.kind == msg::fields::Kind::kString)
      out += csvCell(valueText(value));
    else
      appendValue(out, value);
  });
}

/// Where a row failed to parse: the field's index (its column) and why; index == npos: it did not fail.
struct CellError {
  std::size_t index = std::string::npos;
  std::string why;
  explicit operator bool() const { return index != std::string::npos; }
};

/// Parses the first fieldTable<Msg>().size cells into m, in the header's order (the caller checks
/// the count). Returns the first cell that did not parse.
template <class Msg>
CellError parseCsvRow(const std::vector<std::string>& cells, Msg& m) {
  CellError error;
  std::size_t i = 0;
  msg::visitFields(m, [&](const msg::fields::Field&, auto& value) {
    if (!error && i < cells.size()) {
      std::string why = parseValue(cells[i], value);
      if (!why.empty()) error = {i, std::move(why)};
    }
    ++i;
  });
  return error;
}

}  // namespace fcs::runtime
