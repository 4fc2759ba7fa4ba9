#pragma once
// The name and version of every JSON document cfcert writes, so a reader
// can tell what it holds and refuse a version it does not know. A version
// changes when a field changes meaning or goes away; new fields keep it.
#include <nlohmann/json.hpp>

namespace cfcert {

struct JsonFormat {
  const char* name;
  int version;
};

inline constexpr JsonFormat certify_report_format{"cfcert-certify-report", 1};
inline constexpr JsonFormat simulation_report_format{"cfcert-simulation-report", 1};
inline constexpr JsonFormat diagram_report_format{"cfcert-diagram-report", 1};
inline constexpr JsonFormat equilibria_report_format{"cfcert-equilibria-report", 1};
inline constexpr JsonFormat certificate_format{"cfcert-certificate", 1};
inline constexpr JsonFormat region_report_format{"cfcert-region-report", 1};

// {"format": name, "version": n, "tool": {"name": "cfcert", "version": ...}}
inline nlohmann::json format_header(const JsonFormat& f) {
  return {{"format", f.name}, {"version", f.version}, {"tool", {{"name", "cfcert"}, {"version", CFCERT_VERSION}}}};
}

}  // namespace cfcert
