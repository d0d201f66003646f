#include "geometry/iges.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace mjm::geometry {

namespace {

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

// IGES 5.3 §2.2.4.3.14: the unit flag's units, flag = index + 1 (3: named by parameter 15).
struct UnitRow {
  const char* name;
  double metres;
};
constexpr UnitRow kUnits[] = {{"IN", 0.0254},   {"MM", 1e-3}, {"", 0},         {"FT", 0.3048},
                              {"MI", 1609.344}, {"M", 1},     {"KM", 1000},    {"MIL", 2.54e-5},
                              {"UM", 1e-6},     {"CM", 1e-2}, {"UIN", 2.54e-8}};

constexpr const char* kSections = "SGDPT";

// One section's lines: the text of columns 1–72 and the file's line number of each.
struct Section {
  std::vector<std::string> text;
  std::vector<int> line;
};

// A free-format parameter list (Global and Parameter Data sections): parameters separated by
// `pd`, ended by `rd`; strings in Hollerith form nH…; numbers with E or D exponents.
struct Param {
  std::string text;
  size_t at = 0;        // offset of its first character in the concatenated data
  bool string = false;  // a Hollerith string
};

std::vector<Param> Params(const std::string& s, size_t i, char pd, char rd,
                          const std::function<void(size_t, const std::string&)>& fail) {
  std::vector<Param> out;
  while (true) {
    Param p;
    while (i < s.size() && s[i] == ' ') ++i;
    p.at = i;
    // a Hollerith string: digits, 'H', then that many characters
    size_t j = i;
    while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
    if (j > i && j < s.size() && s[j] == 'H') {
      if (j - i > 6) fail(i, "a string's length (" + s.substr(i, j - i) + "H) is too long");
      const size_t n = std::stoul(s.substr(i, j - i));
      if (j + 1 + n > s.size()) fail(i, "a string (" + std::to_string(n) + "H) runs past the end");
      p.text = s.substr(j + 1, n);
      p.string = true;
      i = j + 1 + n;
      while (i < s.size() && s[i] == ' ') ++i;
    } else {
      while (i < s.size() && s[i] != pd && s[i] != rd) p.text += s[i++];
      while (!p.text.empty() && p.text.back() == ' ') p.text.pop_back();
    }
    out.push_back(p);
    if (i >= s.size())
      fail(s.size(), "the parameters do not end with '" + std::string(1, rd) + "'");
    if (s[i] == rd) return out;
    if (s[i] != pd)
      fail(i, "expected '" + std::string(1, pd) + "' or '" + std::string(1, rd) +
                  "' after a "
                  "parameter, got '" +
                  std::string(1, s[i]) + "'");
    ++i;
  }
}

// A real in IGES form (1.5, 1.5E3, 1.5D3, 15, blank: the default).
bool Number(const std::string& text, double def, double& v) {
  if (text.empty()) return v = def, true;
  std::string t = text;
  for (char& c : t)
    if (c == 'D' || c == 'd') c = 'E';
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v);
}

// An 8-column integer field of a directory entry (blank: 0).
bool Field(const std::string& line, int k, long& v) {
  std::string t = line.substr(8 * k, 8);
  size_t a = t.find_first_not_of(' ');
  if (a == std::string::npos) return v = 0, true;
  t = t.substr(a, t.find_last_not_of(' ') - a + 1);
  char* end = nullptr;
  v = std::strtol(t.c_str(), &end, 10);
  return *end == '\0';
}

// A global-section real to 6 digits, with its decimal point (1.E-06, 1047.56).
std::string Short(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6G", v);
  std::string s = b;
  if (s.find('.') == std::string::npos) s.insert(std::min(s.find('E'), s.size()), ".");
  return s;
}

}  // namespace

double IgesUnitMetres(const std::string& name) {
  for (const UnitRow& u : kUnits)
    if (*u.name && name == u.name) return u.metres;
  return 0;
}

