// libFuzzer target: SUMO's files and recorded trajectories (docs/sumo.md).
// The first byte picks the reader: a vType to import, an FCD file to audit,
// a CSV to audit, a trajectory leader's CSV; the rest is the file. Any input
// must end in a result or an InputError: never a crash, a hang or another
// exception.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "cfcert/engine/audit.hpp"
#include "cfcert/io/errors.hpp"
#include "cfcert/io/spec.hpp"
#include "cfcert/io/sumo.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const std::string dir = [] {
    char pattern[] = "/tmp/cfcert-fuzz-sumo-XXXXXX";
    return std::string(mkdtemp(pattern));
  }();
  const int mode = data[0] % 4;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::string file = dir + (mode == 0 ? "/t.rou.xml" : mode == 1 ? "/fcd.xml" : "/lead.csv");
  std::ofstream(file, std::ios::binary) << text;
  try {
    if (mode == 0) {
      cfcert::SumoImportOptions o;
      o.file = file;
      o.vtype_id = "a";
      const cfcert::SumoImport r = cfcert::import_sumo_vtype(o);
      (void)cfcert::parse_spec(cfcert::parse_exact_json(r.spec.dump(), "fuzz"));
    } else if (mode == 3) {
      const std::string spec = R"({"model": "newell", "dt": 1, "leader": {"type": "trajectory", "file": "lead.csv"}})";
      std::ofstream(dir + "/spec.json") << spec;
      (void)cfcert::simulation_setup(cfcert::read_spec_file(dir + "/spec.json"));
    } else {
      cfcert::ParameterSet parameters;
      cfcert::Auditor auditor(parameters, {});
      const auto step = [&](const std::string& t, std::vector<cfcert::ObservedVehicle>& v) { auditor.step(t, v); };
      if (mode == 1) cfcert::read_fcd(file, step);
      else cfcert::read_trajectory_csv(file, step);
      (void)auditor.finish();
    }
  } catch (const cfcert::InputError&) {
  } catch (const cfcert::IoError&) {
  }
  return 0;
}
