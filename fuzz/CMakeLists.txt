# libFuzzer targets (clang only; configure with -DCONTACTCAL_FUZZ=ON, see scripts/fuzz.sh).
foreach(target table_fuzz parameter_fuzz campaign_fuzz)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE contactcal_fit contactcal_data)
endforeach()