IgesPoints ReadIgesPoints(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "cannot open the file");
  Section sec[5];
  int current = 0, number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(' ') == std::string::npos && in.peek() == EOF) break;
    if (line.size() >= 73 && (line[72] == 'B' || line[72] == 'C'))
      Fail(path, number, "binary or compressed IGES is not read (only the ASCII form)");
    if (line.size() != 80)
      Fail(path, number,
           "the line has " + std::to_string(line.size()) +
               " characters; IGES lines have 80 (the section letter in column 73)");
    const char* at = std::strchr(kSections, line[72]);
    if (!at || line[72] == '\0')
      Fail(path, number,
           "column 73 is '" + std::string(1, line[72]) + "', not a section letter (S G D P T)");
    const int s = static_cast<int>(at - kSections);
    if (s < current)
      Fail(path, number,
           std::string("a '") + line[72] + "' line after the '" + kSections[current] +
               "' section (the order is S, G, D, P, T)");
    current = s;
    long seq = 0;
    if (!Field(line.substr(73) + " ", 0, seq) || seq != static_cast<long>(sec[s].text.size()) + 1)
      Fail(path, number,
           "sequence number '" + line.substr(73) + "', expected " +
               std::to_string(sec[s].text.size() + 1));
    sec[s].text.push_back(line.substr(0, 72));
    sec[s].line.push_back(number);
  }
  if (number == 0) Fail(path, 0, "the file is empty");
  if (sec[4].text.empty())
    Fail(path, number, "no Terminate section ('T' in column 73): is the file cut short?");
  {  // the Terminate section's counts
    const std::string& t = sec[4].text[0];
    for (int k = 0; k < 4; ++k) {
      long n = 0;
      if (t[8 * k] != kSections[k] || !Field(" " + t.substr(8 * k + 1, 7), 0, n) ||
          n != static_cast<long>(sec[k].text.size()))
        Fail(path, sec[4].line[0],
             std::string("the Terminate section counts ") + kSections[k] + " lines as '" +
                 t.substr(8 * k, 8) + "'; the file has " + std::to_string(sec[k].text.size()));
    }
  }

  // ---- Global section: delimiters, scale (13), unit flag (14) and name (15) ----
  IgesPoints out;
  std::string g;
  for (const std::string& t : sec[1].text) g += t;
  auto g_fail = [&](size_t at, const std::string& what) {
    const size_t k = std::min(at / 72, sec[1].line.size() - 1);
    Fail(path, sec[1].line.empty() ? 0 : sec[1].line[k], "Global section: " + what);
  };
  if (g.empty()) Fail(path, 0, "no Global section ('G' in column 73)");
  char pd = ',', rd = ';';
  size_t i = 0;
  if (g.compare(0, 2, "1H") == 0) pd = g[2], i = 3;
  if (i >= g.size() || g[i] != pd) g_fail(i, "parameter 1 is not the delimiter (1H, or empty)");
  ++i;
  if (g.compare(i, 2, "1H") == 0) rd = g[i + 2], i += 3;
  if (i >= g.size() || (g[i] != pd && g[i] != rd))
    g_fail(i, "parameter 2 is not the record delimiter (1H; or empty)");
  std::vector<Param> gp;
  if (g[i] == pd) gp = Params(g, i + 1, pd, rd, g_fail);
  // gp[k] is parameter k + 3
  auto global = [&](int n) { return n - 3 < static_cast<int>(gp.size()) ? gp[n - 3] : Param{}; };
  double scale = 1, flag = 1;
  if (!Number(global(13).text, 1, scale) || !(scale > 0))
    g_fail(global(13).at, "the model space scale (parameter 13) '" + global(13).text +
                              "' is not a positive number");
  if (!Number(global(14).text, 1, flag) || flag != std::floor(flag) || flag < 1 || flag > 11)
    g_fail(global(14).at,
           "the unit flag (parameter 14) '" + global(14).text + "' is not one of 1 … 11");
  const UnitRow& u = kUnits[static_cast<int>(flag) - 1];
  out.unit_name = *u.name ? u.name : global(15).text;
  out.metres_per_unit = *u.name ? u.metres : IgesUnitMetres(global(15).text);
  if (!(out.metres_per_unit > 0))
    g_fail(global(15).at, "unit flag 3 names the unit '" + global(15).text +
                              "', which is not one of IN MM FT MI M KM MIL UM CM UIN");

  // ---- Directory entries and their parameter data ----
  const Section& D = sec[2];
  const Section& P = sec[3];
  if (D.text.size() % 2 != 0)
    Fail(path, D.line.back(), "the Directory Entry section has an odd number of lines (2 each)");
  struct Entity {
    long type = 0, transform = 0;
    std::vector<double> values;  // the parameters after the type
    int line = 0;                // the first D line
  };
  std::map<long, Entity> entities;  // by the sequence number of their first D line
  for (size_t e = 0; e + 1 < D.text.size(); e += 2) {
    const std::string &d1 = D.text[e], &d2 = D.text[e + 1];
    long type = 0, p = 0, transform = 0, type2 = 0, count = 0;
    if (!Field(d1, 0, type) || !Field(d1, 1, p) || !Field(d1, 6, transform) ||
        !Field(d2, 0, type2) || !Field(d2, 3, count))
      Fail(path, D.line[e], "a directory entry's field is not an integer");
    if (type != type2)
      Fail(path, D.line[e + 1],
           "the entry's second line has entity type " + std::to_string(type2) + ", its first " +
               std::to_string(type));
    Entity ent{type, transform, {}, D.line[e]};
    const long de = static_cast<long>(e) + 1;
    if (type == 116 || type == 124) {
      if (p < 1 || count < 1 || p + count - 1 > static_cast<long>(P.text.size()))
        Fail(path, D.line[e],
             "entity " + std::to_string(type) + "'s parameter data (lines " + std::to_string(p) +
                 " … " + std::to_string(p + count - 1) + " of P) is not in the file");
      std::string data;
      for (long k = p - 1; k < p + count - 1; ++k) {
        long back = 0;
        if (!Field(P.text[k].substr(64) + " ", 0, back) || back != de)
          Fail(path, P.line[k],
               "the parameter line points to entry " + P.text[k].substr(64) + ", expected " +
                   std::to_string(de));
        data += P.text[k].substr(0, 64);
      }
      auto p_fail = [&](size_t at, const std::string& what) {
        Fail(path, P.line[p - 1 + std::min<long>(at / 64, count - 1)], what);
      };
      const std::vector<Param> ps = Params(data, 0, pd, rd, p_fail);
      double t = 0;
      if (!Number(ps[0].text, 0, t) || t != type)
        p_fail(ps[0].at, "the parameter data starts with '" + ps[0].text + "', not the type " +
                             std::to_string(type));
      const size_t need = type == 116 ? 3 : 12;
      for (size_t k = 1; k <= need; ++k) {
        double v = 0;
        if (k < ps.size() && (ps[k].string || !Number(ps[k].text, 0, v)))
          p_fail(ps[k].at,
                 "entity " + std::to_string(type) + ": '" + ps[k].text + "' is not a number");
        ent.values.push_back(v);
      }
    } else {
      ++out.skipped[type];
    }
    entities[de] = ent;
  }
  // x' = R x + T of a Transformation Matrix (124), then the matrix it refers to, and so on
  auto transform = [&](Vec3 x, long m, int line) {
    for (int depth = 0; m != 0; ++depth) {
      const auto it = entities.find(m);
      if (it == entities.end() || it->second.type != 124)
        Fail(path, line,
             "the transformation matrix pointer " + std::to_string(m) +
                 " is not a Transformation Matrix entity (124)");
      if (depth == 16)
        Fail(path, line, "the transformation matrices refer to each other in a loop");
      const std::vector<double>& r = it->second.values;
      x = Vec3(r[0] * x.x() + r[1] * x.y() + r[2] * x.z() + r[3],
               r[4] * x.x() + r[5] * x.y() + r[6] * x.z() + r[7],
               r[8] * x.x() + r[9] * x.y() + r[10] * x.z() + r[11]);
      line = it->second.line;
      m = it->second.transform;
    }
    return x;
  };
  const double to_m = out.metres_per_unit / scale;
  for (const auto& [de, ent] : entities)
    if (ent.type == 116)
      out.points.push_back(
          transform(Vec3(ent.values[0], ent.values[1], ent.values[2]), ent.transform, ent.line) *
          to_m);
  if (out.points.empty()) {
    std::string found;
    for (const auto& [type, n] : out.skipped)
      found += " " + std::to_string(n) + " of type " + std::to_string(type) + ",";
    if (!found.empty()) found.back() = ')';
    Fail(path, 0,
         "no Point entities (type 116)" + (found.empty() ? std::string(" and no other "
                                                                       "entities")
                                                         : " (found" + found));
  }
  return out;
}

