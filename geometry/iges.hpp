// IGES point clouds (Initial Graphics Exchange Specification 5.3, US PRO/IPO-100, 1996): the
// fixed-format ASCII file of 80-column lines in five sections — Start (S), Global (G), Directory
// Entry (D), Parameter Data (P), Terminate (T), the letter in column 73 and the line's sequence
// number in 74–80. Digitising arms (FARO and others) export their points as Point entities
// (type 116: x, y, z in model units). Read here: the Global section's delimiters, model-space
// scale (parameter 13) and unit flag (14, with the unit name 15 when the flag is 3), every
// Point, and the Transformation Matrix entities (type 124) points refer to; every other entity
// type is counted and skipped. Written: Points only, one line per point where the numbers fit.
//
// Not read: the binary and compressed forms (column 73 'B' or 'C'), which digitisers do not
// write. Errors: std::runtime_error whose what() is one line "file:line: what is wrong".
#pragma once

#include <map>
#include <string>
#include <vector>

#include "mjm/core/trimesh.hpp"

namespace mjm::geometry {

struct IgesPoints {
  std::vector<Vec3> points;    // [m]: model units / scale × metres per unit, transformed
  double metres_per_unit = 0;  // of the file's model units (Global section)
  std::string unit_name;       // as the file names it ("MM", "IN", …)
  std::map<int, int> skipped;  // entity type → count, for the types that are not points
};

IgesPoints ReadIgesPoints(const std::string& path);

// The unit names IGES's unit flag knows: "IN", "MM", "FT", "MI", "M", "KM", "MIL", "UM", "CM",
// "UIN"; metres per unit for one of them, or 0.
double IgesUnitMetres(const std::string& name);

// Writes points [m] as Point entities in the unit `unit_name` (one of the names above; the
// coordinates are divided by its length). start: the Start section's text (any length).
void WriteIgesPoints(const std::vector<Vec3>& points, const std::string& path,
                     const std::string& unit_name, const std::string& start);

}  // namespace mjm::geometry
