// The generated field tables (idl/gen_fields.py) and the text of fields (field_csv.hpp), for
// every IDL struct: the visitor visits each field of the table once, in its order; a message
// with a distinct value in every field goes through fcs_record's row and back bit for bit;
// values are refused with a reason when they do not fit their field.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fcs/runtime/field_csv.hpp"
#include "filled.hpp"

namespace {

using fcs::msg::fields::Field;
using fcs::test::filled;
using fcs::test::forEveryStruct;
using fcs::msg::fields::Kind;
namespace msg = fcs::msg;
namespace rt = fcs::runtime;

/// Every value of m as text, with the bits of each double.
template <class Msg>
std::vector<std::string> texts(const Msg& m) {
  std::vector<std::string> out;
  msg::visitFields(m, [&](const Field&, const auto& v) {
    std::string s = rt::valueText(v);
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>) {
      std::uint64_t bits = 0;
      const double d = v;
      std::memcpy(&bits, &d, sizeof bits);
      s += " bits " + std::to_string(bits);
    }
    out.push_back(s);
  });
  return out;
}

TEST(FieldTable, TheVisitorVisitsEveryFieldOnceInTheTablesOrder) {
  std::size_t structs = 0, fields = 0;
  forEveryStruct([&](auto type) {
    using T = typename decltype(type)::Type;
    const msg::fields::Table table = msg::fieldTable<T>();
    std::vector<const Field*> seen;
    const T m;
    msg::visitFields(m, [&](const Field& f, const auto&) { seen.push_back(&f); });
    ASSERT_EQ(seen.size(), table.size) << table.name;
    for (std::size_t i = 0; i < table.size; ++i) EXPECT_EQ(seen[i], &table[i]) << table.name << " field " << i;
    T mutable_m;
    std::size_t n = 0;
    msg::visitFields(mutable_m, [&](const Field& f, auto&) { EXPECT_EQ(&f, &table[n++]); });
    EXPECT_EQ(n, table.size);
    ++structs;
    fields += table.size;
  });
  EXPECT_EQ(structs, msg::fields::kTables.size());
  EXPECT_GT(fields, 150u);
}

TEST(FieldTable, EveryStructGoesThroughItsCsvRowAndBackBitForBit) {
  forEveryStruct([&](auto type) {
    using T = typename decltype(type)::Type;
    const T m = filled<T>();
    std::string row;
    rt::appendCsvRow(row, m);
    const std::vector<std::string> cells = rt::splitCsvLine(row);
    ASSERT_EQ(cells.size(), msg::fieldTable<T>().size) << msg::TypeInfo<T>::kName << ": " << row;
    T back;
    const rt::CellError e = rt::parseCsvRow(cells, back);
    ASSERT_FALSE(e) << msg::TypeInfo<T>::kName << ": column " << e.index + 1 << ": " << e.why;
    EXPECT_EQ(texts(back), texts(m)) << msg::TypeInfo<T>::kName;
    EXPECT_EQ(rt::splitCsvLine(rt::csvHeader<T>()).size(), cells.size());
  });
}

TEST(FieldTable, DoublesAreTheShortestTextThatReadsBack) {
  EXPECT_EQ(rt::valueText(0.1), "0.1");
  EXPECT_EQ(rt::valueText(-0.0), "-0");
  EXPECT_EQ(rt::valueText(1e300), "1e+300");
  EXPECT_EQ(rt::valueText(std::numeric_limits<double>::infinity()), "inf");
  msg::SensorSample s;
  s.alpha_rad(std::nan(""));
  s.beta_rad(-std::numeric_limits<double>::infinity());
  std::string row;
  rt::appendCsvRow(row, s);
  msg::SensorSample back;
  ASSERT_FALSE(rt::parseCsvRow(rt::splitCsvLine(row), back));
  EXPECT_TRUE(std::isnan(back.alpha_rad()));
  EXPECT_EQ(back.beta_rad(), -std::numeric_limits<double>::infinity());
}

