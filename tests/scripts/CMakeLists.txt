# The shell scripts of scripts/ that CI runs: scripts/fuzz.sh with fake fuzz targets (no fuzz build
# needed), its verdict per target and its exit status.
add_test(NAME scripts.fuzz_sh
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/scripts/test_fuzz_sh.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.fuzz_sh PROPERTIES TIMEOUT 120)

# scripts/slurm/ on a real single-node Slurm (munged, slurmctld, slurmd started and stopped by the test,
# all in a temporary folder): a spec as a job array of 4 shards and the dependent merge, equal to a
# single-machine run. Skipped (77) only where the daemons cannot start; its own deadline (50 s) comes
# before the timeout so that it always stops them.
add_test(NAME scripts.slurm
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/scripts/test_slurm.py $<TARGET_FILE:leash> ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.slurm PROPERTIES TIMEOUT 90 SKIP_RETURN_CODE 77 LABELS slurm)

# scripts/nav_cells_near.py (the navigation README's cells-while-near table) on a hand-made results folder.
add_test(NAME scripts.nav_cells_near
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/scripts/test_nav_cells_near.py ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.nav_cells_near PROPERTIES TIMEOUT 60)
