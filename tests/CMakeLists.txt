# One doctest file per unit, all linked into one runner; ctest runs each
# file's cases as its own test so failures are reported by unit.
set(CFCERT_TEST_UNITS
  rational_test
  rational_interval_test
  ops_test
  parameters_test
  models_test
  closed_forms_test
  json_exact_test
  spec_test
  simulate_test
  paper_examples_test
  principles_test
  certify_test
  expr_test
  all_time_test
  diagram_test
  checker_test
  grid_test
  enclosure_test
  soundness_test
  output_test
  formula_test
  custom_model_test
  html_report_test
  regions_test
  sumo_interop_test
)
set(sources main.cpp)
foreach(unit ${CFCERT_TEST_UNITS})
  list(APPEND sources ${unit}.cpp)
endforeach()
add_executable(cfcert_tests ${sources})
target_link_libraries(cfcert_tests PRIVATE cfcert_lib doctest::doctest)
target_compile_options(cfcert_tests PRIVATE -Wall -Wextra)
target_compile_definitions(cfcert_tests PRIVATE CFCERT_SPECS_DIR="${PROJECT_SOURCE_DIR}/specs")
foreach(unit ${CFCERT_TEST_UNITS})
  add_test(NAME ${unit} COMMAND cfcert_tests --source-file=*${unit}.cpp)
endforeach()
# The command line, end to end.
add_test(NAME cli_test COMMAND ${CMAKE_COMMAND} -E env CFCERT=$<TARGET_FILE:cfcert>
         SPECS=${PROJECT_SOURCE_DIR}/specs bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
# Hostile input and outputs: malformed, huge and inconsistent specs and
# certificates, outputs that are inputs or devices, signals (fast enough to
# run under the sanitizers too).
add_test(NAME hostile_test COMMAND ${CMAKE_COMMAND} -E env CFCERT=$<TARGET_FILE:cfcert>
         SPECS=${PROJECT_SOURCE_DIR}/specs bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.sh)
# proofs/: the certificates of the paper's results check against their specs.
add_test(NAME proofs_test COMMAND ${CMAKE_COMMAND} -E env CFCERT=$<TARGET_FILE:cfcert>
         ROOT=${PROJECT_SOURCE_DIR} bash ${CMAKE_CURRENT_SOURCE_DIR}/proofs_test.sh)
# Each built-in model's formula version gives the built-in's figures and verdicts.
add_test(NAME formula_models_test COMMAND ${CMAKE_COMMAND} -E env CFCERT=$<TARGET_FILE:cfcert>
         SPECS=${PROJECT_SOURCE_DIR}/specs /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/formula_models_test.py)
# Reports and figures: XML content, phase regions against the paper, and a
# headless Chromium render (its screenshot kept in build/artifacts/).
add_test(NAME report_test COMMAND ${CMAKE_COMMAND} -E env CFCERT=$<TARGET_FILE:cfcert>
         SPECS=${PROJECT_SOURCE_DIR}/specs ARTIFACTS=${CMAKE_BINARY_DIR}/artifacts
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py)
# SUMO's models against the real SUMO, step by step (docs/sumo.md).
add_test(NAME sumo_test COMMAND ${CMAKE_COMMAND} -E env CFCERT=$<TARGET_FILE:cfcert>
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sumo_test.py)
# The checker links no search code: this runner links cfcert_checker alone.
add_executable(checker_standalone checker_standalone.cpp)
target_link_libraries(checker_standalone PRIVATE cfcert_checker)
target_compile_options(checker_standalone PRIVATE -Wall -Wextra)
add_test(NAME checker_standalone COMMAND checker_standalone)
# Nor does it include any: its sources' headers are listed, none in engine/.
add_test(NAME checker_trusted_base COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/trusted-base.sh --check)
# docs/figures/ is what the tool draws now (as docs/verdicts.md is what it decides).
add_test(NAME figures_current COMMAND ${CMAKE_COMMAND} -E env CFCERT=$<TARGET_FILE:cfcert>
         bash ${PROJECT_SOURCE_DIR}/scripts/figures.sh --check)
# docs/benchmarks.md names the date, machine and commit of its figures, and every bench.
add_test(NAME benchmarks_doc COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/bench.sh --check)