TEST(FieldTable, TheHeaderIsTheTablesNames) {
  EXPECT_EQ(rt::csvHeader<msg::SimTick>(),
            "header.version,header.stamp_ns,header.sample_stamp_ns,header.seq,header.step,header.strength,t_s");
  const std::vector<std::string> truth = rt::splitCsvLine(rt::csvHeader<msg::PlantTruth>());
  using Truth = msg::fields::PlantTruth;
  EXPECT_EQ(truth[Truth::Index::x + 6], "x[6]");
  EXPECT_EQ(truth[Truth::Index::header_step], "header.step");
  EXPECT_EQ(truth[Truth::Index::delta_cmd_rad + 2], "delta_cmd_rad[2]");
  EXPECT_STREQ(Truth::kFields[Truth::Index::x + 6].unit, "rad");
  EXPECT_STREQ(Truth::kFields[Truth::Index::x + 3].unit, "m/s");
  const msg::fields::Table* t = msg::fields::findTable("fcs::msg::PlantTruth");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->find("x[6]"), Truth::Index::x + 6);
  EXPECT_EQ(t->find("nope"), t->size);
  EXPECT_EQ(msg::fields::findTable("fcs::msg::Nope"), nullptr);
  using Fault = msg::fields::FaultCommand;
  EXPECT_STREQ(Fault::kFields[Fault::Index::fault_magnitude].name, "fault.magnitude");
  EXPECT_EQ(Fault::kFields[Fault::Index::fault_kind].kind, Kind::kEnum);
}

TEST(FieldTable, AValueThatDoesNotFitItsFieldIsRefusedWithAReason) {
  std::uint16_t u16 = 0;
  EXPECT_EQ(rt::parseValue("70000", u16), "out of range: '70000'");
  EXPECT_EQ(rt::parseValue("-1", u16), "not an integer: '-1'");
  EXPECT_EQ(rt::parseValue("65535", u16), "");
  EXPECT_EQ(u16, 65535);
  long long step = 0;
  EXPECT_EQ(rt::parseValue("1.5", step), "not an integer: '1.5'");
  EXPECT_EQ(rt::parseValue("-3", step), "");
  EXPECT_EQ(step, -3);
  double d = 0;
  EXPECT_EQ(rt::parseValue("", d), "not a number: ''");
  EXPECT_EQ(rt::parseValue("x", d), "not a number: 'x'");
  EXPECT_EQ(rt::parseValue("0.5 ", d), "not a number: '0.5 '");
  EXPECT_EQ(rt::parseValue("1e999", d), "out of range: '1e999'");
  bool b = false;
  EXPECT_EQ(rt::parseValue("2", b), "not a boolean (0 or 1): '2'");
  EXPECT_EQ(rt::parseValue("1", b), "");
  EXPECT_TRUE(b);
  msg::ControllerMode mode{};
  EXPECT_EQ(rt::parseValue("4", mode), "not an enumerator (0..3 or its name): '4'");  // 3: MODE_DEGRADED_SENSOR
  EXPECT_EQ(rt::parseValue("MODE_HOLD_TRIM", mode), "");
  EXPECT_EQ(mode, msg::MODE_HOLD_TRIM);
  EXPECT_EQ(rt::parseValue("1", mode), "");
  EXPECT_EQ(mode, msg::MODE_DEGRADED_RAW);
  EXPECT_STREQ(msg::enumeratorName(msg::NODE_RUNNING), "NODE_RUNNING");
  eprosima::fastrtps::fixed_string<32> node;
  EXPECT_EQ(rt::parseValue(std::string(33, 'n'), node), "longer than 32 characters: '" + std::string(33, 'n') + "'");
}

TEST(FieldTable, CsvCellsAreQuotedOnlyWhenTheyMustBe) {
  EXPECT_EQ(rt::csvCell("fcs_ekf_node"), "fcs_ekf_node");
  EXPECT_EQ(rt::csvCell("a,b"), "\"a,b\"");
  EXPECT_EQ(rt::csvCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(rt::splitCsvLine("1,\"a,b\",\"say \"\"hi\"\"\",,x"),
            (std::vector<std::string>{"1", "a,b", "say \"hi\"", "", "x"}));
}

}  // namespace
