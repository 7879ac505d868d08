// The variable tables of check_variables (liggghts_src/commands/variable_table.{h,cpp}, doc/check_variables.md):
// strict number parsing, what each type allows and how it says so, and the errors of a malformed table.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "variable_table.h"

namespace vt = dspile::vartable;

namespace {

vt::Row row(const std::string &line) {
  vt::Table t = vt::parse_table(line + "\n", "t.vars");
  EXPECT_EQ(t.rows.size(), 1u);
  return t.rows.at(0);
}

bool allowed(const std::string &line, const std::string &value, std::string *text = nullptr,
             const vt::Lookup &lookup = nullptr) {
  std::string a;
  bool ok = vt::check_value(row(line), value, lookup, a);
  if (text) *text = a;
  return ok;
}

std::string table_error(const std::string &text) {
  try {
    vt::parse_table(text, "t.vars");
  } catch (const std::runtime_error &e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(VariableTable, NumbersAreWholeStrings) {
  double d;
  long long i;
  EXPECT_TRUE(vt::parse_real("-0.01", d));
  EXPECT_DOUBLE_EQ(d, -0.01);
  EXPECT_TRUE(vt::parse_real("2.5e7", d));
  EXPECT_TRUE(vt::parse_real("+1", d));
  for (const char *bad : {"", " 1", "1 ", "abc", "0.06m", "0,2", "0.1.", "nan", "inf", "-inf", "1e400", "+"})
    EXPECT_FALSE(vt::parse_real(bad, d)) << bad;
  EXPECT_TRUE(vt::parse_int("10000", i));
  EXPECT_EQ(i, 10000);
  EXPECT_TRUE(vt::parse_int("-3", i));
  for (const char *bad : {"", "4e4", "2.0", "200.5", "1x", "99999999999999999999"})
    EXPECT_FALSE(vt::parse_int(bad, i)) << bad;
}

TEST(VariableTable, RangesAndTheirText) {
  std::string a;
  EXPECT_FALSE(allowed("d_end real (0,inf) in.x m, final head displacement", "0", &a));
  EXPECT_EQ(a, "a number, d_end > 0 (m, final head displacement)");
  EXPECT_TRUE(allowed("d_end real (0,inf) in.x", "1e-9"));
  EXPECT_TRUE(allowed("damp real [0,1] in.x", "1"));
  EXPECT_TRUE(allowed("damp real [0,1] in.x", "0"));
  EXPECT_FALSE(allowed("damp real [0,1] in.x", "1.0000001", &a));
  EXPECT_EQ(a, "a number, 0 <= damp <= 1");
  EXPECT_FALSE(allowed("nu real [0,0.5) in.x", "0.5", &a));
  EXPECT_EQ(a, "a number, 0 <= nu < 0.5");
  EXPECT_FALSE(allowed("e real (-1,inf) in.x", "-1", &a));
  EXPECT_EQ(a, "a number, e > -1");
  EXPECT_FALSE(allowed("x real (-inf,2] in.x", "2.5", &a));
  EXPECT_EQ(a, "a number, x <= 2");
  EXPECT_TRUE(allowed("x real - in.x", "-1e30"));
  EXPECT_FALSE(allowed("x real - in.x", "abc", &a));
  EXPECT_EQ(a, "a number");
}

TEST(VariableTable, IntegersPrimesMultiples) {
  std::string a;
  EXPECT_TRUE(allowed("N int [1,inf) in.x", "1"));
  EXPECT_FALSE(allowed("N int [1,inf) in.x particles", "0", &a));
  EXPECT_EQ(a, "an integer, N >= 1 (particles)");
  EXPECT_FALSE(allowed("N int [1,inf) in.x", "1e4"));
  EXPECT_TRUE(allowed("s prime (10000,inf) in.x", "32452843"));
  EXPECT_FALSE(allowed("s prime (10000,inf) in.x", "32452842", &a));
  EXPECT_EQ(a, "a prime number, s > 10000");
  EXPECT_FALSE(allowed("s prime (10000,inf) in.x", "9973"));   // prime, but not above 10000
  EXPECT_TRUE(allowed("m int [10000,inf)%10000 in.x", "300000"));
  EXPECT_FALSE(allowed("m int [10000,inf)%10000 in.x", "15000", &a));
  EXPECT_EQ(a, "an integer, m >= 10000, a multiple of 10000");
}

TEST(VariableTable, WordsAndPaths) {
  std::string a;
  EXPECT_TRUE(allowed("plates enum shell,rigid in.x", "rigid"));
  EXPECT_FALSE(allowed("plates enum shell,rigid in.x", "Rigid", &a));
  EXPECT_EQ(a, "shell or rigid");
  EXPECT_FALSE(allowed("k enum a,b,c in.x", "d", &a));
  EXPECT_EQ(a, "a, b or c");
  EXPECT_TRUE(allowed("o string -.* in.x", "-ksp_type preonly"));
  EXPECT_FALSE(allowed("o string -.* in.x", "ksp_type", &a));
  EXPECT_EQ(a, "a string matching -.*");

  namespace fs = std::filesystem;
  fs::path d = fs::temp_directory_path() / ("dspile_vt_" + std::to_string(::getpid()));
  fs::create_directories(d / "data");
  std::ofstream(d / "data" / "psd_b.vars") << "x\n";
  std::ofstream(d / "data" / "psd_a.vars") << "x\n";
  std::ofstream(d / "data" / "other.txt") << "x\n";
  std::map<std::string, std::string> vars = {{"inputs", d.string()}};
  vt::Lookup lookup = [&](const std::string &n) -> std::optional<std::string> {
    auto it = vars.find(n);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
  EXPECT_TRUE(allowed("psd file ${inputs}/data/%.vars in.x", "psd_a", nullptr, lookup));
  EXPECT_FALSE(allowed("psd file ${inputs}/data/%.vars in.x", "psd_c", &a, lookup));
  EXPECT_EQ(a, "psd_a or psd_b (files " + d.string() + "/data/NAME.vars)");
  EXPECT_TRUE(allowed("p file none,% in.x", "none"));
  EXPECT_TRUE(allowed("p file none,% in.x", (d / "data" / "other.txt").string()));
  EXPECT_FALSE(allowed("p file none,% in.x", (d / "nope").string(), &a));
  EXPECT_EQ(a, "none or an existing file");
  EXPECT_TRUE(allowed("i dir data in.x", d.string()));
  EXPECT_FALSE(allowed("i dir data,include in.x", d.string(), &a));
  EXPECT_EQ(a, "an existing folder holding data and include");
  EXPECT_FALSE(allowed("o dir - in.x", (d / "nope").string(), &a));
  EXPECT_EQ(a, "an existing folder");
  EXPECT_TRUE(allowed("w outfile - in.x", (d / "packing.data").string()));
  EXPECT_FALSE(allowed("w outfile - in.x", (d / "nope" / "packing.data").string(), &a));
  EXPECT_EQ(a, "a file in an existing folder");
  EXPECT_FALSE(allowed("w outfile - in.x", d.string()));   // a folder is not a file name
  EXPECT_TRUE(allowed("e exe - in.x", "sh"));             // on PATH
  EXPECT_TRUE(allowed("e exe - in.x", "/bin/sh"));
  EXPECT_FALSE(allowed("e exe - in.x", (d / "data" / "other.txt").string()));   // not executable
  fs::remove_all(d);
}

TEST(VariableTable, MalformedTablesSayWhere) {
  EXPECT_NE(table_error("# c\nN int [1,inf)\n").find("t.vars line 2: a row is: name type allowed where"),
            std::string::npos);
  EXPECT_NE(table_error("N integer [1,inf) in.x\n").find("t.vars line 1: type 'integer' of N unknown"),
            std::string::npos);
  EXPECT_NE(table_error("N int [1,inf in.x\n").find("t.vars line 1: N: '[1,inf'"), std::string::npos);
  EXPECT_NE(table_error("N int [2,1] in.x\n").find("lo < hi"), std::string::npos);
  EXPECT_NE(table_error("N int [1,inf] in.x\n").find("infinite bound is open"), std::string::npos);
  EXPECT_NE(table_error("N int [1,inf)%0 in.x\n").find("%K needs a positive integer"), std::string::npos);
  EXPECT_NE(table_error("k enum a,,b in.x\n").find("single commas"), std::string::npos);
  EXPECT_NE(table_error("s string ([ in.x\n").find("not a regular expression"), std::string::npos);
  EXPECT_NE(table_error("w outfile x in.x\n").find("takes - as its allowed column"), std::string::npos);
  EXPECT_NE(table_error("N int [1,inf) in.x\n\nN real - in.x\n").find("t.vars line 3: N has a row already (line 1)"),
            std::string::npos);
  vt::Table t = vt::parse_table("a real - in.x  # comment\n   \n# only a comment\nb enum x,y in.y two words\n", "t");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].meaning, "");
  EXPECT_EQ(t.rows[1].where, "in.y");
  EXPECT_EQ(t.rows[1].meaning, "two words");
  EXPECT_EQ(t.rows[1].line, 4);
}

TEST(VariableTable, SimilarNames) {
  vt::Table t = vt::parse_table("fric_plate real - x\nfric_wall real - x\nfric real - x\nN int - x\n", "t");
  EXPECT_EQ(vt::similar_names(t, "fric_plat"), std::vector<std::string>{"fric_plate"});
  EXPECT_EQ(vt::similar_names(t, "fric_wal"), std::vector<std::string>{"fric_wall"});
  EXPECT_TRUE(vt::similar_names(t, "d_end").empty());
}
