// The tissue types' table against what is written about it: every type has a case-format page
// (docs/case-format/tissues/<type>.md) whose key table is the table's field list, row for row,
// and whose example compiles into an element of that type; the reader refuses a key the list
// does not have.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/tissue_types.hpp"

using namespace mjm;

namespace {

std::string PagePath(const TissueType& type) {
  return std::string(MJM_SOURCE_DIR) + "/docs/case-format/tissues/" + type.name + ".md";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The key table as the page must have it (printed on a mismatch, to paste into the page).
std::string ExpectedTable(const TissueType& type) {
  std::string t = "| key | value | meaning |\n|---|---|---|\n";
  for (const TissueField& f : type.fields)
    t += "| `" + f.key + "` | " + f.value + " | " + f.meaning + " |\n";
  return t;
}

// The rows "| `key` | … |" of a page, as written.
std::string TableOnPage(const std::string& page) {
  std::string t;
  std::istringstream in(page);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| key |", 0) == 0 || line.rfind("|---|", 0) == 0 || line.rfind("| `", 0) == 0)
      t += line + "\n";
  return t;
}

// The page's ```yaml block: one element of tissues[] between the bodies of TwoBodies().
std::string ExampleOnPage(const std::string& page) {
  const size_t a = page.find("```yaml\n");
  if (a == std::string::npos) return "";
  const size_t b = page.find("```", a + 8);
  return page.substr(a + 8, b - a - 8);
}

// A fixed `bone1` and a free `bone2` 50 mm above it; poses: `flexed` (bone2 20 mm higher).
std::string TwoBodies(const std::string& tissue_items) {
  return "settings: {t_end: 0.01 s, integrator: rk4, dt: 0.1 ms}\n"
         "bodies:\n"
         "  - {name: bone1, type: fixed}\n"
         "  - {name: bone2, mass: 0.2 kg, inertia: [1e-4, 1e-4, 1e-4], position: [0, 0, 50 mm]}\n"
         "poses:\n"
         "  flexed: {bone2: {position: [0, 0, 70 mm]}}\n"
         "tissues:\n" +
         tissue_items;
}

}  // namespace

TEST(TissueTypes, EachHasAPageWhoseKeyTableIsItsFieldList) {
  ASSERT_GE(TissueTypes().size(), 8u);  // the eight of this release at least
  for (const TissueType& type : TissueTypes()) {
    const std::string page = ReadText(PagePath(type));
    ASSERT_FALSE(page.empty()) << "no page " << PagePath(type);
    EXPECT_EQ(TableOnPage(page), ExpectedTable(type))
        << PagePath(type) << " does not list the keys of tissue_types.cpp; the table should be:\n"
        << ExpectedTable(type);
    EXPECT_NE(page.find("# `" + type.name + "`"), std::string::npos) << PagePath(type);
  }
}

TEST(TissueTypes, EachPageExampleCompilesIntoThatType) {
  for (const TissueType& type : TissueTypes()) {
    const std::string example = ExampleOnPage(ReadText(PagePath(type)));
    ASSERT_FALSE(example.empty()) << PagePath(type) << " has no ```yaml example";
    const CaseSpec spec = ParseCaseString(TwoBodies(example), "example.yaml", MJM_SOURCE_DIR);
    ASSERT_EQ(spec.tissues.size(), 1u) << type.name;
    EXPECT_EQ(spec.tissues[0].type, type.name);
    const Model m = Compile(spec);
    ASSERT_EQ(m.elements.size(), 1u) << type.name;
  }
}

TEST(TissueTypes, TheReaderRefusesAKeyTheTypeDoesNotList) {
  for (const TissueType& type : TissueTypes()) {
    std::string example = ExampleOnPage(ReadText(PagePath(type)));
    ASSERT_FALSE(example.empty()) << type.name;
    // the example's first line is "  - name: …": a key the list does not have goes after it
    const size_t eol = example.find('\n');
    example.insert(eol + 1, "    stiffnes_x: 1\n");
    try {
      ParseCaseString(TwoBodies(example), "example.yaml", MJM_SOURCE_DIR);
      ADD_FAILURE() << type.name << " accepted an unknown key";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("unknown key 'stiffnes_x'"), std::string::npos)
          << e.what();
    }
  }
}

TEST(TissueTypes, TheReaderAcceptsEveryListedKeyAndOnlyThose) {
  // Keys() is what the reader allows: name, type and the fields, each once
  for (const TissueType& type : TissueTypes()) {
    const std::vector<std::string> keys = type.Keys();
    ASSERT_EQ(keys.size(), type.fields.size() + 2);
    EXPECT_EQ(keys[0], "name");
    EXPECT_EQ(keys[1], "type");
    for (size_t i = 0; i < keys.size(); ++i)
      for (size_t j = i + 1; j < keys.size(); ++j) EXPECT_NE(keys[i], keys[j]) << type.name;
  }
  EXPECT_EQ(FindTissueType("ligament")->name, "ligament");
  EXPECT_EQ(FindTissueType("tendon"), nullptr);
}
