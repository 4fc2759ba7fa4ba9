# One libFuzzer target per parser (scripts/fuzz.sh runs them on a seed
# corpus from specs/ and proofs/).
foreach(target fuzz_spec fuzz_certificate fuzz_number fuzz_formula fuzz_sumo)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE cfcert_lib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
