// The shared temperature units and list parsing of sphcast/common, as the
// mould's input reads them.
#include <gtest/gtest.h>
#include <sphcast/common/list_parsing.h>
#include <sphcast/common/units.h>
#include <sphcast/fem/piecewise_linear.h>
#include <stdexcept>
#include <string>

namespace
{
  /// The message of the std::invalid_argument that @p f throws, or "no
  /// error".
  template <typename F>
  std::string
  message_of(const F &f)
  {
    try
      {
        f();
      }
    catch (const std::invalid_argument &e)
      {
        return e.what();
      }
    return "no error";
  }
} // namespace



TEST(Units, CelsiusAndKelvin)
{
  static_assert(sphcast::celsius_to_kelvin(0.) ==
                  sphcast::zero_celsius_in_kelvin,
                "usable at compile time");
  EXPECT_EQ(sphcast::zero_celsius_in_kelvin, 273.15);
  // The same bits as the literals the inputs and tests write.
  EXPECT_EQ(sphcast::celsius_to_kelvin(20.), 293.15);
  EXPECT_EQ(sphcast::celsius_to_kelvin(1500.), 273.15 + 1500.);
  EXPECT_EQ(sphcast::celsius_to_kelvin(-273.15), 0.);
  EXPECT_EQ(sphcast::kelvin_to_celsius(273.15), 0.);
  EXPECT_EQ(sphcast::kelvin_to_celsius(373.15), 373.15 - 273.15);
  EXPECT_NEAR(sphcast::kelvin_to_celsius(sphcast::celsius_to_kelvin(680.)),
              680.,
              1e-12);
}



TEST(ListParsing, TrimAndSplit)
{
  using namespace sphcast::list_parsing;
  EXPECT_EQ(trim("  a b \t\r\n"), "a b");
  EXPECT_EQ(trim(" \t "), "");
  EXPECT_EQ(split(" a , b,c ", ','), (std::vector<std::string>{"a", "b", "c"}));
  // empty items are kept, also a trailing one, so the caller decides
  EXPECT_EQ(split("a,,b,", ','), (std::vector<std::string>{"a", "", "b", ""}));
  EXPECT_TRUE(split("", ';').empty());
  EXPECT_EQ(split("x: 1; y: 2", ';'),
            (std::vector<std::string>{"x: 1", "y: 2"}));
}



TEST(ListParsing, NumbersAreStrict)
{
  using namespace sphcast::list_parsing;
  EXPECT_EQ(to_number(" 2.5e-3 "), 2.5e-3);
  EXPECT_EQ(to_number("-40"), -40.);
  EXPECT_EQ(message_of([] { to_number("1.5 m"); }), "'1.5 m' is not a number");
  EXPECT_EQ(message_of([] { to_number(""); }), "'' is not a number");
  EXPECT_EQ(message_of([] { to_number("inf"); }), "'inf' is not a number");
  EXPECT_EQ(message_of([] { to_number("nan"); }), "'nan' is not a number");
  EXPECT_EQ(to_numbers("0.2, 0.1,0.05"), (std::vector<double>{0.2, 0.1, 0.05}));
  EXPECT_TRUE(to_numbers("  ").empty());
  EXPECT_EQ(message_of([] { to_numbers("1,,2"); }), "'' is not a number");
  EXPECT_EQ(message_of([] { to_numbers("1, two"); }), "'two' is not a number");
}



TEST(ListParsing, NamedEntriesAndTables)
{
  using namespace sphcast::list_parsing;
  const auto named = split_named(" tc1 : 0.01, 0.02 ");
  EXPECT_EQ(named.first, "tc1");
  EXPECT_EQ(named.second, "0.01, 0.02");
  // only the first colon splits
  EXPECT_EQ(split_named("a: b: c").second, "b: c");
  EXPECT_EQ(message_of([] { split_named("tc1 0.01"); }),
            "'tc1 0.01' lacks 'name:'");
  EXPECT_EQ(message_of([] { split_named(" : 1"); }),
            "' : 1' has an empty name");

  const auto table = to_table(" 0: 900, 1500 :1275 ");
  ASSERT_EQ(table.size(), 2u);
  EXPECT_EQ(table[0], std::make_pair(0., 900.));
  EXPECT_EQ(table[1], std::make_pair(1500., 1275.));
  EXPECT_EQ(message_of([] { to_table("0: 1, 2"); }),
            "table entry '2' is not 'x: value'");
  // the abscissa's error comes first
  EXPECT_EQ(message_of([] { to_table("a: b"); }), "'a' is not a number");
  EXPECT_EQ(message_of([] { to_table("1: b"); }), "'b' is not a number");
}



TEST(ListParsing, PiecewiseLinearReadsTablesInCelsius)
{
  using sphcast::fem::PiecewiseLinear;
  const PiecewiseLinear k =
    PiecewiseLinear::parse("0: 0.65, 1500: 0.275",
                           sphcast::zero_celsius_in_kelvin);
  ASSERT_EQ(k.abscissae().size(), 2u);
  EXPECT_EQ(k.abscissae()[0], 273.15);
  EXPECT_EQ(k.abscissae()[1], 273.15 + 1500.);
  EXPECT_EQ(k.values()[1], 0.275);
  const PiecewiseLinear T =
    PiecewiseLinear::parse("640", 0., sphcast::zero_celsius_in_kelvin);
  EXPECT_TRUE(T.is_constant());
  EXPECT_EQ(T.value(0.), 640. + 273.15);
  EXPECT_EQ(message_of([] { PiecewiseLinear::parse(" "); }), "empty value");
  EXPECT_EQ(message_of([] { PiecewiseLinear::parse("0: 1, x"); }),
            "table entry 'x' is not 'x: value'");
}

TEST(ListParsing, SplitItemsDropsBlankItems)
{
  using sphcast::list_parsing::split_items;
  EXPECT_EQ(split_items(" a ; ;b;", ';'), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(split_items("  ", ';').empty());
  EXPECT_EQ(split_items("x", ','), (std::vector<std::string>{"x"}));
}
