#pragma once
// Three-valued truth: the result of comparing enclosures.
//
// CGAL's Uncertain<bool> is either certainly true, certainly false, or
// indeterminate. Converting an indeterminate value to bool throws
// CGAL::Uncertain_conversion_exception, so a comparison of intervals can
// never silently collapse to a bool: code asks certainly()/possibly().
#include <CGAL/Uncertain.h>

namespace cfcert {

using Tri = CGAL::Uncertain<bool>;

inline Tri tri_unknown() { return Tri::indeterminate(); }

using CGAL::certainly;
using CGAL::certainly_not;
using CGAL::possibly;
using CGAL::possibly_not;

// "true", "false" or "unknown".
inline const char* to_string(Tri t) {
  if (!t.is_certain()) return "unknown";
  return t.inf() ? "true" : "false";
}

}  // namespace cfcert
