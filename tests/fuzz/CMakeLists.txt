# tests/fuzz/: libFuzzer harnesses, built only in the sanitizer build that scripts/fuzz.sh
# configures (clang-14, -DSETTLER_FUZZ=ON: AddressSanitizer + UBSan on every library).
function(settler_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

settler_fuzzer(fuzz_scene settler_engine)
settler_fuzzer(fuzz_sweep settler_orchestrator settler_engine)
settler_fuzzer(fuzz_http settler_web settler_orchestrator)
settler_fuzzer(fuzz_checkpoint settler_engine)
settler_fuzzer(fuzz_request_head settler_web)
