# Per-column tolerances for `mjm regress`: a column passes when every row has
#   |fresh - golden| <= abs + rel * |golden|
# Patterns are globs on the column name (file.csv:column or just column); the first
# match wins. Values are in the CSV's units (SI).
columns:
  - {match: "*.elements", abs: 2}           # an element at the edge may flip
  - {match: "*.area", rel: 1.0e-4, abs: 1.0e-8}
  - {match: "*", rel: 1.0e-6, abs: 1.0e-9}