void WriteIgesPoints(const std::vector<Vec3>& points, const std::string& path,
                     const std::string& unit_name, const std::string& start) {
  const double m = IgesUnitMetres(unit_name);
  int flag = 0;
  for (int k = 0; k < 11; ++k)
    if (unit_name == kUnits[k].name && *kUnits[k].name) flag = k + 1;
  if (!(m > 0)) throw std::invalid_argument("IGES has no unit '" + unit_name + "'");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write the file");
  int counts[5] = {0, 0, 0, 0, 0};
  auto line = [&](const std::string& body, int width, const std::string& extra, int s) {
    std::string l = body;
    l.resize(width, ' ');
    l += extra;
    char tail[16];
    std::snprintf(tail, sizeof tail, "%c%7d", kSections[s], ++counts[s]);
    out << l << tail << "\n";
  };
  // S: the text in 72-column pieces, ASCII (IGES's character set): © as (C), other bytes as ?
  std::string text;
  for (size_t i = 0; i < start.size(); ++i) {
    if (start.compare(i, 2, "\xC2\xA9") == 0)
      text += "(C)", ++i;
    else
      text += static_cast<unsigned char>(start[i]) < 0x80 ? start[i] : '?';
  }
  for (size_t i = 0; i < std::max<size_t>(text.size(), 1); i += 72)
    line(text.substr(i, 72), 72, "", 0);
  // free-format parameters packed into lines of `width` columns, never split
  auto pack = [&](const std::vector<std::string>& ps, int width, const std::string& extra, int s) {
    std::string cur;
    for (size_t k = 0; k < ps.size(); ++k) {
      const std::string tok = ps[k] + (k + 1 == ps.size() ? ";" : ",");
      if (!cur.empty() && cur.size() + tok.size() > static_cast<size_t>(width))
        line(cur, width, extra, s), cur.clear();
      cur += tok;
    }
    line(cur, width, extra, s);
  };
  auto holl = [](const std::string& s) { return std::to_string(s.size()) + "H" + s; };
  auto real = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    std::string s = b;
    if (s.find_first_of(".eEn") == std::string::npos) s += ".";  // a real, not an integer
    if (s.find('.') == std::string::npos) s.insert(s.find_first_of("eE"), ".");
    return s;
  };
  double extent = 0;
  for (const Vec3& p : points) extent = std::max(extent, p.cwiseAbs().maxCoeff() / m);
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y%m%d.%H%M%S", std::gmtime(&now));
  const std::string name = std::filesystem::path(path).filename().string().substr(0, 40);
  pack({holl(","),
        holl(";"),
        holl("mjm"),
        holl(name),
        holl("mjm"),
        holl("mjm"),
        "32",
        "38",
        "6",
        "308",
        "15",
        holl("mjm"),
        "1.",
        std::to_string(flag),
        holl(unit_name),
        "1",
        "1.",
        holl(date),
        Short(1e-9 / m),
        Short(extent),
        "",
        "",
        "11",
        "0",
        holl(date)},
       72, "", 1);
  // D: two lines per point; P: the point's parameters, their entry's D line in 66–72
  std::vector<std::vector<std::string>> data;
  for (const Vec3& p : points)
    data.push_back({"116", real(p.x() / m), real(p.y() / m), real(p.z() / m), "0"});
  auto lines_of = [](const std::vector<std::string>& ps) {
    int n = 1;
    size_t cur = 0;
    for (size_t k = 0; k < ps.size(); ++k) {
      const size_t t = ps[k].size() + 1;
      if (cur > 0 && cur + t > 64) ++n, cur = 0;
      cur += t;
    }
    return n;
  };
  int p_line = 1;
  for (const auto& d : data) {
    const int n = lines_of(d);
    char l1[80], l2[80];
    std::snprintf(l1, sizeof l1, "%8d%8d%8d%8d%8d%8d%8d%8d%8s", 116, p_line, 0, 0, 0, 0, 0, 0,
                  "00000000");
    std::snprintf(l2, sizeof l2, "%8d%8d%8d%8d%8d%8s%8s%8s%8d", 116, 0, 0, n, 0, "", "", "", 0);
    line(l1, 72, "", 2);
    line(l2, 72, "", 2);
    p_line += n;
  }
  for (size_t k = 0; k < data.size(); ++k) {
    char de[16];
    std::snprintf(de, sizeof de, " %7d", static_cast<int>(2 * k + 1));
    pack(data[k], 64, de, 3);
  }
  char t[80];
  std::snprintf(t, sizeof t, "S%7dG%7dD%7dP%7d", counts[0], counts[1], counts[2], counts[3]);
  line(t, 72, "", 4);
  if (!out) throw std::runtime_error(path + ": cannot write the file");
}

}  // namespace mjm::geometry
