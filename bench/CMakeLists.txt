add_executable(cfcert_bench bench_simulate.cpp)
target_link_libraries(cfcert_bench PRIVATE cfcert_lib)
target_compile_options(cfcert_bench PRIVATE -Wall -Wextra)
