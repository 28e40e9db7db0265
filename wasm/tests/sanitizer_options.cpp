// Default options of the sanitizers, compiled only into the GLISSOIR_SANITIZE test binaries (build/asan): the first
// report ends the test with a non-zero exit code, so ctest fails on it. An ASAN_OPTIONS / UBSAN_OPTIONS variable
// still overrides any of them. LeakSanitizer works on these machines (checked: an 80-byte leak fails the run).

extern "C" const char* __asan_default_options() {
  return "halt_on_error=1:detect_leaks=1:abort_on_error=0:exitcode=1:strict_string_checks=1:"
         "detect_stack_use_after_return=1:check_initialization_order=1";
}

extern "C" const char* __ubsan_default_options() { return "halt_on_error=1:print_stacktrace=1:exitcode=1"; }

extern "C" const char* __lsan_default_options() { return "exitcode=1"; }
