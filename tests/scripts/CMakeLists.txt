# The shell scripts of scripts/ that CI runs: scripts/fuzz.sh with fake fuzz targets (no fuzz build
# needed), its verdict per target and its exit status.
add_test(NAME scripts.fuzz_sh
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/scripts/test_fuzz_sh.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.fuzz_sh PROPERTIES TIMEOUT 120)
